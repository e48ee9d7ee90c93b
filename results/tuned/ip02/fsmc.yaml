# Tuned block of controller fsmc (fsmc) for scenarios/impulse_1N.yaml (preset ip02): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ip02, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
sliding_poles: [[-1.420876823325999, 0.12980098924469802], [-1.420876823325999, -0.12980098924469802], [-37.31037611652949, 0]]
reaching_rate_per_s: 16.159988398992688
switching:
  boundary_layer_Ns: 0.054368396650362957
  gain_min_N: 0.1
  gain_max_N: 0.51420896477305977
  adaptation_rate_Nps: 9.0
  fuzzy_gain: true
rule_base: builtin
estimator:
  process_noise: 0.0035879055221892976
  measurement_noise: 4.5673245665402928e-08
type: fsmc
