# A scripted participant of the study (docs/OPERATOR_MODEL.md), drawn with
# `forcelink-study --draw-operators DIR --population-seed 2026`: each value uniformly
# within the range shown. Keys not here keep their defaults (configs/operators/default.yaml).
name: op08
seed: 202608
reaction_delay_s: 0.171   # 0.15-0.25: visual and central delay in compensatory tracking (McRuer & Jex 1967)
neuromuscular_lag_s: 0.094   # 0.08-0.12: neuromuscular lag T_N about 0.1 s (McRuer & Jex 1967)
phase_margin_deg: 47.5   # 30-50: phase margins at crossover in compensatory tracking, a few tens of degrees (McRuer & Jex 1967)
lead_delay_s: 0.173   # 0.1-0.18: extra effective delay with lead: tau_0 about 0.50 s for K/s^2 against 0.36 s for K/s (McRuer & Jex 1967)
perception_noise_ratio: 0.0162   # 0.005-0.02: observation noise about -20 dB of the signal's variance (Levison, Baron & Kleinman 1969)
model_accuracy: 0.829   # 0.8-1.2: assumed: how well practice taught the slave's drag (no published range)
preferred_speed_mps: 0.0272   # 0.025-0.04: assumed self-paced tracing speed; the task time follows from it, so time is no finding
motor_noise_ratio: 0.00352   # 0.002-0.005: motor noise about -25 dB of the control's variance (Levison, Baron & Kleinman 1969)
