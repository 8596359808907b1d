# The perceptual deadband (docs/DATA_REDUCTION.md): seed 000's ten scripted operators cutting the default
# scalpel task with velocity-force (B = 2), k of both directions swept over 0, 2.5, 5, 10, 15 and 20 %, on a
# link without delay and with a 100 ms round trip (half each way, whole ticks), the delayed one with and
# without TDPA on both sides. The floors (0.01 N forward, 0.005 N back) and the 10 ms keep-alive are the
# base configs'.
#   ./build/analysis/forcelink-study --config configs/study/deadband.yaml
slave_config: ../slave-scalpel.yaml
master_config: ../master-scalpel.yaml
rate_hz: 1000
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
  - {name: "k 0", mapping: velocity_force, deadband_k: 0}
  - {name: "k 2.5%", mapping: velocity_force, deadband_k: 0.025}
  - {name: "k 5%", mapping: velocity_force, deadband_k: 0.05}
  - {name: "k 10%", mapping: velocity_force, deadband_k: 0.10}
  - {name: "k 15%", mapping: velocity_force, deadband_k: 0.15}
  - {name: "k 20%", mapping: velocity_force, deadband_k: 0.20}
  - {name: "100 ms k 0", mapping: velocity_force, round_trip_ms: 100, deadband_k: 0}
  - {name: "100 ms k 2.5%", mapping: velocity_force, round_trip_ms: 100, deadband_k: 0.025}
  - {name: "100 ms k 5%", mapping: velocity_force, round_trip_ms: 100, deadband_k: 0.05}
  - {name: "100 ms k 10%", mapping: velocity_force, round_trip_ms: 100, deadband_k: 0.10}
  - {name: "100 ms k 15%", mapping: velocity_force, round_trip_ms: 100, deadband_k: 0.15}
  - {name: "100 ms k 20%", mapping: velocity_force, round_trip_ms: 100, deadband_k: 0.20}
  - {name: "100 ms TDPA k 0", mapping: velocity_force, round_trip_ms: 100, passivity: tdpa, deadband_k: 0}
  - {name: "100 ms TDPA k 2.5%", mapping: velocity_force, round_trip_ms: 100, passivity: tdpa, deadband_k: 0.025}
  - {name: "100 ms TDPA k 5%", mapping: velocity_force, round_trip_ms: 100, passivity: tdpa, deadband_k: 0.05}
  - {name: "100 ms TDPA k 10%", mapping: velocity_force, round_trip_ms: 100, passivity: tdpa, deadband_k: 0.10}
  - {name: "100 ms TDPA k 15%", mapping: velocity_force, round_trip_ms: 100, passivity: tdpa, deadband_k: 0.15}
  - {name: "100 ms TDPA k 20%", mapping: velocity_force, round_trip_ms: 100, passivity: tdpa, deadband_k: 0.20}
