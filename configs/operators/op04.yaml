# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op04
seed: 104
reaction_delay_s: 0.28
prediction_s: 0.05
preferred_speed_mps: 0.028
slowdown_distance_m: 0.015
correction_gain_per_s: 1.5
model_accuracy: 0.70
motor_noise_n: 0.30
