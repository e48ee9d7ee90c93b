# The CTMS reading of "impulse": an ideal 1 N s impulse on the cart at t = 1 s (no noise).
name: impulse_ideal_1Ns
description: ideal impulse of 1 N s on the cart at t = 1 s, no sensor noise
duration_s: 6.0
seed: 1
plant:
  model: builtin
  preset: ctms
sensors:
  noise_percent: 0
disturbances:
  - {type: impulse, time_s: 1.0, impulse_Ns: 1.0}
controllers:
  lqr: {}
