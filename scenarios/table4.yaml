# What `ipbench table4` measures (docs/table4.md explains every row). Scenario paths are relative to this file.
base_scenario: impulse_1N.yaml         # the 1 N, 0.1 s pulse at t = 1 s with 1 % noise, 6 s
stable_range_rad: 0.05                 # the paper's stable range for |theta|
noise_levels_percent: [0, 1, 5, 10]    # the paper's single "noise %" column becomes this sweep
pulse_bisection:                       # largest 0.1 s pulse that keeps |theta| within the stable range
  start_s: 1.0
  duration_s: 0.1
  noise_percent: 0                     # noise-free, so the answer is a property of the loop, not of one draw
  max_N: 200.0
  relative_tolerance: 0.01
monte_carlo:                           # the base scenario on perturbed plants, controller designed on the nominal one
  plants: 200
  seed: 2020
  uncertainty: 0.3                     # each of M, m, I, l, b uniform in [1 - u, 1 + u] x nominal
initial_angle_bisection:               # largest initial theta the nonlinear plant is brought back from
  max_rad: 1.2
  relative_tolerance: 0.01
  duration_s: 6.0
figure_forces_N: [1, 2, 4, 6, 8]       # Fig. 7: pulse amplitudes
