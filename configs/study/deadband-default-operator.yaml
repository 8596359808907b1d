# Why the default operator's x moves by more at k = 10 % than the ten operators' mean does
# (docs/DATA_REDUCTION.md, "One operator"): the master config's own scripted operator (no operators list),
# the default scalpel task with velocity-force (B = 2), no delay. k 0 against k 10 % with the shipped
# floors; then the floors alone (k 0.01 %, the shipped floors), k alone (floors ~0), and a deadband too
# small to matter (k 0.01 %, floors 1e-6 N): if x moves by as much there, it is the operator's sensitivity
# to any change of the feedback, not what the hold or the floor withholds.
#   ./build/analysis/forcelink-study --config configs/study/deadband-default-operator.yaml
slave_config: ../slave-scalpel.yaml
master_config: ../master-scalpel.yaml
rate_hz: 1000
conditions:
  - {name: "k 0", mapping: velocity_force, deadband_k: 0}
  - {name: "k 10%", mapping: velocity_force, deadband_k: 0.10}
  - {name: "floors only", mapping: velocity_force, deadband_k: 0.0001}
  - {name: "k 10%, floors 1e-6 N", mapping: velocity_force, deadband_k: 0.10, deadband_floor_fs_n: 0.000001, deadband_floor_fe_n: 0.000001}
  - {name: "k 0.01%, floors 1e-6 N", mapping: velocity_force, deadband_k: 0.0001, deadband_floor_fs_n: 0.000001, deadband_floor_fe_n: 0.000001}
  - {name: "k 10%, F_s floor 1e-6 N", mapping: velocity_force, deadband_k: 0.10, deadband_floor_fs_n: 0.000001}
  - {name: "k 10%, F_e floor 1e-6 N", mapping: velocity_force, deadband_k: 0.10, deadband_floor_fe_n: 0.000001}
