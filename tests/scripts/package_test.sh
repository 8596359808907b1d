#!/usr/bin/env bash
# The Debian package from build to purge (docs/INSTALL.md): cpack in the build tree, the .deb's contents and
# control data, dpkg -i onto this machine, the installed forcelink-slave --check (a good config, a broken one,
# a board that is not there), a loopback trial from the installed programs and configs (in the clear, then
# over TLS with forcelink-certs' lab files, the slave as the forcelink user), sd_notify and the journal's
# priorities (notify_check.py), the installed view's page, then
# dpkg --purge and no file of the package left, nor its user, /etc/forcelink or /var/lib/forcelink.
# Needs root and dpkg (CI runs as root on a throw-away machine): without them it says so and exits 77, which
# ctest reports as skipped. The package is purged whatever happens (a trap), and one run at a time installs
# it (a lock), so two trees' suites on one machine do not share it.
#   tests/scripts/package_test.sh BUILD_DIR
set -euo pipefail
build="$1"
work=$(mktemp -d)
installed=0
skip() { echo "SKIPPED: $*"; exit 77; }
fail() {
  echo "FAILED: $*"
  for f in "$work"/*.log "$work"/*.txt; do [ -f "$f" ] && { echo "--- $f"; tail -20 "$f"; }; done
  exit 1
}
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  [ "$installed" = 1 ] && dpkg --purge forcelink >"$work/purge-on-exit.log" 2>&1
  rm -rf "$work"
}
trap cleanup EXIT
[ "$(id -u)" = 0 ] || skip "dpkg -i needs root (CI runs this as root)"
for tool in dpkg dpkg-deb cpack setpriv flock; do command -v "$tool" >/dev/null || skip "no $tool here"; done
exec 9>/run/lock/forcelink-package-test.lock
flock -w 300 9 || fail "another package test held the lock for 5 minutes"
dpkg-query -W -f='${Status}' forcelink 2>/dev/null | grep -q "install ok" &&
  skip "a forcelink package is installed on this machine: the test would replace and purge it"
getent passwd forcelink >/dev/null && skip "a user forcelink exists here: purge would remove it"
start=$EPOCHREALTIME
elapsed() { awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f s", b - a }'; }

# --- Build the .deb
(cd "$build" && cpack -G DEB >"$work/cpack.log" 2>&1) || fail "cpack -G DEB"
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
deb="$build/forcelink_${version}_amd64.deb"
[ -f "$deb" ] || fail "cpack made no $deb"
echo "built $(basename "$deb") ($(du -k "$deb" | cut -f1) kB) at $(elapsed)"

# --- Its contents: each part in its place, everything root's, nothing outside /usr and /etc
dpkg-deb -c "$deb" >"$work/contents.txt"
for path in usr/bin/forcelink-slave usr/bin/forcelink-master usr/bin/forcelink-view usr/bin/forcelink-certs \
  usr/bin/forcelink-daq usr/bin/forcelink-falcon usr/lib/udev/rules.d/99-forcelink-falcon.rules \
  usr/lib/systemd/system/forcelink-slave@.service usr/lib/systemd/system/forcelink-view@.service \
  usr/share/forcelink/configs/slave-scalpel.yaml usr/share/forcelink/configs/tasks/scalpel-rectangle.yaml \
  usr/share/forcelink/web/index.html usr/share/forcelink/web/three/three.module.js \
  usr/share/doc/forcelink/copyright usr/share/doc/forcelink/changelog.gz usr/share/doc/forcelink/INSTALL.md \
  usr/share/man/man1/forcelink-slave.1.gz usr/share/man/man1/forcelink-certs.1.gz \
  usr/libexec/forcelink/certs etc/forcelink/loopback.yaml etc/forcelink/loopback-view.env; do
  grep -q " \./$path\$" "$work/contents.txt" || fail "the package has no /$path"
done
awk '$2 != "root/root" { print; bad = 1 } END { exit bad }' "$work/contents.txt" || fail "files not owned by root"
awk '$6 !~ /^\.\/(usr\/|etc\/|$)/ { print; bad = 1 } END { exit bad }' "$work/contents.txt" || fail "files outside /usr and /etc"

# --- Its control data: dependencies from dpkg-shlibdeps beside the two named, conffiles, maintainer scripts
dpkg-deb --info "$deb" >"$work/info.txt"
grep -q "^ Package: forcelink$" "$work/info.txt" || fail "Package"
grep -q "^ Version: $version$" "$work/info.txt" || fail "Version"
grep -q "^ Architecture: amd64$" "$work/info.txt" || fail "Architecture"
depends=$(sed -n 's/^ Depends: //p' "$work/info.txt")
for dep in adduser openssl libc6 libcomedi0 libusb-1.0-0 libsystemd0 libssl3 libyaml-cpp0.7; do
  [[ ", $depends," == *", $dep"[\ ,]* ]] || fail "Depends has no $dep: $depends"
done
for script in postinst prerm postrm conffiles; do grep -qw "$script" "$work/info.txt" || fail "no $script"; done
dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/forcelink/loopback.yaml "$work/control/conffiles" || fail "loopback.yaml is not a conffile"

# --- Installed
dpkg -i "$deb" >"$work/install.log" 2>&1 || { installed=1; fail "dpkg -i"; }
installed=1
dpkg -L forcelink >"$work/files.txt"
echo "installed ($(wc -l <"$work/files.txt") paths) at $(elapsed)"
id -nG forcelink | grep -qw plugdev || fail "the forcelink user is not in plugdev (the Falcon's group)"
if getent group iocard >/dev/null; then id -nG forcelink | grep -qw iocard || fail "forcelink is not in iocard"; fi
# setpriv execs the program itself (no su-like parent): started with & as a plain command (not through a
# function, which would add a subshell), $! is the daemon's own pid and a signal to it reaches the daemon.
# The daemons do not inherit the lock (9>&-): one left running must not hold the next run off.
as_forcelink=(setpriv --reuid=forcelink --regid=forcelink --init-groups)
free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
wait_port() { for _ in $(seq 100); do (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null && return 0; sleep 0.1; done; return 1; }

# --- forcelink-slave --check, as the unit's ExecStartPre runs it
port=$(free_port)
"${as_forcelink[@]}" /usr/bin/forcelink-slave --check --config /etc/forcelink/loopback.yaml --listen "127.0.0.1:$port" \
  >"$work/check.txt" 2>&1 || fail "--check of the shipped loopback.yaml"
grep -q "^would run: forcelink-slave serving scalpel_skin on 127.0.0.1:$port .* as forcelink$" "$work/check.txt" ||
  fail "--check did not say what would run"
printf 'rate_hz: -5\n' >"$work/broken.yaml"
status=0; /usr/bin/forcelink-slave --check --config "$work/broken.yaml" >"$work/check-broken.txt" 2>&1 || status=$?
[ "$status" = 2 ] && grep -Eq "^error +config: .*rate_hz" "$work/check-broken.txt" || fail "a broken config: exit $status, not 2"
status=0
/usr/bin/forcelink-slave --check --config /usr/share/forcelink/configs/slave-analog-arm.yaml \
  --listen "127.0.0.1:$port" >"$work/check-board.txt" 2>&1 || status=$?
[ "$status" = 2 ] && grep -Eq "^error +device /dev/comedi0: " "$work/check-board.txt" ||
  fail "a missing board: exit $status, not 2 naming /dev/comedi0"

# --- A loopback trial from the installed programs and configs, the slave as the unit runs it (its user)
"${as_forcelink[@]}" /usr/bin/forcelink-slave --config /etc/forcelink/loopback.yaml --listen "127.0.0.1:$port" \
  >"$work/slave.log" 2>&1 9>&- &
pids+=($!)
wait_port "$port" || fail "the installed slave did not listen"
/usr/bin/forcelink-master --config /usr/share/forcelink/configs/master-scalpel.yaml --slave "127.0.0.1:$port" \
  --duration 2 --record "$work/trial.csv" --log-level warn >"$work/trial.txt" 2>&1 || fail "the installed master's trial"
grep -q "time limit after 2" "$work/trial.txt" || fail "the trial did not run to its time limit"
rows=$(grep -vc '^#' "$work/trial.csv")
[ "$rows" -ge 200 ] || fail "the trial recorded $rows rows in 2 s at 1 kHz"  # a loaded host keeps far more than 10 %
kill -TERM "${pids[0]}"; wait "${pids[0]}" || fail "the slave did not stop cleanly on SIGTERM"
echo "loopback trial: $(grep trial: "$work/trial.txt") at $(elapsed)"

# --- A conffile the lab changed is kept when the package is installed over itself (dpkg asks nothing when
# the package's own copy did not change; stdin closed, so a question would fail the install, not hang it)
echo "# the lab's own line" >>/etc/forcelink/loopback.yaml
dpkg -i "$deb" </dev/null >"$work/reinstall.log" 2>&1 || fail "dpkg -i over the installed package"
tail -1 /etc/forcelink/loopback.yaml | grep -qx "# the lab's own line" || fail "the changed conffile was overwritten"

# --- Readiness and journal priorities as a Type=notify unit gets them (no systemd as PID 1 needed)
/usr/bin/python3 "$(dirname "$0")/notify_check.py" /usr/bin/forcelink-slave /etc/forcelink/loopback.yaml \
  "$(free_port)" >"$work/notify.txt" 2>&1 9>&- || fail "sd_notify and the journal's priorities"
cat "$work/notify.txt"

# --- The lab's files from forcelink-certs, checked and run over TLS on this one machine
tls_port=$(free_port)
/usr/bin/forcelink-certs lab --slave-host 127.0.0.1 --port "$tls_port" --master-config master-scalpel.yaml \
  --ca-dir "$work/ca" >"$work/certs.txt" 2>&1 || fail "forcelink-certs lab"
[ "$(stat -c %U:%a /etc/forcelink/lab/slave.key)" = forcelink:600 ] || fail "the slave's key is not forcelink's alone"
[ ! -e /etc/forcelink/lab/ca.key ] || fail "the CA's key was left in /etc"
grep -q "ssh MASTER 'sudo tar -C /etc/forcelink -x" "$work/certs.txt" || fail "no copy line for the master"
"${as_forcelink[@]}" /usr/bin/forcelink-slave --check --config /etc/forcelink/lab.yaml --allow-remote >"$work/check-lab.txt" 2>&1 ||
  fail "--check of forcelink-certs' lab.yaml as forcelink"
grep -Eq "^ok +tls: /etc/forcelink/lab/slave.pem" "$work/check-lab.txt" || fail "--check did not check the certificates"
/usr/bin/forcelink-master --check --config /etc/forcelink/lab-master.yaml >"$work/check-master.txt" 2>&1 ||
  fail "forcelink-master --check of lab-master.yaml"
"${as_forcelink[@]}" /usr/bin/forcelink-slave --config /etc/forcelink/lab.yaml --allow-remote >"$work/slave-tls.log" 2>&1 9>&- &
pids+=($!)
wait_port "$tls_port" || fail "the lab's slave did not listen"
/usr/bin/forcelink-master --config /etc/forcelink/lab-master.yaml --duration 1 --log-level warn \
  >"$work/trial-tls.txt" 2>&1 || fail "the trial over TLS with the lab's files"
grep -q "time limit after 1" "$work/trial-tls.txt" || fail "the TLS trial did not run to its time limit"

# --- The installed view serves its installed page (and three.js beside it) from the lab's slave
view_port=$(free_port)
# shellcheck disable=SC1091
source /etc/forcelink/lab-view.env
# shellcheck disable=SC2086
"${as_forcelink[@]}" /usr/bin/forcelink-view --slave "$FORCELINK_SLAVE" --listen "127.0.0.1:$view_port" \
  $FORCELINK_VIEW_OPTIONS >"$work/view.log" 2>&1 9>&- &
pids+=($!)
wait_port "$view_port" || fail "the installed view did not serve"
get() { exec 3<>"/dev/tcp/127.0.0.1/$view_port"; printf 'GET %s HTTP/1.0\r\n\r\n' "$1" >&3; cat <&3; exec 3<&-; }
get / | grep -q "<html" || fail "the view's page"
get /three/three.module.js | head -1 | grep -q "200" || fail "three.js beside the installed page"
kill -TERM "${pids[1]}" "${pids[2]}"; wait "${pids[1]}" "${pids[2]}" || true
echo "lab over TLS and the view: $(grep trial: "$work/trial-tls.txt") at $(elapsed)"

# --- Purged: no file of the package left, nor what postinst and forcelink-certs made
dpkg --purge forcelink >"$work/purge.log" 2>&1 || fail "dpkg --purge"
installed=0
while read -r path; do
  [ -e "$path" ] || continue
  [ -d "$path" ] && [[ "$path" != *forcelink* ]] && continue  # /usr/bin and the like: others' too
  fail "$path is left after purge"
done <"$work/files.txt"
for path in /etc/forcelink /var/lib/forcelink; do [ ! -e "$path" ] || fail "$path is left after purge"; done
! getent passwd forcelink >/dev/null || fail "the user forcelink is left after purge"
! getent group forcelink >/dev/null || fail "the group forcelink is left after purge"
echo "purged, nothing left, in $(elapsed) in all"
