# Defaults of the lqr controller (the one place they live; each run echoes them into resolved_scenario.yaml).
# State order: x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]; u is the cart force [N].
Q: {diag: [1000.0, 0.0, 1000.0, 0.0]}   # state weight: Q1 = 1000 C^T C of the paper's Table 3 with C = [x; theta]
R: 1.0                                  # input weight R1 (Table 3)
ideal_full_state: false                 # true: feed back the true plant state (no estimator, no noise)
# Kalman filter weights. Table 3's Q2 = 0.01, R2 = 0.0025 are KFMPC's; on this 4-state filter they put the
# estimator poles near -1.2 rad/s, too slow for the ctms plant (peak 0.069 rad under impulse_1N). See README.md.
estimator:
  process_noise: 1.0                    # Q2: intensity of the force disturbance entering like u [N^2 s]
  measurement_noise: 1.0e-4             # R2: intensity per measured output; a number or a list
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  - {key: Q.diag.0, range: [1.0e-2, 1.0e+6], scale: log}     # x; R stays 1: only Q / R shapes the gain
  - {key: Q.diag.1, range: [1.0e-4, 1.0e+4], scale: log}     # x_dot (default 0: the search starts at the floor)
  - {key: Q.diag.2, range: [1.0e-1, 1.0e+7], scale: log}     # theta
  - {key: Q.diag.3, range: [1.0e-4, 1.0e+4], scale: log}     # theta_dot
  - {key: estimator.process_noise, range: [1.0e-3, 1.0e+5], scale: log}
  - {key: estimator.measurement_noise, range: [1.0e-9, 1.0e-1], scale: log}
