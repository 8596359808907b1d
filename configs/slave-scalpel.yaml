# forcelink-slave: the flying scalpel against skin of seed 000 (eqs. 3-7), B = 2 N*s/m (the paper's best).
# Every key is optional; absent keys keep the defaults shown by `forcelink-slave --print-config`.
listen: "127.0.0.1:7700"
rate_hz: 1000            # [Hz] real-time loop (the paper ran at 500 Hz)
watchdog_ms: 25          # [ms] controller silence that zeroes the demand
max_demand: 9.0          # [N] largest |F_s| accepted (a Falcon renders about 9 N)
sessions: shared         # one controller at a time
environment:
  model: scalpel_skin
  scalpel_skin:
    mass_kg: 0.05                 # m_s
    free_damping_nspm: 2.0        # B
    skin_stiffness_npm: 150.0     # k_e
    skin_damping_nspm: 1.5        # c_e
    cutting_damping_nspm: 3.0     # b
    initial_position_m: [0.02, 0.0, 0.0]
# passivity: tdpa     # keep a delayed link passive (docs/DELAY.md); the master must say the same
# The perceptual deadband of F_e (docs/DATA_REDUCTION.md): off while k is 0 (feedback every tick).
deadband: {k: 0, floor: 0.005, keepalive_ms: 10}
