# Paper eq. 21: F(t) is the integral of band-limited, zero-mean white noise (a random walk force).
name: stochastic_F
description: stochastic cart force F = integral of band-limited white noise from t = 0.5 s, 1 % sensor noise
duration_s: 10.0
seed: 7
plant:
  model: builtin
  preset: paper
control:
  period_s: 0.01
sensors:
  outputs: [x, theta]
  noise_percent: 1
disturbances:
  - {type: stochastic, start_s: 0.5, intensity_N2ps: 0.05, sample_time_s: 0.01}
metrics:
  steady_window_s: 1.0
controllers:
  lqr: {}
