# forcelink-slave: the 1-DOF slave arm of seed 001 (Table 1) against a wall.
# Demands and feedback carry the joint torque [N*m], angle [rad] and rate [rad/s] in their x components.
listen: "127.0.0.1:7700"
rate_hz: 1000
watchdog_ms: 25
max_demand: 1.0          # [N*m]
coupling:                # closed here, on this tick's slave state: the light slave arm's loop sees no network
  at_slave: true         # delay (docs/MODELS.md); the master's mapping must be the same coupling
  stiffness: 1.0         # K_f [N*m/rad] (Table 1): 17.8 deg of phase margin in this simulated loop, under
                         # the 30 deg asked of hardware (configs/slave-analog-arm.yaml: 0.35; docs/MODELS.md)
  damping: 1.0e-3        # B_f [N*m*s/rad]
environment:
  model: arm1dof
  arm1dof:
    inertia_kgm2: 2.584e-6        # m_e (Table 1)
    friction_nms: 60.9408e-6      # B_e (Table 1, printed as N.m/rad; a viscous coefficient is N*m*s/rad)
    wall_stiffness_nmprad: 3.5    # K_e (Table 1)
    wall_damping_nms: 1.8e-3      # not in Table 1: damping ratio ~0.3 against K_e and m_e
    wall_angle_rad: 0.3
