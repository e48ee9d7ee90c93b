# Defaults of the blqg controller (the one place they live; each run echoes them into resolved_scenario.yaml).
# State order: x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]; u is the cart force [N]. See README.md for the
# coordinates zeta = x - lambda theta, eta = x_dot - lambda theta_dot and the three design steps.
# Presets: no by_preset section is needed. These are the inputs of the design procedure; the gains it computes
# differ per preset (paper, ctms) and are listed per preset in README.md and by `ipbench design --preset P`.
outer_lqr:                        # LQR on (zeta, eta) with theta as its input
  Q: {diag: [1000.0, 0.0]}        # Table 3's weight 1000 on x, put on zeta (x corrected by the pendulum)
  R: 1000.0                       # Table 3's weight 1000 on theta, which is the outer loop's input
backstepping:                     # c3 = c4 = c with b4 * disturbance_bound_N / (1 + c^2) = theta_per_newton_rad
  theta_per_newton_rad: 0.01      # quasi-static angle a sustained disturbance_bound_N force may cause (stable range / 5)
  disturbance_bound_N: 1.0        # impulse_1N's pulse amplitude
  min_gain_per_s: 1.0             # floor for c when the budget is met without feedback
  last_step: nonlinear            # nonlinear: cancel the cart-pole's theta'' exactly; linear: an LTI controller
estimator:                        # Kalman filter as lqr's (same defaults): the "G" of LQG
  process_noise: 1.0
  measurement_noise: 1.0e-4
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  - {key: outer_lqr.Q.diag.0, range: [1.0e-1, 1.0e+7], scale: log}  # zeta; outer_lqr.R stays 1000
  - {key: outer_lqr.Q.diag.1, range: [1.0e-4, 1.0e+5], scale: log}  # eta (default 0)
  - {key: outer_lqr.R, range: [1.0, 1.0e+6], scale: log}
  - {key: backstepping.theta_per_newton_rad, range: [1.0e-4, 0.1], scale: log}
  - {key: backstepping.min_gain_per_s, range: [0.1, 100.0], scale: log}
  - {key: estimator.process_noise, range: [1.0e-3, 1.0e+5], scale: log}
  - {key: estimator.measurement_noise, range: [1.0e-9, 1.0e-1], scale: log}
