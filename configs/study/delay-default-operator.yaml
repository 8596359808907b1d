# The master config's own scripted operator (its default parameters, no population file) on the scalpel and
# skin at a 200 ms round trip, plain and with TDPA on both sides (docs/DELAY.md, "Energy and force against
# time"). A study without operators runs the master config's device once per condition.
#   ./build/analysis/forcelink-study --config configs/study/delay-default-operator.yaml
slave_config: ../slave-scalpel.yaml
master_config: ../master-scalpel.yaml
rate_hz: 500
operators: []
conditions:
  - {name: "VF 200 ms", mapping: velocity_force, round_trip_ms: 200, passivity: none}
  - {name: "VF 200 ms TDPA", mapping: velocity_force, round_trip_ms: 200, passivity: tdpa}
