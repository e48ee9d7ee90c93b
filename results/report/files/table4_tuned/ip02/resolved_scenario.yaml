# Resolved from scenarios/impulse_1N.yaml for preset ip02 by ipbench table4.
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
      kp: 58.540595684577163
      ki: 301.76552021523105
      kd: 3.9455144072970536
      derivative_filter_s: 0.067162595533493089
    cart_loop:
      kp: 0.00013068923423799943
      kd: 0.00035114805096415766
      derivative_filter_s: 0.029269799416400739
    anti_windup:
      method: back_calculation
      tracking_time_s: 0
  fuzzy:
    type: fuzzy
    rule_base: builtin
    universes:
      theta_rad: 0.050000000000000003
      theta_dot_radps: 44.632533559995395
      x_m: 0.42865604953872671
      x_dot_mps: 2.8068077792358297
    output_gains:
      pendulum_N: 8.2968190496420142
      cart_N: 3.791858694385486
    derivative_filter:
      theta_s: 0.010128064478675413
      x_s: 2.1914354885374925
  lqr:
    type: lqr
    Q:
      - [3181.4812341746574, 0, 0, 0]
      - [0, 0.00010000000000000009, 0, 0]
      - [0, 0, 93355.826052544711, 0]
      - [0, 0, 0, 0.019053161003891095]
    R: 1
    ideal_full_state: false
    estimator:
      process_noise: 42.900356551029454
      measurement_noise: 0.0022179567989211069
  hinf:
    type: hinf
    Q:
      - [1.1836521426475752, 0, 0, 0]
      - [0, 0.00010000000000000009, 0, 0]
      - [0, 0, 424.02412604381527, 0]
      - [0, 0, 0, 0.0023502248434678608]
    R: 1
    disturbance_intensity: 0.0010000000000000002
    noise_intensity: 6.8769647597158704e-09
    gamma_margin: 0.25913293350484617
    gamma_rel_tol: 0.001
  fsmc:
    type: fsmc
    sliding_poles:
      - [-1.420876823325999, 0.12980098924469802]
      - [-1.420876823325999, -0.12980098924469802]
      - [-37.31037611652949, 0]
    reaching_rate_per_s: 16.159988398992688
    switching:
      boundary_layer_Ns: 0.054368396650362957
      gain_min_N: 0.10000000000000001
      gain_max_N: 0.51420896477305977
      adaptation_rate_Nps: 9
      fuzzy_gain: true
    rule_base: builtin
    estimator:
      process_noise: 0.0035879055221892976
      measurement_noise: 4.5673245665402928e-08
  blqg:
    type: blqg
    outer_lqr:
      Q:
        - [2.4412064233955122, 0]
        - [0, 0.0049098625541609637]
      R: 102.29496299310171
    backstepping:
      theta_per_newton_rad: 0.0052489316716414335
      disturbance_bound_N: 1
      min_gain_per_s: 28.643667178629613
      last_step: nonlinear
    estimator:
      process_noise: 0.095485024049332637
      measurement_noise: 2.9056265602060361e-06
  kfmpc:
    type: kfmpc
    outputs: [x, theta]
    ideal_full_state: false
    reference_preview: false
    laguerre:
      p: 195.88597532559294
      N: 5
    horizon_s: 1.0349545727530289
    q1:
      - [1226.989641302242]
      - [21748.966966107888]
    q_dx:
      - [13732.582222009811, 0.0055763162244081704, 0.069341477972510529, 0.0075484268292127926]
    R1: 1
    weighting:
      alpha: 6
      beta: 0
      correct_Q: true
    estimator:
      Q2: 15787.884130519591
      R2: 2.5198564326567435e-05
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
        - [6.703665299805798, 0, 0, 0]
        - [0, 0, 0, 0]
        - [0, 0, 195.46092264484938, 0]
        - [0, 0, 0, 0]
      R: 1
    reaching:
      disturbance_bound_N: 1
      switching_margin: 0.34414550628960361
      rate_per_s: 0.35217632878222488
    boundary_layer:
      noise_sigmas: 0.40079096116375401
      sample_factor: 2
      min_width: 9.9999999999999995e-07
    estimator:
      process_noise: 0.005224652247713504
      measurement_noise: 1.2437483441874806e-07
