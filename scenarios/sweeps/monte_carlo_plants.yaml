# How often does each controller fail over random plants? 500 Latin-hypercube plants (pole mass, pole length,
# cart mass and damping within +/-30 % of ctms) x the eight built-ins, one seed each: 4,000 runs.
#   build/ipbench sweep scenarios/sweeps/monte_carlo_plants.yaml --jobs 2
# At cluster scale: `ipbench slurm sweep --tasks N ...` (docs/slurm.md); raise samples.count to 10000.
base_scenario: ../impulse_1N.yaml
preset: ctms
controllers: [lqr, pid, fuzzy, fsmc, hinf, smc, blqg, kfmpc]
seeds: [7]
samples:
  count: 500
  seed: 2026
  method: latin_hypercube
  keys:
    plant.pole_mass_kg: {distribution: uniform, low: 0.14, high: 0.26}
    plant.pole_com_length_m: {distribution: uniform, low: 0.21, high: 0.39}
    plant.cart_mass_kg: {distribution: uniform, low: 0.35, high: 0.65}
    plant.cart_damping_Nspm: {distribution: uniform, low: 0.07, high: 0.13}
summary:
  metrics: [max_abs_theta_rad, settling_time_s, control_energy]
