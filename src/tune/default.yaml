# Defaults of `ipbench tune` (the one place they live; docs/tuning.md explains them). A scenario may override any
# key in a `tuning:` block, --set tuning.KEY=VALUE overrides the file, and --budget, --seed override both. Every
# tuning.json and resolved_scenario.yaml written by `ipbench tune` echoes the values it used.
budget_episodes: 480     # simulated episodes per controller, failed ones and those of failed designs included
seed: 1                  # seed of the optimizer (initial samples, CMA-ES / NSGA-II draws); restart r uses seed + r
restarts: 1              # independent optimizer runs per controller, each with budget_episodes / restarts
population: 12           # candidates per generation (CMA-ES lambda, NSGA-II population: a multiple of 4)
step_size: 0.1           # CMA-ES initial step as a fraction of each tunable's (log) range
episodes:                # the fixed episodes every candidate of every controller is scored on
  seeds: [1001, 1002]    # noise and stochastic-force seeds (the scenario's `seed` per episode)
  plants: 0              # Monte Carlo plants per seed (0: the scenario's plant only); a candidate costs seeds x plants
  plant_uncertainty: 0.3 # each plant parameter (masses, inertia, CoM distance, cart damping) scaled by U(1 -+ this)
  plant_seed: 101        # tuning plants: stream (plant_seed, k); validation (+ 2, k); test (+ 1, k); Table 4 draws from 2020
  variants: []           # robust tuning: lists of KEY=VALUE (as --set), every candidate runs each ([] = the scenario alone)
validation_seeds: [3001, 3002, 3003, 3004, 3005, 3006, 3007, 3008]  # the front table's picks are chosen on these
test_seeds: [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008]  # held-out seeds of every reported number
budget_curve: []         # budgets [episodes] at which the scalar run's best so far is evaluated on the test seeds
cost:                    # J = sum over episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt, / episodes
  theta_weight: 10000.0  # w_theta [1/(rad^2 s)]: (theta / 0.01 rad)^2
  x_weight: 100.0        # w_x [1/(m^2 s)]: ((x - r) / 0.1 m)^2
  u_weight: 1.0          # w_u [1/(N^2 s)]: (u / 1 N)^2
  failure_penalty: 100.0 # a failed episode adds this x (1 + the fraction of duration_s it did not reach)
front:                   # `ipbench tune --front`: settling and peak against the control effort, by NSGA-II
  enabled: false         # also on without --front
  effort: energy         # energy: int u^2 dt [N^2 s]; max_u: max abs(u) [N]
  method: nsga2          # per_level: a CMA-ES run per level and metric (peak, settling); nsga2: one NSGA-II run
  budget_episodes: ~     # the front's episodes per controller, all its runs together; ~: 2 x budget_episodes
  effort_margin: 0.05    # a per-level run keeps its mean effort within level x (1 - margin): room for new seeds
  population: 48         # candidates per generation of the front's runs (a multiple of 4)
  objectives: [settling, peak]  # the front's non-dominated set is in these and the effort (NSGA-II minimizes them)
  levels: [0.4, 1.0, 3.0]  # effort levels of the front table (N^2 s for energy, N for max_u)
  finalists: 24          # candidates re-run on the validation seeds; the picks are chosen among them
  max_points: 16         # front points evaluated on the test seeds (evenly spread in effort)
