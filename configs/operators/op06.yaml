# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op06
seed: 106
reaction_delay_s: 0.20
prediction_s: 0.10
preferred_speed_mps: 0.032
slowdown_distance_m: 0.010
correction_gain_per_s: 2.2
model_accuracy: 0.90
motor_noise_n: 0.35
