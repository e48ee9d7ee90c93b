# Defaults of `ipbench stress` (the one place they live; docs/stress.md explains them). A stress spec (--spec FILE)
# is read over this file: its keys replace these, its `effects:` entries are merged into these by name (a new name
# adds an effect, `NAME: ~` drops one), and every stress.json and resolved_stress.yaml echoes what was used.
controllers: ~            # the controllers to stress (~: the base scenario's; --controller overrides)
seeds:                    # the noise, jitter and disturbance seeds of every level (the scenario's `seed` per run)
  first: 3001             # seeds first, first + 1, ..., first + count - 1, the same for every controller and level
  count: 10               # N: a level's share is successes out of these (--seeds overrides)
  batch: 5                # seeds added to a level per round, until its verdict is decided (adaptive ladders)
success:                  # what one run must do to count as a success (the same for every controller)
  max_abs_theta_rad: 0.05 # abs(theta) stays within this, the paper's stable range [rad]
  settled: true           # the pole has settled (the 2 % band of metrics) by the end of the run
  max_abs_x_m: .inf       # abs(x) stays within this [m]; .inf: no limit
threshold: 0.9            # a level passes when its success share is at least this
adaptive: true            # false: the full grid (every level, all N seeds; what the adaptive ladder must equal)
only: []                 # the names of the effects to run ([]: every effect of `effects:`)
categories: [parameters, delay, sensors, actuator, friction, disturbance]  # the score's categories, one weight each
effect:                   # the defaults of every entry of `effects:`
  category: ~             # required: one of categories
  label: ~                # shown in tables and figures; ~: the effect's name
  unit: ""                # the unit of its levels, as shown
  keys: []                # scenario keys set to the level's value (several: all of them)
  set: []                 # KEY=TEXT assignments where {value} is replaced by the level's value
  append: {}              # LIST_KEY: ITEM, an item (with {value}) appended to the base scenario's list (e.g. disturbances)
  scale: absolute         # absolute: value = level x factor; relative: value = the base's value x (1 + level x factor);
                          # reciprocal: value = factor / level (e.g. encoder counts per revolution to a resolution)
  factor: 1.0             # see scale
  nominal: ~              # the level of the base scenario; ~: 0 for relative, else read from the base (keys[0])
  levels: []              # the ladder: levels below nominal form one side, those above the other, walked outward
  values: []              # instead of levels, a ladder of words (the first is nominal), e.g. [false, true]
  quantum: 0              # levels are whole multiples of this (delays: one physics step); 0: any
  refine: 0               # > 0: bisection between the last passing and first failing level down to this step
  presets: []             # the presets it applies to; []: every preset
  by_preset: {}           # PRESET: {KEY: VALUE}, fields that replace these for one preset (e.g. levels in volts)
effects:
  cart_mass:      {category: parameters, label: cart mass error, unit: "%", keys: [plant.cart_mass_kg], scale: relative, factor: 0.01, levels: [-50, 50], refine: 12.5}
  pole_mass:      {category: parameters, label: pole mass error, unit: "%", keys: [plant.pole_mass_kg], scale: relative, factor: 0.01, levels: [-50, 50], refine: 12.5}
  pole_com:       {category: parameters, label: pole centre-of-mass error, unit: "%", keys: [plant.pole_com_length_m], scale: relative, factor: 0.01, levels: [-50, 50], refine: 12.5}
  pole_inertia:   {category: parameters, label: pole inertia error, unit: "%", keys: [plant.pole_inertia_kgm2], scale: relative, factor: 0.01, levels: [-50, 50], refine: 12.5}
  cart_damping:   {category: parameters, label: cart damping error, unit: "%", keys: [plant.cart_damping_Nspm], scale: relative, factor: 0.01, levels: [-50, 50], refine: 12.5}
  hinge_damping:  {category: parameters, label: hinge damping, unit: "mN m s/rad", keys: [plant.hinge_damping_Nmsprad], factor: 0.001, levels: [5, 20],
                   by_preset: {ip02: {label: hinge damping error, unit: "%", scale: relative, factor: 0.01, levels: [-50, 50]}}}
  motor_resistance: {category: parameters, label: motor resistance error, unit: "%", keys: [plant.motor_resistance_factor], scale: relative, factor: 0.01, levels: [-50, 50], refine: 12.5, presets: [ip02]}
  motor_constant: {category: parameters, label: motor constant error, unit: "%", keys: [plant.motor_constant_factor], scale: relative, factor: 0.01, levels: [-50, 50], refine: 12.5, presets: [ip02]}
  input_delay:    {category: delay, label: input delay, unit: ms, keys: [control.input_delay_s], factor: 0.001, levels: [10, 20, 30, 40, 60], quantum: 1, refine: 1}
  measurement_delay: {category: delay, label: measurement delay, unit: ms, keys: [sensors.delay_s.x, sensors.delay_s.theta], factor: 0.001, levels: [10, 20, 30, 40, 60], quantum: 1}
  computation_delay: {category: delay, label: one-period computation delay, keys: [control.computation_delay], values: [false, true]}
  jitter:         {category: delay, label: input delay jitter (uniform 0 to), unit: ms, keys: [control.input_delay_max_s], factor: 0.001, nominal: 0, levels: [5, 10, 20, 40], quantum: 1}
  sensor_noise:   {category: sensors, label: sensor noise, unit: "% of full scale", keys: [sensors.noise_percent], levels: [1.5, 2, 3, 5, 10]}
  encoder_counts: {category: sensors, label: angle encoder counts per revolution, unit: counts, keys: [sensors.resolution.theta], scale: reciprocal, factor: 6.283185307179586, nominal: .inf, levels: [16384, 4096, 1024, 256]}
  actuator_lag:   {category: actuator, label: actuator lag (time constant), unit: ms, keys: [control.actuator_lag_s], factor: 0.001, nominal: 0, levels: [5, 10, 20, 40, 80]}
  saturation:     {category: actuator, label: input saturation, unit: N, keys: [control.u_max], levels: [5, 2, 1, 0.5],
                   by_preset: {ip02: {unit: V, levels: [6, 4, 2, 1]}}}
  cart_friction:  {category: friction, label: cart dry friction, unit: N, keys: [plant.cart_friction_N], levels: [0.02, 0.05, 0.1, 0.2, 0.5, 1]}
  hinge_friction: {category: friction, label: hinge dry friction, unit: mN m, keys: [plant.hinge_friction_Nm], factor: 0.001, levels: [0.2, 0.5, 1, 2, 5]}
  pulse_amplitude: {category: disturbance, label: pulse amplitude (the base's first disturbance), unit: N, keys: [disturbances.0.amplitude_N], levels: [1.5, 2, 3, 5, 10, 20]}
  random_pulses:  {category: disturbance, label: "random pulse train (0.5-3 s, 1 per s, 0.05-0.2 s) up to", unit: N, nominal: 0, levels: [0.5, 1, 2, 4, 8],
                   append: {disturbances: "{type: pulse_train, start_s: 0.5, end_s: 3.0, rate_per_s: 1.0, amplitude_N: {value}, width_min_s: 0.05, width_max_s: 0.2}"}}
