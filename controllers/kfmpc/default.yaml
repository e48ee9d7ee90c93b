# Defaults of the kfmpc controller (the one place they live; each run echoes them into resolved_scenario.yaml).
# Augmented state x_a = [dx_m/dt; y] (paper eqs. 14-18), input du/dt; u is the cart force [N].
# The paper gives no p, N, T_p or sample time: the values below come from the sweep in results/kfmpc_sweep/
# (scripts/kfmpc_sweep.sh); controllers/kfmpc/README.md says why.
outputs: [x, theta]      # measured outputs that feed the augmented model (any subset of sensors.outputs)
ideal_full_state: false  # diagnostic: x_a from the true plant state instead of the Kalman filter
reference_preview: false # track r(t + tau) over the horizon (needs control.reference_preview_s >= horizon_s)
laguerre:
  p: 6.0                 # scaling pole of the Laguerre network [1/s]
  N: 8                   # number of Laguerre functions
horizon_s: 2.0           # prediction horizon T_p [s]
q1: [1000.0, 1000.0]     # Q1 = C^T diag(q1) C (Table 3): one per output (x, theta), or one number for all
q_dx: [0.0, 0.0, 0.0, 0.0]  # weights on the rate states dx_m/dt = [x_dot, x_ddot, theta_dot, theta_ddot]
R1: 1.0                  # weight of du/dt (Table 3)
weighting:               # Wang ch. 8: the cost is weighted by e^{-2 alpha t}, i.e. the design runs on A - alpha I
  alpha: 6.0             # [1/s]; just above the plant's unstable pole keeps Omega well conditioned (by_preset)
  beta: 0.0              # prescribed degree of stability [1/s]: LQR-limit poles left of -beta
  correct_Q: true        # Q -> Q + 2 (alpha + beta) P so the gain still tends to the unweighted LQR gain
estimator:
  Q2: 1.0e+5             # intensity of eps = dF/dt, eq. 23 [N^2/s]; Table 3's 0.01 fails impulse_1N (README.md)
  R2: 0.0025             # measurement-noise intensity per output (Table 3); a number or one per output
  regularization: 0.0    # eps_r: process noise G Q2 G^T + eps_r S S^T; needed for the deterministic form
  disturbance_model: stochastic   # stochastic (eq. 23, G = [B_d; 0]) | deterministic (eq. 20, no G)
quadrature:
  tolerance: 1.0e-6      # Simpson + one Richardson step; the step is halved until K_mpc's relative error estimate is below this
  max_intervals: 16384
  prediction: exponential  # exponential (block matrix exponential) | recursion (eq. 30, the paper's way)
constraints:             # Hildreth's QP on eta each sample (Wang ch. 7); off by default, like the paper
  enabled: false
  u_max: .inf            # |u| bound [in the input's unit, plant.input_unit: N or V]
  du_max_per_s: .inf     # |du/dt| bound [input unit per second]
  points_s: [0.0]        # times in the horizon at which the bounds are imposed [s]; later ones: see README.md
  max_iterations: 100
  tolerance: 1.0e-6      # Hildreth stops when no multiplier moves by more than this (relative)
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  - {key: q1.0, range: [1.0, 1.0e+8], scale: log}            # x; R1 stays 1
  - {key: q1.1, range: [1.0, 1.0e+8], scale: log}            # theta
  - {key: q_dx.0, range: [1.0e-3, 1.0e+6], scale: log}       # x_dot (default 0: the search starts at the floor)
  - {key: q_dx.1, range: [1.0e-3, 1.0e+6], scale: log}       # x_ddot
  - {key: q_dx.2, range: [1.0e-3, 1.0e+6], scale: log}       # theta_dot
  - {key: q_dx.3, range: [1.0e-3, 1.0e+6], scale: log}       # theta_ddot
  - {key: laguerre.p, range: [0.5, 200.0], scale: log}
  - {key: laguerre.N, range: [2, 12], type: integer}
  - {key: horizon_s, range: [0.2, 5.0], scale: log}
  - {key: estimator.Q2, range: [1.0, 1.0e+9], scale: log}
  - {key: estimator.R2, range: [1.0e-8, 1.0e-1], scale: log}
by_preset:               # alpha just above each preset's unstable pole (paper +1.37 rad/s, ctms +5.57 rad/s)
  paper: {weighting: {alpha: 2.0}}
  ctms: {weighting: {alpha: 6.0}}
