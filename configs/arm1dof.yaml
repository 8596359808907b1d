# The 1-DOF teleoperator of seed 001 as a two-port: forcelink-analyze twoport --config configs/arm1dof.yaml
master:
  inertia_kgm2: 837.218e-6   # m_m (Table 1)
  friction_nms: 60.9408e-6   # B_m (Table 1)
slave:
  inertia_kgm2: 2.584e-6     # m_e (Table 1)
  friction_nms: 60.9408e-6   # B_e (Table 1)
coupling_stiffness: 1.0      # K_f (Table 1)
coupling_damping: 1.0e-3     # B_f (docs/MODELS.md)
wall_stiffness_nmprad: 3.5   # K_e (Table 1), used only to evaluate the printed eqs. 4-7
operator:                    # Z_h = 0.5 s + 20 + 285.72/s (eq. 12)
  mass: 0.5
  damping: 20.0
  stiffness: 285.72
environment:                 # Z_e = 100 s + 10000 + 10000/s (eq. 13)
  mass: 100.0
  damping: 10000.0
  stiffness: 10000.0
frequency:
  min_hz: 0.1
  max_hz: 1000
  points_per_decade: 10
