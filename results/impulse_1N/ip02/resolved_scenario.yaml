# Resolved from scenarios/impulse_1N.yaml by ipbench run: every default filled in.
name: impulse_1N
description: 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise on x and theta
duration_s: 6
seed: 1
plant:
  model: builtin
  preset: ip02
  cart_mass_kg: 0.56999999999999995
  pole_mass_kg: 0.23000000000000001
  pole_inertia_kgm2: 0.0078825923916666669
  pole_com_length_m: 0.33019999999999999
  cart_damping_Nspm: 4.2999999999999998
  gravity_mps2: 9.8100000000000005
  slide_joint: cart_slide
  hinge_joint: pole_hinge
  actuator: motor
  input: actuator
  input_unit: V
  cart_friction_N: ~
  hinge_friction_Nm: ~
  hinge_damping_Nmsprad: ~
  motor_resistance_factor: 1
  motor_constant_factor: 1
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
  u_max: .inf
  reference_preview_s: 0
  step_deadline_s: 1
  run_deadline_s: 600
  configure_deadline_s: 120
  worker_memory_MiB: 4096
  trace_memory_MiB: 2048
  input_delay_s: 0
  input_delay_max_s: 0
  computation_delay: false
  actuator_lag_s: 0
sensors:
  outputs: [x, theta]
  full_scale:
    x: 0.10000000000000001
    theta: 0.050000000000000003
  noise_percent: 1
  delay_s:
    x: 0
    theta: 0
  resolution:
    x: 0
    theta: 0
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
  pid:
    type: pid
    cascade: true
    theta_loop:
      kp: 10.7217
      ki: 789.06700000000001
      kd: 63.497900000000001
      derivative_filter_s: 0.18352499999999999
    cart_loop:
      kp: 0.0148197
      kd: 0.060985200000000003
      derivative_filter_s: 2.0688599999999999
    anti_windup:
      method: back_calculation
      tracking_time_s: 0
  fuzzy:
    type: fuzzy
    rule_base: builtin
    universes:
      theta_rad: 0.050000000000000003
      theta_dot_radps: 0.97095600000000004
      x_m: 0.5
      x_dot_mps: 0.75893299999999997
    output_gains:
      pendulum_N: 17.116700000000002
      cart_N: 10.706200000000001
    derivative_filter:
      theta_s: 0.101012
      x_s: 0.71418800000000005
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
  hinf:
    type: hinf
    Q:
      - [1000, 0, 0, 0]
      - [0, 0, 0, 0]
      - [0, 0, 1000, 0]
      - [0, 0, 0, 0]
    R: 1
    disturbance_intensity: 1
    noise_intensity: 0.0001
    gamma_margin: 0.10000000000000001
    gamma_rel_tol: 0.001
  fsmc:
    type: fsmc
    sliding_poles:
      - [-1.8684000000000001, 1.7692099999999999]
      - [-1.8684000000000001, -1.7692099999999999]
      - [-4.2355, 0]
    reaching_rate_per_s: 28.683800000000002
    switching:
      boundary_layer_Ns: 0.012268299999999999
      gain_min_N: 0.10000000000000001
      gain_max_N: 1
      adaptation_rate_Nps: 9
      fuzzy_gain: true
    rule_base: builtin
    estimator:
      process_noise: 1
      measurement_noise: 0.0001
  blqg:
    type: blqg
    outer_lqr:
      Q:
        - [1000, 0]
        - [0, 0]
      R: 1000
    backstepping:
      theta_per_newton_rad: 0.01
      disturbance_bound_N: 1
      min_gain_per_s: 1
      last_step: nonlinear
    estimator:
      process_noise: 1
      measurement_noise: 0.0001
  kfmpc:
    type: kfmpc
    outputs: [x, theta]
    ideal_full_state: false
    reference_preview: false
    laguerre:
      p: 6
      N: 8
    horizon_s: 2
    q1:
      - [1000]
      - [1000]
    q_dx:
      - [0, 0, 0, 0]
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
      u_max: .inf
      du_max_per_s: .inf
      points_s: [0.0]
      max_iterations: 100
      tolerance: 9.9999999999999995e-07
  smc:
    type: smc
    surface:
      Q:
        - [1000, 0, 0, 0]
        - [0, 0, 0, 0]
        - [0, 0, 1000, 0]
        - [0, 0, 0, 0]
      R: 1
    reaching:
      disturbance_bound_N: 1
      switching_margin: 0.5
      rate_per_s: 0
    boundary_layer:
      noise_sigmas: 3
      sample_factor: 2
      min_width: 9.9999999999999995e-07
    estimator:
      process_noise: 1
      measurement_noise: 0.0001
