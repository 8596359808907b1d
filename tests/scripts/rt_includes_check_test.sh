#!/usr/bin/env bash
# scripts/check-rt-includes against small repositories of its own: a loop's file under rt/, or a file of a
# master room outside link/, that reaches Asio (through a header of another folder) or common/net/ is refused
# naming the chain; one that does not passes, and so does the master's link/ that includes Asio.
set -euo pipefail
check="$1/scripts/check-rt-includes"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

make_repo() {  # $1: what slave/helper.hpp includes; $2: the file that includes it
  rm -rf "$dir/repo" && mkdir -p "$dir/repo/slave/rt" "$dir/repo/common/net" "$dir/repo/master/trial" \
    "$dir/repo/master/link"
  cd "$dir/repo" && git init -q .
  printf '#include "slave/helper.hpp"\n' >"${2:-slave/rt/loop.cpp}"
  printf '#include <boost/asio.hpp>\n' >master/link/client.cpp
  printf '#pragma once\n#include %s\n' "$1" >slave/helper.hpp
  printf '#pragma once\n' >common/net/frame_connection.hpp
  git add -A
}

make_repo '<vector>'
"$check" --repo "$dir/repo" >/dev/null || { echo "a clean loop was refused"; exit 1; }

for root in slave/rt/loop.cpp master/trial/runner.cpp; do
  for bad in '<boost/asio.hpp>' '"common/net/frame_connection.hpp"'; do
    make_repo "$bad" "$root"
    status=0
    out=$("$check" --repo "$dir/repo" 2>&1) || status=$?
    [ "$status" -eq 1 ] || { echo "$root, include of $bad: exit $status, not 1"; exit 1; }
    grep -q "slave/helper.hpp:2 includes .*(included by $root)" <<<"$out" ||
      { echo "$root, include of $bad: the chain is not named: $out"; exit 1; }
  done
done
echo "check-rt-includes refuses Asio and common/net/ below rt/ and in the master's rooms outside link/, through a" \
  "header too"
