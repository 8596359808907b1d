#!/usr/bin/env bash
set -euo pipefail
"$1/bench/forcelink-bench" --quick --json | /usr/bin/python3 -c '
import json, sys
j = json.load(sys.stdin)
need = ["round_trip.p50_ratio", "round_trip.p99_ratio", "loop_timing.master_p99_ratio",
        "loop_timing.slave_p99_ratio", "replay.tcp_ratio", "replay.in_process_steps_per_s",
        "scale.observers_10_p99_ratio", "footprint.slave_peak_rss_mb", "footprint.master_peak_rss_mb",
        "latency.lockstep_vs_floor_p50_ratio", "latency.realtime_locked_vs_lockstep_p50_ratio",
        "latency.realtime_free_vs_lockstep_p99_ratio", "latency.cores_awake.floor_awake_vs_floor_p50_ratio",
        "latency.cores_awake.lockstep_vs_floor_p50_ratio"]
# An optional peer is measured (its ratio is there) or says why it was skipped.
for peer in ["zeromq", "openigtlink"]:
    if "skipped" in j["peers"][peer]:
        print(peer, "skipped:", j["peers"][peer]["skipped"])
    else:
        need.append("peers.forcelink_vs_%s_p50_ratio" % peer)
for key in need:
    v = j
    for part in key.split("."):
        v = v[part]
    assert isinstance(v, (int, float)) and v > 0, key
assert len(j["scale"]["sessions"]) == 4
print("every figure present")
'
if [ -x "$1/bench/forcelink-micro" ]; then
  "$1/bench/forcelink-micro" --benchmark_min_time=0.01 >/dev/null
else
  echo "forcelink-micro not built (Google Benchmark not found): skipped"
fi
