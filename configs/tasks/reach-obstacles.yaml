# Seed 001's reach task for the 3-DOF manipulator: the arm's tip goes to each target in turn (base frame,
# metres), among obstacles the operator is not told of (configs/slave-manipulator3.yaml places them: the
# block stands on the straight way from the second target to the third). forcelink-analyze reach measures
# the time to each target, the tracking error and the contact forces against this file.
targets:
  - {at_m: [0.25, 0.05, 0.10]}    # where the arm starts: a first reach that only aligns
  - {at_m: [0.30, -0.12, 0.10]}
  - {at_m: [0.30, 0.20, 0.10]}    # behind the block, seen from the second
  - {at_m: [0.08, 0.30, 0.16]}
target_tolerance_m: 0.01          # [m] reached within this...
target_dwell_s: 0.2               # [s] ...for this long
max_duration_s: 30                # [s] the task's time limit
