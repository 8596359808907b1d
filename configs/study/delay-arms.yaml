# Seed 001's arms under delay (docs/DELAY.md): the 1-DOF master arm and its operator's torque step
# (configs/master-arm1dof.yaml) coupled to the slave arm at the wall (configs/slave-arm1dof.yaml, the
# coupling closed at the slave), through round trips of 0 to 500 ms (half each way, whole ticks at 1 kHz),
# with and without TDPA on both sides (docs/MODELS.md, "Passivity under delay"). No operators: each
# condition is one trial of the master config's own device.
#   ./build/analysis/forcelink-study --config configs/study/delay-arms.yaml
slave_config: ../slave-arm1dof.yaml
master_config: ../master-arm1dof.yaml
rate_hz: 1000
operators: []
conditions:
  - {name: "arms 0 ms", mapping: coupling, round_trip_ms: 0, passivity: none}
  - {name: "arms 10 ms", mapping: coupling, round_trip_ms: 10, passivity: none}
  - {name: "arms 20 ms", mapping: coupling, round_trip_ms: 20, passivity: none}
  - {name: "arms 50 ms", mapping: coupling, round_trip_ms: 50, passivity: none}
  - {name: "arms 100 ms", mapping: coupling, round_trip_ms: 100, passivity: none}
  - {name: "arms 200 ms", mapping: coupling, round_trip_ms: 200, passivity: none}
  - {name: "arms 500 ms", mapping: coupling, round_trip_ms: 500, passivity: none}
  - {name: "arms 0 ms TDPA", mapping: coupling, round_trip_ms: 0, passivity: tdpa}
  - {name: "arms 10 ms TDPA", mapping: coupling, round_trip_ms: 10, passivity: tdpa}
  - {name: "arms 20 ms TDPA", mapping: coupling, round_trip_ms: 20, passivity: tdpa}
  - {name: "arms 50 ms TDPA", mapping: coupling, round_trip_ms: 50, passivity: tdpa}
  - {name: "arms 100 ms TDPA", mapping: coupling, round_trip_ms: 100, passivity: tdpa}
  - {name: "arms 200 ms TDPA", mapping: coupling, round_trip_ms: 200, passivity: tdpa}
  - {name: "arms 500 ms TDPA", mapping: coupling, round_trip_ms: 500, passivity: tdpa}
