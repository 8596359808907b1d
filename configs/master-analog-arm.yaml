# forcelink-master: seed 001's 1-DOF master arm, the real one, on a +-10 V board (docs/DEVICES.md), coupled
# to the slave arm by a spring-damper as in configs/master-arm1dof.yaml, against
#   forcelink-slave --config configs/slave-analog-arm.yaml
# A person moves the arm: the trial ends on --duration or Ctrl-C. To try it without a board:
#   forcelink-comedi-sim --arm master --config configs/master-analog-arm.yaml -- forcelink-master --config ... Calibrate rad_per_volt and angle_offset_rad for your potentiometer and
# nm_per_volt for your amplifier and motor before the first run.
rate_hz: 1000
mapping:
  kind: coupling
  coupling_stiffness: 0.35    # K_f [N*m/rad]: the slave's (configs/slave-analog-arm.yaml says why not 1.0)
  coupling_damping: 1.0e-3    # B_f [N*m*s/rad]
  engage_below: 0.05          # [N*m]
device:
  kind: analog_arm
  max_force_n: 1.0            # [N*m] largest torque rendered
  board: /dev/comedi0
  angle_input: {subdevice: -1, channel: 0, range: 0, reference: ground}
  rad_per_volt: 0.3           # [rad/V] the potentiometer: theta = rad_per_volt * V + angle_offset_rad
  angle_offset_rad: 0.0
  torque_output: {subdevice: -1, channel: 0, range: 0, reference: ground}
  nm_per_volt: 0.1            # [N*m/V] amplifier gain x motor torque constant
  output_limit_v: 10.0        # [V] the amplifier's input limit
  amplifier_enable: {subdevice: -1, channel: -1}   # the amplifier's enable input (-1: not wired)
  plausibility:               # a broken wire: an angle faster than this between two reads is a fault
    max_rate_rad_s: 0         # [rad/s] 0: derived (docs/MODELS.md, eq. 6: 120 rad/s here); set ~2x your fastest trial
    inertia_kgm2: 837.218e-6  # J for the derived bound: m_m (Table 1)
