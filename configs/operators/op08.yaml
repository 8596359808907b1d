# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op08
seed: 108
reaction_delay_s: 0.30
prediction_s: 0.06
preferred_speed_mps: 0.030
slowdown_distance_m: 0.014
correction_gain_per_s: 1.6
model_accuracy: 0.85
motor_noise_n: 0.40
