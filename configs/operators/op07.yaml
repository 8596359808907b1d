# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op07
seed: 107
reaction_delay_s: 0.24
prediction_s: 0.09
preferred_speed_mps: 0.025
slowdown_distance_m: 0.011
correction_gain_per_s: 2.0
model_accuracy: 1.30
motor_noise_n: 0.20
