#!/usr/bin/env bash
# Master and slave as two hosts on this machine: two network namespaces joined by a veth pair, the slave
# with --allow-remote (--insecure: in the clear) on its own address. One case per run (ctest runs each as
# its own test, Scripts.TwoHosts.*):
#   across       a trial across them, in real time and in lockstep
#   outage       the cable pulled for 2 s in the middle of one (the force zero on both sides through the
#                outage, the trial going on after it, no hang)
#   long-outage  the cable pulled past the slave's idle timeout (the half-open session closed by the slave,
#                the master reconnecting and engaging again only at rest)
#   throttled    the link throttled with tbf; the same link through forcelink-link at 50 ms each way
#   tls          a trial over TLS with a lab's certificates (an observer's certificate and a master in the
#                clear refused)
# Needs root (CI runs as root): without network namespaces it says so and exits 77, which ctest reports as
# skipped.
#   tests/scripts/two_hosts_test.sh BUILD_DIR CASE
set -euo pipefail
bin="$1" case="$2"
src="$(cd "$(dirname "$0")/../.." && pwd)"
id=$$
m="flm$id" s="fls$id" vm="vm$id" vs="vs$id" # interface names stay under 15 characters
work=$(mktemp -d)
skip() { echo "SKIPPED: $*"; exit 77; }
fail() { echo "FAILED: $*"; for f in "$work"/*.log "$work"/*.txt; do echo "--- $f"; tail -20 "$f"; done; exit 1; }
cleanup() {
  for ns in "$m" "$s"; do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -9 "$p" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
[ "$(id -u)" = 0 ] || skip "network namespaces need root"
command -v ip >/dev/null || skip "no ip command (iproute2)"
ip netns add "$m" 2>/dev/null || skip "ip netns add is not permitted here"
ip netns add "$s"
ip link add "$vm" type veth peer name "$vs"
ip link set "$vm" netns "$m"
ip link set "$vs" netns "$s"
ip -n "$m" addr add 10.213.7.1/24 dev "$vm"
ip -n "$s" addr add 10.213.7.2/24 dev "$vs"
for ns in "$m" "$s"; do ip -n "$ns" link set lo up; done
ip -n "$m" link set "$vm" up
ip -n "$s" link set "$vs" up

# The slave in its namespace at 10.213.7.2:7700, in the clear; more of its options as arguments.
start_slave() {
  ip netns exec "$s" "$bin/slave/forcelink-slave" --listen 10.213.7.2:7700 --allow-remote --insecure "$@" \
    >"$work/slave.log" 2>&1 &
  for _ in $(seq 50); do
    ip netns exec "$m" bash -c 'exec 3<>/dev/tcp/10.213.7.2/7700' 2>/dev/null && break
    sleep 0.1
  done
}
master() { ip netns exec "$m" "$bin/master/forcelink-master" --log-level warn "$@"; }
summary_field() { sed -n "s/.*$1 \([0-9.]*\).*/\1/p" "$2"; }
# A real-time trial of $1 s, recorded as $2.csv and summarized in $2.txt, with the cable pulled from t = 2 s
# for $3 s; it must end by itself within $4 s.
trial_with_cable_pulled() {
  (sleep 2; ip -n "$m" link set "$vm" down; sleep "$3"; ip -n "$m" link set "$vm" up) &
  local puller=$!
  timeout "$4" ip netns exec "$m" "$bin/master/forcelink-master" --log-level warn --slave 10.213.7.2:7700 \
    --duration "$1" --record "$work/$2.csv" >"$work/$2.txt" 2>&1 || fail "the trial with the cable pulled for $3 s did not end by itself"
  wait "$puller"
  grep -q "time limit after $1" "$work/$2.txt" || fail "the trial did not run to its end after the $3 s outage"
  grep -q "stale renders 0" "$work/$2.txt" || fail "force rendered on stale feedback in the $3 s outage"
}

across() {
  start_slave
  master --slave 10.213.7.2:7700 --duration 3 >"$work/across.txt" 2>&1 || fail "the trial across failed"
  grep -q "time limit after 3" "$work/across.txt" || fail "the trial across did not run to its end"
  grep -q "stale renders 0" "$work/across.txt" || fail "force rendered on stale feedback across"
  # (no "watchdog trips 0": a loaded host can stall a tick past 25 ms; what must hold is no force on it)
  echo "across: $(grep trial: "$work/across.txt")"
  # The same path in lockstep, where nothing waits for a tick: the real-time round trip's baseline
  # (docs/PERFORMANCE.md §12 compares the two; no timing is asserted here).
  master --slave 10.213.7.2:7700 --lockstep --duration 3 >"$work/across_lockstep.txt" 2>&1 ||
    fail "the lockstep trial across failed"
  grep -q "time limit after 3" "$work/across_lockstep.txt" || fail "the lockstep trial across did not run to its end"
  echo "lockstep across: $(grep trial: "$work/across_lockstep.txt")"
}

# The cable pulled for 2 s from t = 2 s of a 7 s trial.
outage() {
  start_slave
  trial_with_cable_pulled 7 pulled 2 30
  trips=$(summary_field "watchdog trips" "$work/pulled.txt")
  [ "${trips:-0}" -ge 1 ] || fail "the master's watchdog did not trip while the cable was out"
  grep -q "watchdog: controller silent" "$work/slave.log" || fail "the slave did not zero the demand when the master went silent"
  # Every row whose feedback was stale renders no force on the handle (fm columns 13-15, link_ok column 27).
  awk -F, 'NR > 1 && $1 !~ /^#/ && $28 == 0 && ($14 != 0 || $15 != 0 || $16 != 0) { bad++ } NR > 1 && $28 == 0 { stale++ }
           END { if (bad > 0 || stale < 1000) { print "stale rows " stale ", with force " bad; exit 1 } }' \
    "$work/pulled.csv" || fail "the handle's force during the outage"
  # After the outage (t > 4.5 s) the link is healthy again: fresh rows, counted (a loaded host may
  # stall ticks past the watchdog, and such rows rightly render nothing; a link that stayed down has none).
  awk -F, '$1 !~ /^#/ && NR > 1 && $1 > 4.5 && $28 == 1 { fresh++ } END { exit !(fresh >= 200) }' \
    "$work/pulled.csv" || fail "the link did not come back"
  echo "cable pulled 2 s: $(grep trial: "$work/pulled.txt")"

}

# The cable pulled for 3.5 s from t = 2 s of a 12 s trial: longer than the slave's idle timeout (here 2 s),
# which closes the half-open session; when the cable is back the master's next bytes (TCP's retransmission
# at about 6 s into the outage) meet a closed connection, it reconnects, and it engages again only with the
# handle at rest (|F_s| = c·|v_m| under engage_below).
long_outage() {
  echo "idle_timeout_s: 2" >"$work/slave-idle.yaml"
  start_slave --config "$work/slave-idle.yaml"
  trial_with_cable_pulled 12 long 3.5 40
  reconnects=$(summary_field "reconnects" "$work/long.txt")
  [ "${reconnects:-0}" -ge 1 ] || fail "the master did not reconnect after the 3.5 s outage"
  grep -Eq "silent for 2 s, closing|idle timeout" "$work/slave.log" || fail "the slave did not close the half-open session"
  # The first engagement after the outage (t > 5.5 s) happens at rest: |F_s| under engage_below (0.2 N).
  awk -F, '$1 !~ /^#/ && NR > 1 && $1 > 5.5 && $26 == 2 { f = sqrt($8*$8 + $9*$9 + $10*$10); print f; exit !(f < 0.2) }
           END { if (NR < 2) exit 1 }' "$work/long.csv" >"$work/engage.txt" || fail "re-engaged away from rest ($(cat "$work/engage.txt"))"
  [ -s "$work/engage.txt" ] || fail "never engaged again after the 3.5 s outage"
  echo "cable pulled 3.5 s: $(grep trial: "$work/long.txt"); re-engaged at |F_s| = $(cat "$work/engage.txt") N"
}

# Throttled with tbf at 256 kbit/s, against the same link free; then through forcelink-link at 50 ms each way.
throttled() {
  start_slave
  master --slave 10.213.7.2:7700 --duration 2 >"$work/across.txt" 2>&1 || fail "the trial across failed"
  ip netns exec "$m" tc qdisc add dev "$vm" root tbf rate 256kbit burst 4kb latency 200ms 2>/dev/null \
    || skip "tc tbf is not available here"
  released=$(grep -c "released control" "$work/slave.log")
  echo "watchdog_ms: 500" >"$work/patient.yaml"  # the throttled and the delayed link: a round trip past 25 ms
  master --slave 10.213.7.2:7700 --duration 3 --config "$work/patient.yaml" >"$work/tbf.txt" 2>&1 \
    || fail "the throttled trial failed"
  ip netns exec "$m" tc qdisc del dev "$vm" root
  rtt_free=$(summary_field "RTT p50" "$work/across.txt") rtt_tbf=$(summary_field "RTT p50" "$work/tbf.txt")
  awk -v a="$rtt_free" -v b="$rtt_tbf" 'BEGIN { exit !(b > 2 * a) }' || fail "tbf did not slow the link ($rtt_free -> $rtt_tbf us)"
  echo "tbf 256 kbit/s: $(grep trial: "$work/tbf.txt")"
  # The throttled session's goodbye drains through the queue: the next controller waits for the slave to let go.
  for _ in $(seq 100); do [ "$(grep -c "released control" "$work/slave.log")" -gt "$released" ] && break; sleep 0.1; done

  # Through forcelink-link at 50 ms each way, in the master's namespace.
  ip netns exec "$m" "$bin/link/forcelink-link" --listen 127.0.0.1:7701 --upstream 10.213.7.2:7700 --delay-ms 50 \
    >"$work/link.log" 2>&1 &
  for _ in $(seq 50); do ip netns exec "$m" bash -c 'exec 3<>/dev/tcp/127.0.0.1/7701' 2>/dev/null && break; sleep 0.1; done
  master --slave 127.0.0.1:7701 --duration 3 --config "$work/patient.yaml" >"$work/proxied.txt" 2>&1 \
    || fail "the trial through forcelink-link failed"
  rtt=$(summary_field "RTT p50" "$work/proxied.txt")
  awk -v r="$rtt" 'BEGIN { exit !(r >= 100000 && r < 200000) }' || fail "RTT p50 $rtt us through a 50 ms link"
  echo "forcelink-link 50 ms: $(grep trial: "$work/proxied.txt")"
}

# Over TLS across the two hosts (docs/SECURITY.md): a lab's certificates from scripts/certs, the slave's
# naming its address; a trial across; an observer's certificate asking to control is refused; a master in the
# clear is told the slave speaks TLS only.
tls() {
  "$src/scripts/certs" "$work/lab" --slave 10.213.7.2 --controller lab-master --observer lab-view >"$work/lab.txt" \
    || fail "scripts/certs failed"
  printf 'tls:\n  ca_file: %s\n  cert_file: %s\n  key_file: %s\n  roles:\n    - {identity: lab-master, role: control}\n    - {identity: lab-view, role: observe}\n' \
    "$work/lab/ca.pem" "$work/lab/slave.pem" "$work/lab/slave.key" >"$work/slave-tls.yaml"
  tls_client() { printf 'tls:\n  ca_file: %s\n  cert_file: %s\n  key_file: %s\n' "$work/lab/ca.pem" "$work/lab/$1.pem" "$work/lab/$1.key"; }
  tls_client lab-master >"$work/master-tls.yaml"
  tls_client lab-view >"$work/view-as-master.yaml"
  ip netns exec "$s" "$bin/slave/forcelink-slave" --config "$work/slave-tls.yaml" --listen 10.213.7.2:7702 \
    --allow-remote >"$work/slave-tls.log" 2>&1 &
  for _ in $(seq 50); do ip netns exec "$m" bash -c 'exec 3<>/dev/tcp/10.213.7.2/7702' 2>/dev/null && break; sleep 0.1; done
  master --slave 10.213.7.2:7702 --config "$work/master-tls.yaml" --duration 3 >"$work/tls.txt" 2>&1 \
    || fail "the trial over TLS failed: $(tail -3 "$work/tls.txt")"
  grep -q "time limit after 3" "$work/tls.txt" || fail "the trial over TLS did not run to its end"
  grep -q "stale renders 0" "$work/tls.txt" || fail "force rendered on stale feedback over TLS"
  echo "TLS across: $(grep trial: "$work/tls.txt")"
  master --slave 10.213.7.2:7702 --config "$work/view-as-master.yaml" --duration 1 >"$work/tls-observer.txt" 2>&1 \
    && fail "an observer's certificate took control"
  grep -q "may only observe, and asked to control" "$work/tls-observer.txt" || fail "the observer's refusal: $(cat "$work/tls-observer.txt")"
  master --slave 10.213.7.2:7702 --duration 1 >"$work/tls-clear.txt" 2>&1 && fail "a master in the clear was served"
  grep -q "accepts TLS connections only" "$work/tls-clear.txt" || fail "the clear master's refusal: $(cat "$work/tls-clear.txt")"
}

case "$case" in
  across | outage | long-outage | throttled | tls) "${case//-/_}" ;;
  *) echo "no case '$case' (across, outage, long-outage, throttled, tls)"; exit 2 ;;
esac
echo "two hosts, $case: passed"
