# Tracking a slow sine of the cart position, 0.1 m at 0.05 Hz from t = 1 s; 1 % sensor noise.
# Integral action gives zero steady-state error only for piecewise-constant references: the error that remains
# here (a lag) is what the metrics' steady_state_error_x_m (mean |x - r(t)| over the last second) shows.
# kfmpc_preview sees r over its 2 s horizon; the discount e^{-2 alpha t} and the slow cart-position loop limit
# what that buys (controllers/kfmpc/README.md).
name: track_sine
description: cart reference 0.1 sin(2 pi 0.05 (t - 1)) m from t = 1 s, 1 % sensor noise
duration_s: 31.0
seed: 1
plant:
  model: builtin
  preset: paper
control:
  period_s: 0.01
  reference_preview_s: 2.0   # r(t .. t + 2 s) is shown to the controllers; only kfmpc_preview uses it
sensors:
  outputs: [x, theta]
  noise_percent: 1
  full_scale: {x: 0.1, theta: 0.05}
reference: {type: sine, amplitude_m: 0.1, frequency_Hz: 0.05, offset_m: 0.0, start_s: 1.0}
controllers:
  kfmpc: {}
  kfmpc_preview: {type: kfmpc, reference_preview: true}   # the same design, told r over its horizon
  lqr: {}
