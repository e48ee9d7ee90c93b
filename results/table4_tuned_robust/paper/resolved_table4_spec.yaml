base_scenario: impulse_1N.yaml
stable_range_rad: 0.050000000000000003
pulse_bisection:
  start_s: 1
  duration_s: 0.10000000000000001
  noise_percent: 0
  max_N: 200
  relative_tolerance: 0.01
monte_carlo:
  plants: 200
  seed: 2020
  uncertainty: 0.29999999999999999
initial_angle_bisection:
  max_rad: 1.2
  relative_tolerance: 0.01
  duration_s: 6
noise_levels_percent: [0, 1, 5, 10]
figure_forces_N: [1, 2, 4, 6, 8]
