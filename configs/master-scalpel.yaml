# forcelink-master: a scripted operator on the scalpel task of seed 000, velocity-force mapping.
# Every key is optional; `forcelink-master --print-config` shows the effective values.
slave: "127.0.0.1:7700"
name: scripted-operator
rate_hz: 1000              # [Hz] (the paper ran at 500 Hz)
watchdog_ms: 25            # [ms] feedback silence that zeroes the rendered force
task_file: tasks/scalpel-rectangle.yaml
mapping:
  kind: velocity_force     # or position_force
  damping_nspm: 10.0       # c of eq. 5 [N*s/m]
  stiffness_npm: 20.0      # k of eq. 1 [N/m], used by position_force
  velocity_cutoff_hz: 30   # velocity estimate from positions
device:
  kind: scripted_operator
  max_force_n: 9.0         # a Novint Falcon renders about 9 N
  workspace_half_m: 0.05   # the Falcon's workspace is about 0.1 m a side
  operator_file: operators/default.yaml
# passivity: tdpa                       # keep a delayed link passive (docs/DELAY.md); the slave must say the same
# delay: {forward_ticks: 50, backward_ticks: 50, jitter_ticks: 0, seed: 1}   # --lockstep only: 100 ms round trip
# The perceptual deadband of F_s (docs/DATA_REDUCTION.md): off while k is 0 (a demand every tick). The floor
# is the operator's motor noise on velocity-force's small F_s (c*v: 0.08 N at its median, wandering 0.011 N
# around its 50 ms mean at the 90th percentile); configs/study/deadband.yaml sweeps k, deadband-floors.yaml
# the floor.
deadband: {k: 0, floor: 0.01, keepalive_ms: 10}
