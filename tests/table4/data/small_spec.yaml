# A small table4 work list for tests: the real code paths with few runs.
base_scenario: small_base.yaml
stable_range_rad: 0.05
noise_levels_percent: [0, 5]
pulse_bisection: {start_s: 1.0, duration_s: 0.1, noise_percent: 0, max_N: 50.0, relative_tolerance: 0.05}
monte_carlo: {plants: 6, seed: 7, uncertainty: 0.3}
initial_angle_bisection: {max_rad: 0.4, relative_tolerance: 0.1, duration_s: 4.0}
figure_forces_N: [1, 3]
