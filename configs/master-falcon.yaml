# forcelink-master with a Novint Falcon on the desk (docs/DEVICES.md): seed 000's scalpel task,
# velocity-force. Set firmware_file to the firmware image that came with the Falcon's drivers (forcelink
# does not ship it); a Falcon whose firmware already runs ignores it. `--print-config` shows every key.
slave: "127.0.0.1:7700"
name: falcon
rate_hz: 1000              # [Hz] the firmware's exchange rate (the paper ran at 500 Hz)
watchdog_ms: 25
task_file: tasks/scalpel-rectangle.yaml
mapping:
  kind: velocity_force     # or position_force
  damping_nspm: 10.0
  stiffness_npm: 20.0
  velocity_cutoff_hz: 30   # the Falcon measures positions only: velocity is estimated
device:
  kind: falcon
  max_force_n: 9.0         # [N] the Falcon's rated force
  workspace_half_m: 0.04   # [m] the cube inside the mechanism's reach (docs/DEVICES.md)
  device_index: 0          # or serial: "..." (forcelink-master --list-devices)
  firmware_file: falcon-firmware.bin  # relative to this file
  enable_button: -1        # a grip button to hold while engaged (a dead man's switch); -1: none
  finish_button: 2         # the centre button ends the trial as finished
