#!/usr/bin/env bash
# Runs a short lockstep trial, a two-port sweep, a two-operator study and the arms' delay study, plots each
# (the trial also as its link's energy), and checks that every figure is a PNG file.
set -euo pipefail
src="$1"; bin="$2"
work=$(mktemp -d); trap 'rm -rf "$work"; kill "${slave:-0}" 2>/dev/null || true' EXIT
port=$(( 20000 + RANDOM % 20000 ))
"$bin/slave/forcelink-slave" --listen "127.0.0.1:$port" --log-level warn & slave=$!
for _ in $(seq 50); do (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null && break; sleep 0.1; done
"$bin/master/forcelink-master" --slave "127.0.0.1:$port" --lockstep --duration 5 --record "$work/run.csv" --log-level warn
FORCELINK_BUILD="$bin" "$src/scripts/plot" "$work/run.csv" >/dev/null
"$bin/analysis/forcelink-analyze" twoport --config "$src/configs/arm1dof.yaml" --json >"$work/twoport.json"
FORCELINK_BUILD="$bin" "$src/scripts/plot" "$work/twoport.json" >/dev/null
cat >"$work/study.yaml" <<YAML
slave_config: $src/configs/slave-scalpel.yaml
master_config: $src/configs/master-scalpel.yaml
operators: [$src/configs/operators/op01.yaml, $src/configs/operators/op02.yaml]
conditions: [{name: vf-B2, mapping: velocity_force, free_damping_nspm: 2},
             {name: vf-50ms, mapping: velocity_force, round_trip_ms: 50}]
YAML
"$bin/analysis/forcelink-study" --config "$work/study.yaml" --json >"$work/study.json" 2>/dev/null
FORCELINK_BUILD="$bin" "$src/scripts/plot-study" "$work/study.json" >/dev/null
"$bin/analysis/forcelink-study" --config "$src/configs/study/delay-arms.yaml" --json >"$work/arms.json" 2>/dev/null
FORCELINK_BUILD="$bin" "$src/scripts/plot-study" "$work/arms.json" >/dev/null
FORCELINK_BUILD="$bin" "$src/scripts/plot-link" "$work/run.csv" >/dev/null
for png in fig8_forces fig9_path fig11_distance twoport_bode study_comparison study_delay study_delay_arms \
  link_energy; do
  head -c 8 "$work/$png.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || { echo "not a PNG: $png"; exit 1; }
done
echo "all eight figures written"
