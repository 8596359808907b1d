# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op09
seed: 109
reaction_delay_s: 0.17
prediction_s: 0.12
preferred_speed_mps: 0.036
slowdown_distance_m: 0.007
correction_gain_per_s: 2.8
model_accuracy: 1.05
motor_noise_n: 0.15
