# forcelink-master: seed 001's 1-DOF master arm (Table 1) coupled to the slave arm by a spring-damper,
# F_s = K_f*(X_m - X_s) + B_f*(dX_m - dX_s). Run against: forcelink-slave --config configs/slave-arm1dof.yaml
rate_hz: 1000
mapping:
  kind: coupling
  coupling_stiffness: 1.0     # K_f [N*m/rad] (Table 1)
  coupling_damping: 1.0e-3    # B_f [N*m*s/rad]: not in Table 1, see docs/MODELS.md
  engage_below: 0.05          # [N*m]
device:
  kind: arm1dof
  max_force_n: 1.0            # [N*m] largest torque the master motor renders
  arm:
    inertia_kgm2: 837.218e-6  # m_m (Table 1)
    friction_nms: 60.9408e-6  # B_m (Table 1)
    wall_stiffness_nmprad: 0
  torque:
    shape: step
    amplitude_nm: 0.02        # the operator pushes the arm toward the wall at 0.3 rad
    duration_s: 2.0
