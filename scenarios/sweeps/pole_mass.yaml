# How does the peak angle grow with the pole mass? Five masses x three controllers x two noise seeds = 30 runs.
#   build/ipbench sweep scenarios/sweeps/pole_mass.yaml          (writes results/sweeps/pole_mass/)
base_scenario: ../impulse_1N.yaml      # relative to this file
preset: ctms
controllers: [lqr, pid, kfmpc]
seeds: [1, 2]
axes:
  plant.pole_mass_kg: [0.1, 0.15, 0.2, 0.25, 0.3]
