# A scripted participant of the study (docs/OPERATOR_MODEL.md). Skill differs by reaction delay,
# prediction, pace, correction gain, how well the slave's drag was learned, and motor noise.
name: op05
seed: 105
reaction_delay_s: 0.15
prediction_s: 0.14
preferred_speed_mps: 0.038
slowdown_distance_m: 0.009
correction_gain_per_s: 3.0
model_accuracy: 1.10
motor_noise_n: 0.10
