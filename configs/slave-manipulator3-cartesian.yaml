# forcelink-slave: seed 001's 3-DOF manipulator (two revolute joints and a prismatic one, docs/MODELS.md)
# among obstacles the operator does not know of, driven at its tip by a Cartesian handle (a Falcon, or
# configs/master-reach-manipulator3.yaml's simulated operator). Demands and feedback are the tip's, in the
# base frame: force [N], position [m], velocity [m/s]. The arm and its obstacles are those of
# configs/slave-manipulator3.yaml (the joint-space twin).
listen: "127.0.0.1:7700"
rate_hz: 1000
watchdog_ms: 25
max_demand: 20.0         # [N] on the tip
coupling:                # Cartesian position-position at the tip, closed here: tau = J^T (K e + B de/dt)
  at_slave: true
  stiffness: 300               # K [N/m] along x0, y0, z0
  damping: 10                  # B [N*s/m]
environment:
  model: manipulator3
  manipulator3:
    frame: cartesian             # demand and feedback at the tip (joint: the joints')
    geometry:
      base_height_m: 0.10        # d1 (not in the seed: a bench-top arm)
      shoulder_offset_m: 0.05    # l2 (the seed's l_2)
      yaw_min_rad: -2.6
      yaw_max_rad: 2.6
      pitch_min_rad: 0.3         # keeps off the singularity S2 = 0
      pitch_max_rad: 2.8
      reach_min_m: 0.10          # keeps off d3 = 0
      reach_max_m: 0.40
    base_inertia_kgm2: 0.02
    shoulder_mass_kg: 1.0
    shoulder_inertia_kgm2: 0.01
    tool_mass_kg: 0.5
    friction: [0.05, 0.05, 2.0]  # [N*m*s/rad, N*m*s/rad, N*s/m]
    gravity: false               # the seed's prototype lies flat
    obstacles:
      - {name: block, shape: box, centre: [0.32, 0.04, 0.10], half_size: [0.03, 0.03, 0.05], stiffness_npm: 5000}
      - {name: ball, shape: sphere, centre: [0.0, 0.32, 0.12], radius_m: 0.04}
      - {name: wall, shape: plane, centre: [-0.25, 0, 0], normal: [1, 0, 0], stiffness_npm: 5000}
