# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op03
seed: 103
reaction_delay_s: 0.22
prediction_s: 0.10
preferred_speed_mps: 0.040
slowdown_distance_m: 0.008
correction_gain_per_s: 1.8
model_accuracy: 1.20
motor_noise_n: 0.20
