# forcelink-master: seed 001's 3-DOF master arm, identical to the slave's, held at its tip by a scripted
# hand that does the reach task; joint-space position-position coupling to the slave arm, which moves among
# obstacles the hand does not know of. Run against:
#   forcelink-slave --config configs/slave-manipulator3.yaml
rate_hz: 1000
task_file: tasks/reach-obstacles.yaml # the targets; the obstacles are the slave's, unknown to the hand
mapping:
  kind: coupling
  coupling_stiffness: [20, 20, 400]   # K per joint: the slave's (it closes the coupling and checks)
  coupling_damping: [0.5, 0.5, 20]
  engage_below: 0.5
device:
  kind: manipulator3
  max_force_n: 20.0                   # |(tau1, tau2, F3)| rendered at most
  arm:
    geometry: {base_height_m: 0.10, shoulder_offset_m: 0.05}
  hand:                               # the scripted hand at the master arm's tip
    stiffness_npm: 200
    damping_nspm: 20
    reach: {speed_mps: 0.15, stall_s: 0.6, clearance_m: 0.06, tries: 3}   # its pace; over what blocks it
