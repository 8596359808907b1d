#!/usr/bin/env bash
# The shipped systemd units (packaging/systemd/) as systemd reads them: `systemd-analyze verify` on each, an
# instance of each template, in a root where the package's files are staged by `cmake --install` (verify
# checks that the programs they run exist), and `systemd-analyze security` keeping each unit's exposure at or
# below the figure docs/INSTALL.md reports (a unit that loses its hardening fails here). systemd need not be
# PID 1. Without systemd-analyze it says so and exits 77 (skipped).
#   tests/scripts/units_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src="$1" build="$2"
command -v systemd-analyze >/dev/null || { echo "SKIPPED: no systemd-analyze (the systemd package)"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*"; cat "$work"/*.txt 2>/dev/null | tail -40; exit 1; }

DESTDIR="$work/root" cmake --install "$build" --prefix /usr >"$work/install.txt" 2>&1 || fail "cmake --install"
# The root also needs the units every service depends on by default (sysinit.target, …): this machine's.
cp -rn /lib/systemd/system/. "$work/root/usr/lib/systemd/system/"
units=("$src"/packaging/systemd/*.service)
[ ${#units[@]} -ge 2 ] || fail "no units in packaging/systemd/"
for unit in "${units[@]}"; do
  name=$(basename "$unit")
  [ -f "$work/root/usr/lib/systemd/system/$name" ] || fail "$name is not installed where systemd looks"
  instance="${name/@./@lab.}"
  # Any message is a finding (verify exits 0 on some warnings): the output must be empty.
  systemd-analyze verify --root="$work/root" --man=no "$instance" >"$work/verify.txt" 2>&1 ||
    fail "systemd-analyze verify $instance"
  [ ! -s "$work/verify.txt" ] || fail "systemd-analyze verify $instance said something"
  echo "verified: $instance"
done

# The most exposure each unit may have (systemd-analyze security's 0-10 scale: lower is better); the figures
# docs/INSTALL.md reports come from scripts/unit-security, which runs the same command.
declare -A ceiling=([forcelink-slave@.service]=2.5 [forcelink-view@.service]=2.0)
for unit in "${units[@]}"; do
  name=$(basename "$unit")
  [ -n "${ceiling[$name]:-}" ] || fail "$name has no exposure ceiling here"
  systemd-analyze security --offline=yes --root="$work/root" --threshold=0 "${name/@./@lab.}" \
    >"$work/security.txt" 2>&1 || true
  score=$(sed -n 's/.*Overall exposure level for .*: \([0-9.]*\).*/\1/p' "$work/security.txt")
  [ -n "$score" ] || fail "no exposure level for $name"
  awk -v s="$score" -v c="${ceiling[$name]}" 'BEGIN { exit !(s <= c) }' ||
    fail "$name: exposure $score over its ceiling ${ceiling[$name]}"
  echo "security: $name exposure $score (ceiling ${ceiling[$name]})"
done
