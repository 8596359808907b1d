# forcelink-master: seed 001's 3-DOF master arm, identical to the slave's, held at its tip by a scripted
# hand that reaches four targets; joint-space position-position coupling to the slave arm, which moves among
# obstacles the hand does not know of. Run against:
#   forcelink-slave --config configs/slave-manipulator3.yaml
rate_hz: 1000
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
  hand:
    targets:                          # [m] in the base frame; the block sits between the second and third
      - {at_m: [0.25, 0.05, 0.10]}
      - {at_m: [0.20, 0.25, 0.10]}
      - {at_m: [0.34, 0.10, 0.10]}
      - {at_m: [0.05, 0.30, 0.15]}
    stiffness_npm: 200
    damping_nspm: 20
    tolerance_m: 0.01
    dwell_s: 0.2
    time_limit_s: 20
