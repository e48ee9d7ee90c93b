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
      kp: 49.990767568113355
      ki: 206.89804327210021
      kd: 32.138756910325071
      derivative_filter_s: 0.18816635385873148
    cart_loop:
      kp: 0.016190091109049901
      kd: 0.015772975610214342
      derivative_filter_s: 3.9021474469395603
    anti_windup:
      method: back_calculation
      tracking_time_s: 0
  fuzzy:
    type: fuzzy
    rule_base: builtin
    universes:
      theta_rad: 0.050000000000000003
      theta_dot_radps: 0.88918775066338307
      x_m: 0.85344974847653665
      x_dot_mps: 49.999999999999993
    output_gains:
      pendulum_N: 6.8038222588020387
      cart_N: 4.7531138163368372
    derivative_filter:
      theta_s: 0.098602735078029191
      x_s: 0.39460713497143102
  lqr:
    type: lqr
    Q:
      - [142.52098759129439, 0, 0, 0]
      - [0, 0.01422286735133043, 0, 0]
      - [0, 0, 9449.8086419319006, 0]
      - [0, 0, 0, 0.27521858977237523]
    R: 1
    ideal_full_state: false
    estimator:
      process_noise: 16.176712676292318
      measurement_noise: 6.9395461379766866e-05
  hinf:
    type: hinf
    Q:
      - [10.805613245007759, 0, 0, 0]
      - [0, 2.8477024389369774, 0, 0]
      - [0, 0, 46.203799645876828, 0]
      - [0, 0, 0, 0.025708383972691807]
    R: 1
    disturbance_intensity: 5.420718562040638
    noise_intensity: 0.00055896536219070334
    gamma_margin: 0.048712714370112736
    gamma_rel_tol: 0.001
  fsmc:
    type: fsmc
    sliding_poles:
      - [-1.9590868973896094, 0.48911113932584244]
      - [-1.9590868973896094, -0.48911113932584244]
      - [-0.92346024634458568, 0]
    reaching_rate_per_s: 3.9287039070410188
    switching:
      boundary_layer_Ns: 0.0055245081152323315
      gain_min_N: 0.10000000000000001
      gain_max_N: 0.57334579837596877
      adaptation_rate_Nps: 9
      fuzzy_gain: true
    rule_base: builtin
    estimator:
      process_noise: 1.0379099751702461
      measurement_noise: 5.1949276332656478e-05
  blqg:
    type: blqg
    outer_lqr:
      Q:
        - [204.03627374545584, 0]
        - [0, 0.0074713989028129778]
      R: 16395.889452993997
    backstepping:
      theta_per_newton_rad: 0.0076946628773689064
      disturbance_bound_N: 1
      min_gain_per_s: 0.79098339137156204
      last_step: nonlinear
    estimator:
      process_noise: 0.87781664323790431
      measurement_noise: 1.3142918681826274e-05
  kfmpc:
    type: kfmpc
    outputs: [x, theta]
    ideal_full_state: false
    reference_preview: false
    laguerre:
      p: 2.3160453702165342
      N: 12
    horizon_s: 0.20054899782896757
    q1:
      - [107512.14423943007]
      - [1649477.5709447693]
    q_dx:
      - [88220.062197176652, 32446.739447650722, 0.018256256926432259, 999999.99999999953]
    R1: 1
    weighting:
      alpha: 2
      beta: 0
      correct_Q: true
    estimator:
      Q2: 134.36850967397501
      R2: 6.8574090726905238e-06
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
        - [5.6303057368717626, 0, 0, 0]
        - [0, 0, 0, 0]
        - [0, 0, 57.433633401160691, 0]
        - [0, 0, 0, 0]
      R: 1
    reaching:
      disturbance_bound_N: 1
      switching_margin: 0.48593879427986747
      rate_per_s: 0.43494021211161266
    boundary_layer:
      noise_sigmas: 11.564327983264258
      sample_factor: 2
      min_width: 9.9999999999999995e-07
    estimator:
      process_noise: 0.25389589083680553
      measurement_noise: 1.9180347282684864e-05
