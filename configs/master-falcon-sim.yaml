# The Falcon's config for the simulated Falcon (forcelink-falcon-sim; ./scripts/demo --falcon-sim): the
# same as master-falcon.yaml but for the firmware image, the simulation's own synthetic one, and the rate:
# the simulated USB bus (umockdev's sockets) takes about 1.4 ms an exchange, so it runs at seed 000's 500 Hz
# (on a busy machine some deadlines are still missed: the trial's summary line counts them).
slave: "127.0.0.1:7700"
name: falcon-sim
rate_hz: 500
watchdog_ms: 25
task_file: tasks/scalpel-rectangle.yaml
mapping:
  kind: velocity_force
  damping_nspm: 10.0
  stiffness_npm: 20.0
  velocity_cutoff_hz: 30
device:
  kind: falcon
  max_force_n: 9.0
  workspace_half_m: 0.04
  firmware_file: ../out/falcon-sim/firmware.bin  # forcelink-falcon-sim --make-firmware writes it
  finish_button: 2
