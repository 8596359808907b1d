# The default scripted operator (docs/OPERATOR_MODEL.md). Every key is optional.
name: default
seed: 1
# The person as a controller (the crossover model, master/operators/crossover.hpp)
reaction_delay_s: 0.2        # tau: visual and central delay [s]
neuromuscular_lag_s: 0.1     # T_N [s]
phase_margin_deg: 40         # margin kept at crossover [deg]
lead_delay_s: 0.14           # extra delay while generating lead [s]
adaptation_time_s: 0.5       # time to adapt to the skin, or to free space again [s]
trim_time_s: 3.0             # T_K: time to trim out an error that stays [s]
perception_noise_ratio: 0.01 # observation noise variance / the seen error's (-20 dB)
perception_correlation_s: 0.1
model_accuracy: 1.0          # the pursuit's learned drag / the true drag
# The task as the person paces it
preferred_speed_mps: 0.03
slowdown_distance_m: 0.01
max_speed_mps: 0.12
depth_tolerance_m: 0.001     # going in: this close to the depth starts the cut [m]
go_in_time_s: 1.0            # ... or this long after first contact [s]
# The hand
hand_mass_kg: 0.5          # Z_h = 0.5 s + 20 + 285.72/s (seed 001, eq. 12)
hand_damping_nspm: 20.0
hand_stiffness_npm: 285.72
motor_noise_ratio: 0.003     # motor noise variance / the control's (-25 dB)
noise_correlation_s: 0.2
recentre_speed_mps: 0.01
return_tolerance_m: 0.01
