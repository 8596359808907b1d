# The cutting task of seed 000 (Fig. 7): three rounds of a rectangle on the skin at a desired depth.
# The operator follows it; forcelink-analyze measures against it.
path_m:                 # corners on the skin, (u2, u3) [m]; the path closes back to the first corner
  - [-0.06, -0.04]
  - [ 0.06, -0.04]
  - [ 0.06,  0.04]
  - [-0.06,  0.04]
rounds: 3
desired_depth_m: 0.003  # [m] below the surface
error_threshold_m: 0.03 # [m] d above this is one error excursion (Fig. 11)
max_duration_s: 180     # [s]
lost_control_distance_m: 0.5  # [m] a scalpel this far from the path ends the trial
