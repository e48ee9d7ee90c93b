# Defaults of the lqr controller (the one place they live; each run echoes them into resolved_scenario.yaml).
# State order: x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]; u is the cart force [N].
Q: {diag: [1000.0, 0.0, 1000.0, 0.0]}   # state weight: Q1 = 1000 C^T C of the paper's Table 3 with C = [x; theta]
R: 1.0                                  # input weight R1 (Table 3)
ideal_full_state: false                 # true: feed back the true plant state (no estimator, no noise)
estimator:
  process_noise: 0.01                   # Q2: intensity of the force disturbance entering like u [N^2 s] (Table 3)
  measurement_noise: 0.0025             # R2: intensity per measured output (Table 3); a number or a list
