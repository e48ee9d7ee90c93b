# The base scenario of the stress, resolved.
name: impulse_1N
description: 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise on x and theta
duration_s: 6
seed: 1
plant:
  model: builtin
  preset: paper
  cart_mass_kg: 0.5
  pole_mass_kg: 0.20000000000000001
  pole_inertia_kgm2: 0.29999999999999999
  pole_com_length_m: 0.29999999999999999
  cart_damping_Nspm: 0.10000000000000001
  gravity_mps2: 9.8000000000000007
  slide_joint: cart_slide
  hinge_joint: pole_hinge
  actuator: ~
  input: force
  input_unit: N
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
      kp: 69.970925116509974
      ki: 319.53132849004481
      kd: 37.142158139492224
      derivative_filter_s: 0.18100883326034761
    cart_loop:
      kp: 0.003697131538220553
      kd: 0.052301933559958186
      derivative_filter_s: 4.9059351825053117
    anti_windup:
      method: back_calculation
      tracking_time_s: 0
  fuzzy:
    type: fuzzy
    rule_base: builtin
    universes:
      theta_rad: 0.050000000000000003
      theta_dot_radps: 0.74733731692004801
      x_m: 0.10794018555126005
      x_dot_mps: 49.999999999999993
    output_gains:
      pendulum_N: 6.8212116694099159
      cart_N: 0.37543986638937116
    derivative_filter:
      theta_s: 0.054825561394754543
      x_s: 9.9999999999999929
  lqr:
    type: lqr
    Q:
      - [1415.8831466337861, 0, 0, 0]
      - [0, 1.8633517451746278, 0, 0]
      - [0, 0, 2518345.2088733544, 0]
      - [0, 0, 0, 0.00087847812574173227]
    R: 1
    ideal_full_state: false
    estimator:
      process_noise: 0.12508256849332261
      measurement_noise: 0.00029898441703893254
  hinf:
    type: hinf
    Q:
      - [2.1395889017554981, 0, 0, 0]
      - [0, 369.17974029170199, 0, 0]
      - [0, 0, 87.882669520043009, 0]
      - [0, 0, 0, 0.00076587417759143368]
    R: 1
    disturbance_intensity: 3.7748976081140322
    noise_intensity: 0.0054388588747562184
    gamma_margin: 0.077589071231915857
    gamma_rel_tol: 0.001
  fsmc:
    type: fsmc
    sliding_poles:
      - [-15.442746523820938, 0.63623761588285133]
      - [-15.442746523820938, -0.63623761588285133]
      - [-0.10000000000000006, 0]
    reaching_rate_per_s: 2.0059773093661373
    switching:
      boundary_layer_Ns: 0.32339555001988157
      gain_min_N: 0.10000000000000001
      gain_max_N: 0.1218081324911236
      adaptation_rate_Nps: 9
      fuzzy_gain: true
    rule_base: builtin
    estimator:
      process_noise: 6.0171017021035675
      measurement_noise: 0.002192652518937323
  blqg:
    type: blqg
    outer_lqr:
      Q:
        - [2.5493630127308111, 0]
        - [0, 9474.1492532755783]
      R: 265.35665595649147
    backstepping:
      theta_per_newton_rad: 0.023447458229755986
      disturbance_bound_N: 1
      min_gain_per_s: 0.20448286685771128
      last_step: nonlinear
    estimator:
      process_noise: 9.7307437884413375
      measurement_noise: 0.0063323045039826494
  kfmpc:
    type: kfmpc
    outputs: [x, theta]
    ideal_full_state: false
    reference_preview: false
    laguerre:
      p: 35.252852758172203
      N: 5
    horizon_s: 0.20000000000000001
    q1:
      - [42177038.529596984]
      - [100000000]
    q_dx:
      - [53.550929908942585, 0.0042318878501322061, 0.001988818039617635, 30.943291265233732]
    R1: 1
    weighting:
      alpha: 2
      beta: 0
      correct_Q: true
    estimator:
      Q2: 1.9175133440556149
      R2: 0.011954417259771229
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
        - [959847.88693001145, 0, 0, 0]
        - [0, 0, 0, 0]
        - [0, 0, 452.16782257675999, 0]
        - [0, 0, 0, 0]
      R: 1
    reaching:
      disturbance_bound_N: 1
      switching_margin: 2.07667187923089
      rate_per_s: 0.39817850483359812
    boundary_layer:
      noise_sigmas: 7.8721207163538907
      sample_factor: 2
      min_width: 9.9999999999999995e-07
    estimator:
      process_noise: 0.0010000000000000002
      measurement_noise: 3.4101100358477041e-06
