# The IP02 tracking a cart reference: a square wave +/-0.1 m with a 10 s period from t = 1 s (edges at 1, 6, 11 s),
# 1 % sensor noise, 16 s. The end stops are at +-0.4 m, the amplifier at +-10 V.
name: ip02_track_square
description: Quanser IP02 in volts, cart reference square wave +/-0.1 m, period 10 s, from t = 1 s, 1 % sensor noise
duration_s: 16.0
seed: 1
plant:
  model: builtin
  preset: ip02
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
