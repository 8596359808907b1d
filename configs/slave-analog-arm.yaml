# forcelink-slave: seed 001's real 1-DOF slave arm on a +-10 V board (docs/DEVICES.md). Each tick the demanded
# torque goes out to the amplifier and the angle comes in; the torque the arm puts on its environment comes
# from a torque sensor if one is wired, otherwise from the disturbance observer (docs/MODELS.md). Calibrate
# rad_per_volt, angle_offset_rad and nm_per_volt first (forcelink-daq --help). To try it without a board:
#   forcelink-comedi-sim --arm slave --config configs/slave-analog-arm.yaml -- forcelink-slave --config ...
listen: "127.0.0.1:7700"
rate_hz: 1000
watchdog_ms: 25          # a silent master: 0 V within this
max_demand: 1.0          # [N*m]
coupling:                # closed here, on the angle this tick read: the light slave arm's loop sees no network
  at_slave: true         # delay (docs/MODELS.md); the master's mapping must be the same coupling
  stiffness: 0.35        # K_f [N*m/rad]: not Table 1's 1.0, which leaves this loop 9 deg of phase margin at
                         # 1 kHz; 0.35 leaves 32 deg and 10.5 dB (docs/MODELS.md, "The loop's delay")
  damping: 1.0e-3        # B_f [N*m*s/rad]
sessions: shared         # one physical arm: one controller at a time
environment:
  model: analog_arm
  analog_arm:
    board: /dev/comedi0
    angle_input: {subdevice: -1, channel: 0, range: 0, reference: ground}
    rad_per_volt: 0.3           # [rad/V] theta = rad_per_volt * V + angle_offset_rad
    angle_offset_rad: 0.0
    torque_output: {subdevice: -1, channel: 0, range: 0, reference: ground}
    nm_per_volt: 0.1            # [N*m/V] amplifier gain x motor torque constant
    output_limit_v: 10.0        # [V]
    amplifier_enable: {subdevice: -1, channel: -1}   # -1: not wired
    torque_sensor:
      wired: false
      input: {subdevice: -1, channel: 1, range: 0, reference: ground}
      nm_per_volt: 0.1
      offset_nm: 0.0
    plausibility:               # a broken wire: an angle faster than this between two reads is a fault
      max_rate_rad_s: 0         # [rad/s] 0: derived (docs/MODELS.md, eq. 6: 2155 rad/s, loose on this light
                                # arm); set ~2x the fastest rate your trials reach
      inertia_kgm2: 2.584e-6    # J for the derived bound (m_e, as the observer's)
    observer:                   # the arm's model for the disturbance observer (Table 1: m_e, B_e)
      inertia_kgm2: 2.584e-6
      friction_nms: 60.9408e-6
      pole_hz: 30.0
    contact_threshold_nm: 0.005
