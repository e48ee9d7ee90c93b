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
