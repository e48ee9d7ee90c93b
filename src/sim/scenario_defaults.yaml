# Defaults of every scenario key: the one place they live (embedded into ipbench; src/sim/scenario.cpp reads a
# scenario over them and echoes the values it used into resolved_scenario.yaml). docs/scenarios.md documents the
# same keys; tests/sim/test_scenario_defaults.cpp fails when a key here is missing there or its default differs.
# `~` (null) marks a default computed from other keys; its comment says how.
# The plant's physical parameters (cart_mass_kg, ...) have no entry: they come from plant.preset (Table 2).
name: ~                          # scenario name, results go to results/<name>/; ~: the file name without .yaml
description: ""                  # free text for captions and metrics.json
duration_s: 6.0                  # simulated time [s]
seed: 1                          # seed of the sensor noise, the stochastic forces, the pulse trains and the input-delay jitter (the same for every controller)
plant:
  model: builtin                 # builtin, or the path of a cart-pole MJCF file (relative to the scenario)
  preset: ~                      # paper (Table 2), ctms, ip02 (Quanser IP02 in volts, its own MJCF) or none (keep the MJCF's values); ~: paper for builtin, else none
  slide_joint: cart_slide        # name of the cart's slide joint in the MJCF
  hinge_joint: pole_hinge        # name of the pole's hinge joint in the MJCF
  hinge_sign: 1                  # theta = hinge_sign * (qpos[hinge] - q0), q0 the upright hinge qpos (+1 or -1)
  actuator: ~                    # MJCF actuator u goes through (ctrl = u / gear; ctrlrange x gear saturates u); ~: none, u is a force on the slide dof (ip02: motor)
  input: ~                       # what u is: force (on the cart [N]) or actuator (plant.actuator's ctrl, e.g. a motor's volts); ~: actuator for ip02, else force
  input_unit: ~                  # unit of u in keys' docs, captions and metrics; ~: N for a force, V for ip02
  cart_friction_N: ~             # dry (Coulomb) friction of the cart, MuJoCo's frictionloss of the slide [N]; ~: the MJCF's
  hinge_friction_Nm: ~           # dry friction of the hinge, frictionloss [N m]; ~: the MJCF's
  hinge_damping_Nmsprad: ~       # viscous damping of the hinge [N m s/rad]; ~: the MJCF's
  motor_resistance_factor: 1.0   # factor on the armature resistance Rm of plant.actuator's DC motor (ip02): its gain and back-EMF / this [1]
  motor_constant_factor: 1.0     # factor on the motor constant Kt = Km of plant.actuator's DC motor (ip02): gain x this, back-EMF x its square [1]
  timestep_s: 0.001              # physics step [s]
  integrator: RK4                # MuJoCo integrator: RK4 or Euler
  design_model: auto             # design model: analytic, mujoco, or auto (analytic for builtin, else mujoco)
  initial_state:                 # state at t = 0
    x: 0.0                       # cart position [m]
    x_dot: 0.0                   # cart velocity [m/s]
    theta: 0.0                   # pole angle from upright [rad]
    theta_dot: 0.0               # pole angular velocity [rad/s]
control:
  period_s: 0.01                 # control period [s], a whole multiple of plant.timestep_s; u is held in between
  u_max: .inf                    # actuator saturation abs(u) <= u_max [plant.input_unit: N, or V on ip02]; .inf: unsaturated
  reference_preview_s: 0.0       # controllers see r(t + k period_s) up to this far ahead [s]; 0: r(t) only
  step_deadline_s: 1.0           # wall-clock limit of one compute() call in a worker process [s]; over it: controller_timeout
  run_deadline_s: 600.0          # wall-clock limit of one closed-loop run in a worker process [s]; over it: controller_timeout
  configure_deadline_s: 120.0    # wall-clock limit of one configure() (the design) in a worker process [s]
  worker_memory_MiB: 4096        # address space a worker may add to what it starts with for the controller's own allocations (the harness's control.trace_memory_MiB is added on top) [MiB]; over it: controller_out_of_memory
  trace_memory_MiB: 2048         # memory the harness may use for one run's trace and metrics, beside control.worker_memory_MiB [MiB]; a run that needs more is refused at load
  input_delay_s: 0.0             # transport delay of the applied u, a whole number of plant.timestep_s [s] (docs/plants.md); 0: none
  input_delay_max_s: ~           # jitter: each tick's u gets a delay drawn uniformly among the whole-step delays in [input_delay_s, input_delay_max_s] [s]; ~: input_delay_s (no jitter)
  computation_delay: false       # true: u computed from y at t_k is applied at t_k + period_s (adds to input_delay_s)
  actuator_lag_s: 0.0            # first-order lag tau of the actuator after saturation and delays: a' = (u - a) / tau, a = 0 at t = 0; the plant gets a [s] (docs/plants.md); 0: none
sensors:
  outputs: [x, theta]            # measured states, in the order controllers receive them
  full_scale:                    # the scale noise_percent refers to, per output
    x: 0.1                       # full scale of x [m]
    x_dot: 0.5                   # full scale of x_dot [m/s]
    theta: 0.05                  # full scale of theta, the paper's stable range [rad]
    theta_dot: 0.5               # full scale of theta_dot [rad/s]
  noise_percent: 0.0             # noise std of output i = noise_percent / 100 * full_scale_i [%]
  noise_std:                     # absolute noise std per output instead of noise_percent (not both)
    x: 0.0                       # noise std of x [m]
    x_dot: 0.0                   # noise std of x_dot [m/s]
    theta: 0.0                   # noise std of theta [rad]
    theta_dot: 0.0               # noise std of theta_dot [rad/s]
  delay_s:                       # measurement delay per output, a whole number of plant.timestep_s: at t the controller sees the state of t - delay (docs/plants.md)
    x: 0.0                       # delay of x [s]
    x_dot: 0.0                   # delay of x_dot [s]
    theta: 0.0                   # delay of theta [s]
    theta_dot: 0.0               # delay of theta_dot [s]
  resolution:                    # quantization step per output: y is rounded to the nearest whole number of steps, after the noise; 0: none
    x: 0.0                       # resolution of x [m]
    x_dot: 0.0                   # resolution of x_dot [m/s]
    theta: 0.0                   # resolution of theta [rad] (2 pi / 4096 for a 4096-count encoder)
    theta_dot: 0.0               # resolution of theta_dot [rad/s]
disturbance:                     # optional keys of an item of `disturbances:` (the list itself defaults to none)
  sine:
    start_s: 0.0                 # onset [s]
    end_s: .inf                  # end of the term [s]; .inf: the run's end
    phase_rad: 0.0               # phase of the sine [rad]
  stochastic:
    start_s: 0.0                 # onset [s]
    end_s: .inf                  # the force stops being driven here and keeps its value [s]; .inf: never
    sample_time_s: 0.01          # band limit: each white-noise sample is held this long [s]
  pulse_train:                   # random pulses: Poisson arrivals (rate_per_s, required), each of magnitude uniform in [amplitude_min_N, amplitude_N] (amplitude_N required), random sign
    start_s: 0.0                 # pulses start from here [s]
    end_s: .inf                  # ... until here (a pulse lasts its whole width) [s]; .inf: the run's end
    amplitude_min_N: 0.0         # smallest magnitude of a pulse [N]
    width_min_s: 0.05            # shortest pulse [s]
    width_max_s: 0.2             # longest pulse [s]; widths are uniform in [width_min_s, width_max_s]
failure:
  max_abs_theta_rad: 0.8         # the run fails once abs(theta) exceeds this [rad]
  rail_margin_m: 0.0             # the run fails once the cart is this close to a rail end [m]
metrics:
  band_fraction: 0.02            # settling band as a fraction of the peak abs(theta) [1]
  band_floor_rad: 0.002          # absolute floor of the settling band [rad]
  steady_window_s: 1.0           # steady-state error: mean over the last this many seconds [s]
reference:
  type: constant                 # cart position reference r(t): constant, step, sine or square
  constant:
    x_m: 0.0                     # r = x_m [m]
  step:
    initial_m: 0.0               # r before start_s [m]
    start_s: 0.0                 # time of the step [s]
  sine:
    offset_m: 0.0                # r before start_s, and the mean of the sine [m]
    phase_rad: 0.0               # phase at start_s [rad]
    start_s: 0.0                 # onset [s]
  square:
    offset_m: 0.0                # r before start_s, and the mean of the wave [m]
    phase_rad: 0.0               # phase at start_s [rad]
    start_s: 0.0                 # onset [s]
output:
  trace_period_s: ~              # rows of trace.csv every this many seconds [s]; ~: control.period_s
plugins: []                      # shared libraries with more controllers (relative to the scenario)
