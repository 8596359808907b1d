# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op02
seed: 102
reaction_delay_s: 0.25
prediction_s: 0.08
preferred_speed_mps: 0.035
slowdown_distance_m: 0.012
correction_gain_per_s: 2.0
model_accuracy: 0.80
motor_noise_n: 0.25
