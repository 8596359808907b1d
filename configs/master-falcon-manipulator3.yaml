# forcelink-master with a Novint Falcon driving seed 001's 3-DOF arm at its tip (docs/DEVICES.md): the
# handle's workspace is mapped onto the arm's, the slave closes a Cartesian spring between them, and the
# operator feels that spring pull when an obstacle holds the arm. Run against:
#   forcelink-slave --config configs/slave-manipulator3-cartesian.yaml
# Set firmware_file as in configs/master-falcon.yaml. Without a Falcon: configs/master-reach-manipulator3.yaml
# (a simulated operator) or ./scripts/demo --manipulator --falcon-sim (the simulated Falcon).
slave: "127.0.0.1:7700"
name: falcon
rate_hz: 1000
watchdog_ms: 25
task_file: tasks/reach-obstacles.yaml   # what forcelink-analyze reach measures against
mapping:
  kind: coupling
  coupling_stiffness: 300          # K [N/m]: the slave's (it closes the coupling and checks)
  coupling_damping: 10             # B [N*s/m]
  engage_below: 1.0                # [N] hold the handle where the arm's tip is to engage
  velocity_cutoff_hz: 30           # the Falcon measures positions only: velocity is estimated
  workspace:
    origin_m: [0.20, 0.09, 0.16]   # the arm's point at the handle's centre [m]
    scale: 6                       # arm metres per handle metre: the Falcon's 8 cm cube covers 0.48 m
    axes: "-z,-x,y"                # the Falcon's frame (z out toward the user, y up) onto the arm's base
device:
  kind: falcon
  max_force_n: 9.0
  workspace_half_m: 0.04
  device_index: 0
  firmware_file: falcon-firmware.bin
  enable_button: -1
  finish_button: 2                 # the centre button ends the trial
