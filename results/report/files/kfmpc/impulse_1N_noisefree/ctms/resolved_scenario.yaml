# Resolved from scenarios/impulse_1N_noisefree.yaml by ipbench run: every default filled in.
name: impulse_1N_noisefree
description: 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, no sensor noise
duration_s: 6
seed: 1
plant:
  model: builtin
  preset: paper
  cart_mass_kg: 0.5
  pole_mass_kg: 0.20000000000000001
  pole_inertia_kgm2: 0.0060000000000000001
  pole_com_length_m: 0.29999999999999999
  cart_damping_Nspm: 0.10000000000000001
  gravity_mps2: 9.8000000000000007
  slide_joint: cart_slide
  hinge_joint: pole_hinge
  hinge_sign: 1
  timestep_s: 0.001
  integrator: RK4
  design_model: auto
  initial_state:
    x: 0
    x_dot: 0
    theta: 0
    theta_dot: 0
control:
  period_s: 0.01
  u_max_N: .inf
  reference_preview_s: 0
sensors:
  outputs: [x, theta]
  full_scale:
    x: 0.10000000000000001
    theta: 0.050000000000000003
  noise_percent: 0
disturbances:
  - type: pulse
    start_s: 1
    duration_s: 0.10000000000000001
    amplitude_N: 1
failure:
  max_abs_theta_rad: 0.80000000000000004
  rail_margin_m: 0
metrics:
  band_fraction: 0.02
  band_floor_rad: 0.002
  steady_window_s: 1
reference:
  type: constant
  x_m: 0
output:
  trace_period_s: 0.01
plugins: []
controllers:
  kfmpc:
    type: kfmpc
    outputs: [x, theta]
    ideal_full_state: false
    reference_preview: false
    laguerre:
      p: 6
      N: 8
    horizon_s: 2
    q1: 1000
    R1: 1
    weighting:
      alpha: 6
      beta: 0
      correct_Q: true
    estimator:
      Q2: 100000
      R2: 0.0025000000000000001
      regularization: 0
      disturbance_model: stochastic
    quadrature:
      tolerance: 9.9999999999999995e-07
      max_intervals: 16384
      prediction: exponential
    constraints:
      enabled: false
      u_max_N: .inf
      du_max_Nps: .inf
      points_s: [0.0]
      max_iterations: 100
      tolerance: 9.9999999999999995e-07
  lqr:
    type: lqr
    Q:
      - [1000, 0, 0, 0]
      - [0, 0, 0, 0]
      - [0, 0, 1000, 0]
      - [0, 0, 0, 0]
    R: 1
    ideal_full_state: false
    estimator:
      process_noise: 1
      measurement_noise: 0.0001
