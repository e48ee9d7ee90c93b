# Square-wave cart reference +/-0.1 m with a 6 s period (0.1667 Hz) from t = 1 s; 1 % sensor noise.
# Edges at t = 1, 4, 7, 10 s; the run ends at 13 s (just before the next), so the last second is 2 s into a plateau.
name: track_square
description: cart reference square wave +/-0.1 m, period 6 s, from t = 1 s, 1 % sensor noise
duration_s: 13.0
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
reference: {type: square, amplitude_m: 0.1, frequency_Hz: 0.16666666666666666, offset_m: 0.0, start_s: 1.0}
controllers:
  kfmpc: {}
  lqr: {}
