# Defaults of the smc controller (the one place they live; each run echoes them into resolved_scenario.yaml).
# State order: x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]; u is the cart force [N]. See README.md.
# Presets: no by_preset section is needed. These are the inputs of the design procedure; the gains it computes
# differ per preset (paper, ctms) and are listed per preset in README.md and by `ipbench design --preset P`.
surface:                     # sliding poles from the LQR design on (Q, R): its slow pair, and minus the modulus
  Q: {diag: [1000.0, 0.0, 1000.0, 0.0]}   # of its fast pair (Table 3's Q1 = 1000 C^T C, R1 = 1, as lqr)
  R: 1.0
reaching:                    # s' = -q s - k sat(s / phi)
  rate_per_s: 0.0            # q; 0 = the modulus of the LQR's fast pair
  disturbance_bound_N: 1.0   # matched force the switching term must dominate (impulse_1N's pulse amplitude)
  switching_margin: 0.5      # k = (1 + margin) * bound * |S B|
boundary_layer:              # phi = max(noise_sigmas * sigma_s, sample_factor * k * dt, min_width)
  noise_sigmas: 3.0          # sigma_s: std of s caused by the sensor noise through the estimator
  sample_factor: 2.0         # one period at the full switching rate moves s by k dt
  min_width: 1.0e-6
estimator:                   # Kalman filter as lqr's (same defaults)
  process_noise: 1.0
  measurement_noise: 1.0e-4
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  - {key: surface.Q.diag.0, range: [1.0e-2, 1.0e+6], scale: log}   # x; surface.R stays 1
  - {key: surface.Q.diag.2, range: [1.0e-1, 1.0e+7], scale: log}   # theta
  - {key: reaching.rate_per_s, range: [0.1, 500.0], scale: log}    # default 0 (computed): the search starts at the floor
  - {key: reaching.switching_margin, range: [0.0, 3.0]}
  - {key: boundary_layer.noise_sigmas, range: [0.3, 30.0], scale: log}
  - {key: estimator.process_noise, range: [1.0e-3, 1.0e+5], scale: log}
  - {key: estimator.measurement_noise, range: [1.0e-9, 1.0e-1], scale: log}
