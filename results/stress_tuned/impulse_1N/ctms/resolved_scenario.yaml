# The base scenario of the stress, resolved.
name: impulse_1N
description: 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise on x and theta
duration_s: 6
seed: 1
plant:
  model: builtin
  preset: ctms
  cart_mass_kg: 0.5
  pole_mass_kg: 0.20000000000000001
  pole_inertia_kgm2: 0.0060000000000000001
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
      kp: 77.190295095434593
      ki: 203.75155718262417
      kd: 4.6013820172279178
      derivative_filter_s: 0.025202965250694664
    cart_loop:
      kp: 0.011229272269480697
      kd: 0.053812027677322287
      derivative_filter_s: 0.7162485770031829
    anti_windup:
      method: back_calculation
      tracking_time_s: 0
  fuzzy:
    type: fuzzy
    rule_base: builtin
    universes:
      theta_rad: 0.050000000000000003
      theta_dot_radps: 1.788838564481029
      x_m: 0.39853347270289718
      x_dot_mps: 0.30811607859069962
    output_gains:
      pendulum_N: 5.3098816774332374
      cart_N: 3.1876736627564304
    derivative_filter:
      theta_s: 0.016963121138739944
      x_s: 0.46824436533415792
  lqr:
    type: lqr
    Q:
      - [2314.1750723487576, 0, 0, 0]
      - [0, 0.0038569877012990389, 0, 0]
      - [0, 0, 262330.85565287271, 0]
      - [0, 0, 0, 0.54295266126851838]
    R: 1
    ideal_full_state: false
    estimator:
      process_noise: 4.2257871904951436
      measurement_noise: 0.00034816008785519396
  hinf:
    type: hinf
    Q:
      - [41.813005174034792, 0, 0, 0]
      - [0, 0.00010000000000000009, 0, 0]
      - [0, 0, 1269.2396358470155, 0]
      - [0, 0, 0, 0.00016111136204888035]
    R: 1
    disturbance_intensity: 0.71898543517438185
    noise_intensity: 2.5436963247745859e-06
    gamma_margin: 0.25465729514535135
    gamma_rel_tol: 0.001
  fsmc:
    type: fsmc
    sliding_poles:
      - [-0.93924921414762419, 0.23054751269132798]
      - [-0.93924921414762419, -0.23054751269132798]
      - [-22.927371713473246, 0]
    reaching_rate_per_s: 26.246947324150792
    switching:
      boundary_layer_Ns: 0.41806818717104083
      gain_min_N: 0.10000000000000001
      gain_max_N: 0.12832327936617136
      adaptation_rate_Nps: 9
      fuzzy_gain: true
    rule_base: builtin
    estimator:
      process_noise: 0.002300069541743882
      measurement_noise: 1.7701167853173524e-08
  blqg:
    type: blqg
    outer_lqr:
      Q:
        - [2.9237402870418587, 0]
        - [0, 0.19389596882706606]
      R: 98.845540918208513
    backstepping:
      theta_per_newton_rad: 0.0061292126385746916
      disturbance_bound_N: 1
      min_gain_per_s: 7.2165607109136074
      last_step: nonlinear
    estimator:
      process_noise: 0.56526196451424982
      measurement_noise: 5.5520358889912472e-06
  kfmpc:
    type: kfmpc
    outputs: [x, theta]
    ideal_full_state: false
    reference_preview: false
    laguerre:
      p: 44.69935052686963
      N: 4
    horizon_s: 1.3595230112338745
    q1:
      - [68.158498790952862]
      - [2081465.3583082072]
    q_dx:
      - [1242.4574317810141, 0.47875208693317034, 0.12729081557930047, 376.16628281802525]
    R1: 1
    weighting:
      alpha: 6
      beta: 0
      correct_Q: true
    estimator:
      Q2: 45039906.749163426
      R2: 0.085627485014209984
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
        - [111.64387055739698, 0, 0, 0]
        - [0, 0, 0, 0]
        - [0, 0, 4177.0372828430409, 0]
        - [0, 0, 0, 0]
      R: 1
    reaching:
      disturbance_bound_N: 1
      switching_margin: 2.3457015747807004
      rate_per_s: 0.33115356702291981
    boundary_layer:
      noise_sigmas: 0.43770847458311396
      sample_factor: 2
      min_width: 9.9999999999999995e-07
    estimator:
      process_noise: 0.0011213920134662534
      measurement_noise: 1.5829863075489326e-08
