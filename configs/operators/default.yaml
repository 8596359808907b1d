# The default scripted operator (docs/OPERATOR_MODEL.md). Every key is optional.
name: default
seed: 1
reaction_delay_s: 0.2
prediction_s: 0.1
preferred_speed_mps: 0.03
slowdown_distance_m: 0.01
correction_gain_per_s: 2.0
max_speed_mps: 0.12
velocity_time_constant_s: 0.2
model_accuracy: 1.0
hand_mass_kg: 0.5          # Z_h = 0.5 s + 20 + 285.72/s (seed 001, eq. 12)
hand_damping_nspm: 20.0
hand_stiffness_npm: 285.72
motor_noise_n: 0.2
noise_correlation_s: 0.2
recentre_speed_mps: 0.01
