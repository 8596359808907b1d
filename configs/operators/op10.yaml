# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op10
seed: 110
reaction_delay_s: 0.26
prediction_s: 0.07
preferred_speed_mps: 0.033
slowdown_distance_m: 0.013
correction_gain_per_s: 1.7
model_accuracy: 0.75
motor_noise_n: 0.30
