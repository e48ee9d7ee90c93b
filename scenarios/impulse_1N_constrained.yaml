# impulse_1N with kfmpc's input bounds switched on: |u| <= 0.8 N and |du/dt| <= 8 N/s, both below what the
# unconstrained controller uses (0.98 N and 10 N/s on paper, 1.75 N and 21 N/s on ctms), so they bind.
# Hildreth's QP runs every sample; metrics.json carries its counters (controller_statistics).
name: impulse_1N_constrained
description: 1 N pulse for 0.1 s at t = 1 s, 1 % sensor noise; kfmpc with |u| <= 0.8 N, |du/dt| <= 8 N/s
duration_s: 6.0
seed: 1
plant:
  model: builtin
  preset: paper
control:
  period_s: 0.01
sensors:
  outputs: [x, theta]
  noise_percent: 1
  full_scale: {x: 0.1, theta: 0.05}
disturbances:
  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}
controllers:
  kfmpc:
    constraints: {enabled: true, u_max: 0.8, du_max_per_s: 8.0, points_s: [0.0]}
  kfmpc_unconstrained: {type: kfmpc}
