# The simulated Falcon driving seed 001's 3-DOF arm at its tip (./scripts/demo --manipulator --falcon-sim):
# configs/master-falcon-manipulator3.yaml but for the firmware image, the simulation's synthetic one, and the
# rate. Run against:
#   forcelink-slave --config configs/slave-manipulator3-cartesian.yaml
slave: "127.0.0.1:7700"
name: falcon-sim
rate_hz: 500                      # kept at seed 000's 500 Hz (the scalpel demo, configs/master-falcon-sim.yaml, runs 1 kHz)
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
  firmware_file: ../out/falcon-sim/firmware.bin  # forcelink-falcon-sim --make-firmware writes it
  enable_button: -1
  finish_button: 2                 # the centre button ends the trial
