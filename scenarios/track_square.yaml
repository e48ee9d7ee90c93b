# Square-wave cart reference +/-0.1 m with a 10 s period (0.1 Hz) from t = 1 s; 1 % sensor noise.
# Edges at t = 1, 6, 11 s; the run ends at 16 s (just before the next), so the last second is 4 s into a plateau.
name: track_square
description: cart reference square wave +/-0.1 m, period 10 s, from t = 1 s, 1 % sensor noise
duration_s: 16.0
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
reference: {type: square, amplitude_m: 0.1, frequency_Hz: 0.1, offset_m: 0.0, start_s: 1.0}
controllers:
  kfmpc: {}
  lqr: {}
