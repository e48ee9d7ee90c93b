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
