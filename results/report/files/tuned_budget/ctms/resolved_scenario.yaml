# Resolved from scenarios/impulse_1N.yaml by ipbench tune: every default filled in.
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
tuning:
  budget_episodes: 3840
  seed: 1
  restarts: 1
  population: 12
  step_size: 0.10000000000000001
  episodes:
    seeds: [1001, 1002]
    plants: 0
    plant_uncertainty: 0.29999999999999999
    plant_seed: 101
    variants: []
  validation_seeds: [3001, 3002, 3003, 3004, 3005, 3006, 3007, 3008]
  test_seeds: [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008]
  budget_curve: [240, 480, 960, 1920, 3840]
  cost:
    theta_weight: 10000
    x_weight: 100
    u_weight: 1
    failure_penalty: 100
  front:
    enabled: false
    effort: energy
    method: nsga2
    effort_margin: 0.050000000000000003
    population: 48
    objectives: [settling, peak]
    levels: [0.4, 1.0, 3.0]
    finalists: 24
    max_points: 16
    budget_episodes: 7680
