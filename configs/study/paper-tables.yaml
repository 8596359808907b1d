# Seed 000's user study with scripted operators: ten participants of different skill (configs/operators/),
# velocity-force with B = 0 and B = 2 (Tables 1-3), position-force for comparison. At the paper's 500 Hz.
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
  - name: velocity-force B=0
    mapping: velocity_force
    free_damping_nspm: 0.0
  - name: velocity-force B=2
    mapping: velocity_force
    free_damping_nspm: 2.0
  - name: position-force B=2
    mapping: position_force
    free_damping_nspm: 2.0
