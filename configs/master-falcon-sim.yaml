# The Falcon's config for the simulated Falcon (forcelink-falcon-sim; ./scripts/demo --falcon-sim): the
# same as master-falcon.yaml but for the firmware image, the simulation's own synthetic one, and the loop's
# SCHED_FIFO priority, which the Falcon's exchange thread takes too (refused without root or CAP_SYS_NICE:
# the master says so and runs at normal priority). 1 kHz with the 1 ms latency timer the driver sets; the
# simulated USB bus's cost hides under that timer (docs/DEVICES.md, "Rate": the measured figures).
slave: "127.0.0.1:7700"
name: falcon-sim
rate_hz: 1000
realtime_priority: 20     # the loop and the Falcon's exchange thread (SCHED_FIFO)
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
