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
    paper: {source: "seed 000, Table 3 (ten people)", mean_d_mm: 13.47, mean_x_mm: 19.38, std_d_mm: 9.77,
            std_x_mm: 18.33, time_s: 40.61, errors: 4.4}
  - name: velocity-force B=2
    mapping: velocity_force
    free_damping_nspm: 2.0
    paper: {source: "seed 000, Table 3 (ten people)", mean_d_mm: 11.46, mean_x_mm: 10.58, std_d_mm: 8.48,
            std_x_mm: 10.58, time_s: 38.72, errors: 2}
  - name: position-force B=2   # the paper gives no figures: its operators could not finish the task
    mapping: position_force
    free_damping_nspm: 2.0
