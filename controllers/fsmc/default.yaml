# Defaults of the fsmc controller (the one place they live; each run echoes them into resolved_scenario.yaml).
#   s = c (x_hat - x_ref e1), c by Ackermann's formula from the sliding poles, c B = 1 (s in N s)
#   u = -(c A + eta c)(x_hat - x_ref e1) - alpha kappa(s / phi, s_dot / (eta phi)) sat(s / phi)
#   alpha' = adaptation_rate (|s| / phi - 1), alpha in [gain_min_N, gain_max_N], alpha(0) = gain_min_N
# kappa in [0, 1] from the fuzzy rule base, x_hat from a steady-state Kalman filter on the measured outputs.
# The values per preset come from the former tools/tuning program (git history before issue 11; README.md): the sliding poles and eta minimize the expected LQ cost of
# scenarios/impulse_1N.yaml on the sampled linear loop; the switching term follows documented rules (README.md).
# A custom plant gets the paper values.
sliding_poles: [[-1.8684, 1.76921], [-1.8684, -1.76921], [-4.2355, 0]]   # [re, im] of the three poles of the motion on s = 0 [1/s]
reaching_rate_per_s: 28.6838      # eta of the linear reaching law ds/dt = -eta s
switching:
  boundary_layer_Ns: 0.0122683      # phi
  gain_min_N: 0.1
  gain_max_N: 1.0                # the matched disturbance bound the design assumes (the paper's 1 N force)
  adaptation_rate_Nps: 9.0
  fuzzy_gain: true               # false: kappa = 1 (adaptive boundary-layer SMC without the fuzzy scheduler)
rule_base: builtin               # builtin = controllers/fsmc/gain_rules.fll (embedded), or a path to an FLL file
estimator:                       # the lqr baseline's Kalman filter weights
  process_noise: 1.0
  measurement_noise: 1.0e-4
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  # A complex pair is one pole and its mirror: `also` writes the conjugate.
  - {key: sliding_poles.0.0, range: [-100.0, -0.1], scale: log, also: [{key: sliding_poles.1.0}]}
  - {key: sliding_poles.0.1, range: [1.0e-2, 50.0], scale: log, also: [{key: sliding_poles.1.1, factor: -1}]}
  - {key: sliding_poles.2.0, range: [-300.0, -0.1], scale: log}
  - {key: reaching_rate_per_s, range: [0.1, 1000.0], scale: log}
  - {key: switching.boundary_layer_Ns, range: [1.0e-4, 1.0], scale: log}
  - {key: switching.gain_max_N, range: [0.1, 10.0], scale: log}
  - {key: estimator.process_noise, range: [1.0e-3, 1.0e+5], scale: log}
  - {key: estimator.measurement_noise, range: [1.0e-9, 1.0e-1], scale: log}
by_preset:
  paper: {sliding_poles: [[-1.8684, 1.76921], [-1.8684, -1.76921], [-4.2355, 0]], reaching_rate_per_s: 28.6838,
          switching: {boundary_layer_Ns: 0.0122683}}
  ctms: {sliding_poles: [[-1.02266, 3.8066], [-1.02266, -3.8066], [-38.8903, 0]], reaching_rate_per_s: 38.8902,
         switching: {boundary_layer_Ns: 0.0169814}}
