# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op01
seed: 101
reaction_delay_s: 0.18
prediction_s: 0.12
preferred_speed_mps: 0.030
slowdown_distance_m: 0.010
correction_gain_per_s: 2.5
model_accuracy: 1.00
motor_noise_n: 0.15
