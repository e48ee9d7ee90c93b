# Defaults of the hinf controller (the one place they live; each run echoes them into resolved_scenario.yaml).
# State order: x [m], x_dot [m/s], theta [rad], theta_dot [rad/s]; u is the cart force [N]. README.md explains
# the generalized plant: z = [Q^1/2 x; R^1/2 u], w = [d; n], d the force disturbance, n the sensor noise.
# Presets: no by_preset section is needed. These are the inputs of the design procedure; the gains it computes
# differ per preset (paper, ctms) and are listed per preset in README.md and by `ipbench design --preset P`.
Q: {diag: [1000.0, 0.0, 1000.0, 0.0]}  # performance weight on the state (Table 3's Q1 = 1000 C^T C, as lqr)
R: 1.0                                 # performance weight on u (Table 3's R1, as lqr)
disturbance_intensity: 1.0             # W [N^2 s]: d enters like u through W^1/2 B (lqr's estimator.process_noise)
noise_intensity: 1.0e-4                # V per measured output: y = C x + V^1/2 n (lqr's estimator.measurement_noise)
gamma_margin: 0.1                      # synthesize at gamma = (1 + gamma_margin) gamma_opt
gamma_rel_tol: 1.0e-3                  # bisection stops when gamma_feasible / gamma_infeasible - 1 <= this
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  - {key: Q.diag.0, range: [1.0e-2, 1.0e+6], scale: log}     # x; R stays 1
  - {key: Q.diag.1, range: [1.0e-4, 1.0e+4], scale: log}     # x_dot
  - {key: Q.diag.2, range: [1.0e-1, 1.0e+7], scale: log}     # theta
  - {key: Q.diag.3, range: [1.0e-4, 1.0e+4], scale: log}     # theta_dot
  - {key: disturbance_intensity, range: [1.0e-3, 1.0e+5], scale: log}
  - {key: noise_intensity, range: [1.0e-9, 1.0e-1], scale: log}
  - {key: gamma_margin, range: [1.0e-2, 10.0], scale: log}
