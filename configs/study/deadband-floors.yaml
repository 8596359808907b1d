# The floor of F_s's perceptual deadband (docs/DATA_REDUCTION.md, "The floor"): seed 000's ten scripted
# operators cutting the default scalpel task with velocity-force (B = 2), no delay, k = 10 % both ways, the
# floor of F_s (the master's) at 0.002, 0.005, 0.01 and 0.02 N; F_e's floor and the keep-alive are the base
# configs'. What the shipped 0.01 N was chosen from.
#   ./build/analysis/forcelink-study --config configs/study/deadband-floors.yaml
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
  - {name: "k 10%, F_s floor 0.002 N", mapping: velocity_force, deadband_k: 0.10, deadband_floor_fs_n: 0.002}
  - {name: "k 10%, F_s floor 0.005 N", mapping: velocity_force, deadband_k: 0.10, deadband_floor_fs_n: 0.005}
  - {name: "k 10%, F_s floor 0.01 N", mapping: velocity_force, deadband_k: 0.10, deadband_floor_fs_n: 0.01}
  - {name: "k 10%, F_s floor 0.02 N", mapping: velocity_force, deadband_k: 0.10, deadband_floor_fs_n: 0.02}
