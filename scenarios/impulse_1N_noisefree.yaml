# impulse_1N without sensor noise: the deterministic response of each controller.
name: impulse_1N_noisefree
description: 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, no sensor noise
duration_s: 6.0
seed: 1
plant:
  model: builtin
  preset: paper
control:
  period_s: 0.01
sensors:
  outputs: [x, theta]
  noise_percent: 0
disturbances:
  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}
controllers:
  lqr: {}
