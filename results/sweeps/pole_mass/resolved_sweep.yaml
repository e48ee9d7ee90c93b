# Resolved from scenarios/sweeps/pole_mass.yaml by ipbench sweep: every default filled in.
base_scenario: ../impulse_1N.yaml
preset: ctms
controllers: [lqr, pid, kfmpc]
set: []
samples:
  count: 0
  seed: 1
  method: random
  keys: {}
summary:
  metrics: [max_abs_theta_rad, settling_time_s, max_abs_u, control_energy]
  quantiles: [0.05, 0.5, 0.95]
plot:
  metric: max_abs_theta_rad
axes:
  plant.pole_mass_kg:
    - 0.1
    - 0.15
    - 0.2
    - 0.25
    - 0.3
seeds:
  - 1
  - 2
