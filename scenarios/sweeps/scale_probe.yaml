# The work of docs/scale.md's measurements: the eight built-ins on 8 Latin-hypercube plants (+/-30 % of ctms),
# one seed each: 64 runs of impulse_1N (6 s simulated). scripts/measure_scale.sh times it with 1 and 2 workers
# and as 1, 2 and 4 Slurm tasks, and with duration_s = 0.05 for the fixed cost of a work item.
base_scenario: ../impulse_1N.yaml
preset: ctms
controllers: [lqr, pid, fuzzy, fsmc, hinf, smc, blqg, kfmpc]
seeds: [7]
samples:
  count: 8
  seed: 2026
  method: latin_hypercube
  keys:
    plant.pole_mass_kg: {distribution: uniform, low: 0.14, high: 0.26}
    plant.pole_com_length_m: {distribution: uniform, low: 0.21, high: 0.39}
    plant.cart_mass_kg: {distribution: uniform, low: 0.35, high: 0.65}
    plant.cart_damping_Nspm: {distribution: uniform, low: 0.07, high: 0.13}
