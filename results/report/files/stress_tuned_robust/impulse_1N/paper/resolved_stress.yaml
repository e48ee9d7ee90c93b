# Resolved by ipbench stress for preset paper: every default filled in.
controllers: []
seeds:
  first: 3001
  count: 10
  batch: 5
success:
  max_abs_theta_rad: 0.050000000000000003
  settled: true
  max_abs_x_m: .inf
threshold: 0.90000000000000002
adaptive: true
only: []
categories: [parameters, delay, sensors, actuator, friction, disturbance]
effect:
  category: ~
  label: ~
  unit: ""
  keys: []
  set: []
  append: {}
  scale: absolute
  factor: 1.0
  nominal: ~
  levels: []
  values: []
  quantum: 0
  refine: 0
  presets: []
  by_preset: {}
effects:
  cart_mass:
    category: parameters
    label: cart mass error
    unit: "%"
    keys: [plant.cart_mass_kg]
    set: []
    append: {}
    scale: relative
    factor: 0.01
    nominal: ~
    levels: [-50, 50]
    values: []
    quantum: 0
    refine: 12.5
    presets: []
    by_preset: {}
  pole_mass:
    category: parameters
    label: pole mass error
    unit: "%"
    keys: [plant.pole_mass_kg]
    set: []
    append: {}
    scale: relative
    factor: 0.01
    nominal: ~
    levels: [-50, 50]
    values: []
    quantum: 0
    refine: 12.5
    presets: []
    by_preset: {}
  pole_com:
    category: parameters
    label: pole centre-of-mass error
    unit: "%"
    keys: [plant.pole_com_length_m]
    set: []
    append: {}
    scale: relative
    factor: 0.01
    nominal: ~
    levels: [-50, 50]
    values: []
    quantum: 0
    refine: 12.5
    presets: []
    by_preset: {}
  pole_inertia:
    category: parameters
    label: pole inertia error
    unit: "%"
    keys: [plant.pole_inertia_kgm2]
    set: []
    append: {}
    scale: relative
    factor: 0.01
    nominal: ~
    levels: [-50, 50]
    values: []
    quantum: 0
    refine: 12.5
    presets: []
    by_preset: {}
  cart_damping:
    category: parameters
    label: cart damping error
    unit: "%"
    keys: [plant.cart_damping_Nspm]
    set: []
    append: {}
    scale: relative
    factor: 0.01
    nominal: ~
    levels: [-50, 50]
    values: []
    quantum: 0
    refine: 12.5
    presets: []
    by_preset: {}
  hinge_damping:
    category: parameters
    label: hinge damping
    unit: mN m s/rad
    keys: [plant.hinge_damping_Nmsprad]
    set: []
    append: {}
    scale: absolute
    factor: 0.001
    nominal: ~
    levels: [5, 20]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  input_delay:
    category: delay
    label: input delay
    unit: ms
    keys: [control.input_delay_s]
    set: []
    append: {}
    scale: absolute
    factor: 0.001
    nominal: ~
    levels: [10, 20, 30, 40, 60]
    values: []
    quantum: 1
    refine: 1
    presets: []
    by_preset: {}
  measurement_delay:
    category: delay
    label: measurement delay
    unit: ms
    keys: [sensors.delay_s.x, sensors.delay_s.theta]
    set: []
    append: {}
    scale: absolute
    factor: 0.001
    nominal: ~
    levels: [10, 20, 30, 40, 60]
    values: []
    quantum: 1
    refine: 0
    presets: []
    by_preset: {}
  computation_delay:
    category: delay
    label: one-period computation delay
    unit: ""
    keys: [control.computation_delay]
    set: []
    append: {}
    scale: absolute
    factor: 1
    nominal: ~
    levels: []
    values: [false, true]
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  jitter:
    category: delay
    label: input delay jitter (uniform 0 to)
    unit: ms
    keys: [control.input_delay_max_s]
    set: []
    append: {}
    scale: absolute
    factor: 0.001
    nominal: 0
    levels: [5, 10, 20, 40]
    values: []
    quantum: 1
    refine: 0
    presets: []
    by_preset: {}
  sensor_noise:
    category: sensors
    label: sensor noise
    unit: "% of full scale"
    keys: [sensors.noise_percent]
    set: []
    append: {}
    scale: absolute
    factor: 1
    nominal: ~
    levels: [1.5, 2, 3, 5, 10]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  encoder_counts:
    category: sensors
    label: angle encoder counts per revolution
    unit: counts
    keys: [sensors.resolution.theta]
    set: []
    append: {}
    scale: reciprocal
    factor: 6.2831853071795862
    nominal: .inf
    levels: [16384, 4096, 1024, 256]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  actuator_lag:
    category: actuator
    label: actuator lag (time constant)
    unit: ms
    keys: [control.actuator_lag_s]
    set: []
    append: {}
    scale: absolute
    factor: 0.001
    nominal: 0
    levels: [5, 10, 20, 40, 80]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  saturation:
    category: actuator
    label: input saturation
    unit: N
    keys: [control.u_max]
    set: []
    append: {}
    scale: absolute
    factor: 1
    nominal: ~
    levels: [5, 2, 1, 0.5]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  cart_friction:
    category: friction
    label: cart dry friction
    unit: N
    keys: [plant.cart_friction_N]
    set: []
    append: {}
    scale: absolute
    factor: 1
    nominal: ~
    levels: [0.02, 0.05, 0.1, 0.2, 0.5, 1]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  hinge_friction:
    category: friction
    label: hinge dry friction
    unit: mN m
    keys: [plant.hinge_friction_Nm]
    set: []
    append: {}
    scale: absolute
    factor: 0.001
    nominal: ~
    levels: [0.2, 0.5, 1, 2, 5]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  pulse_amplitude:
    category: disturbance
    label: pulse amplitude (the base's first disturbance)
    unit: N
    keys: [disturbances.0.amplitude_N]
    set: []
    append: {}
    scale: absolute
    factor: 1
    nominal: ~
    levels: [1.5, 2, 3, 5, 10, 20]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
  random_pulses:
    category: disturbance
    label: random pulse train (0.5-3 s, 1 per s, 0.05-0.2 s) up to
    unit: N
    keys: []
    set: []
    append: {disturbances: "{type: pulse_train, start_s: 0.5, end_s: 3.0, rate_per_s: 1.0, amplitude_N: {value}, width_min_s: 0.05, width_max_s: 0.2}"}
    scale: absolute
    factor: 1
    nominal: 0
    levels: [0.5, 1, 2, 4, 8]
    values: []
    quantum: 0
    refine: 0
    presets: []
    by_preset: {}
preset: paper
