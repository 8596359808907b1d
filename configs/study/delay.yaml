# The link under delay (docs/DELAY.md): seed 000's ten scripted operators through round trips of 0 to
# 500 ms (half each way, whole ticks at 500 Hz), with and without TDPA on both sides (docs/MODELS.md,
# "Passivity under delay"), for velocity-force and position-force on the scalpel and skin (B = 2).
#   ./build/analysis/forcelink-study --config configs/study/delay.yaml
slave_config: ../slave-scalpel.yaml
master_config: ../master-scalpel.yaml
rate_hz: 500
operators:
  - ../operators/op01.yaml
  - ../operators/op02.yaml
  - ../operators/op03.yaml
  - ../operators/op04.yaml
  - ../operators/op05.yaml
  - ../operators/op06.yaml
  - ../operators/op07.yaml
  - ../operators/op08.yaml
  - ../operators/op09.yaml
  - ../operators/op10.yaml
conditions:
  - {name: "VF 0 ms", mapping: velocity_force, round_trip_ms: 0, passivity: none}
  - {name: "VF 10 ms", mapping: velocity_force, round_trip_ms: 10, passivity: none}
  - {name: "VF 20 ms", mapping: velocity_force, round_trip_ms: 20, passivity: none}
  - {name: "VF 50 ms", mapping: velocity_force, round_trip_ms: 50, passivity: none}
  - {name: "VF 100 ms", mapping: velocity_force, round_trip_ms: 100, passivity: none}
  - {name: "VF 200 ms", mapping: velocity_force, round_trip_ms: 200, passivity: none}
  - {name: "VF 500 ms", mapping: velocity_force, round_trip_ms: 500, passivity: none}
  - {name: "VF 0 ms TDPA", mapping: velocity_force, round_trip_ms: 0, passivity: tdpa}
  - {name: "VF 10 ms TDPA", mapping: velocity_force, round_trip_ms: 10, passivity: tdpa}
  - {name: "VF 20 ms TDPA", mapping: velocity_force, round_trip_ms: 20, passivity: tdpa}
  - {name: "VF 50 ms TDPA", mapping: velocity_force, round_trip_ms: 50, passivity: tdpa}
  - {name: "VF 100 ms TDPA", mapping: velocity_force, round_trip_ms: 100, passivity: tdpa}
  - {name: "VF 200 ms TDPA", mapping: velocity_force, round_trip_ms: 200, passivity: tdpa}
  - {name: "VF 500 ms TDPA", mapping: velocity_force, round_trip_ms: 500, passivity: tdpa}
  - {name: "PF 0 ms", mapping: position_force, round_trip_ms: 0, passivity: none}
  - {name: "PF 10 ms", mapping: position_force, round_trip_ms: 10, passivity: none}
  - {name: "PF 20 ms", mapping: position_force, round_trip_ms: 20, passivity: none}
  - {name: "PF 50 ms", mapping: position_force, round_trip_ms: 50, passivity: none}
  - {name: "PF 100 ms", mapping: position_force, round_trip_ms: 100, passivity: none}
  - {name: "PF 200 ms", mapping: position_force, round_trip_ms: 200, passivity: none}
  - {name: "PF 500 ms", mapping: position_force, round_trip_ms: 500, passivity: none}
  - {name: "PF 0 ms TDPA", mapping: position_force, round_trip_ms: 0, passivity: tdpa}
  - {name: "PF 10 ms TDPA", mapping: position_force, round_trip_ms: 10, passivity: tdpa}
  - {name: "PF 20 ms TDPA", mapping: position_force, round_trip_ms: 20, passivity: tdpa}
  - {name: "PF 50 ms TDPA", mapping: position_force, round_trip_ms: 50, passivity: tdpa}
  - {name: "PF 100 ms TDPA", mapping: position_force, round_trip_ms: 100, passivity: tdpa}
  - {name: "PF 200 ms TDPA", mapping: position_force, round_trip_ms: 200, passivity: tdpa}
  - {name: "PF 500 ms TDPA", mapping: position_force, round_trip_ms: 500, passivity: tdpa}
