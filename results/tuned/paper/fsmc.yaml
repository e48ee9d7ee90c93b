# Tuned block of controller fsmc (fsmc) for scenarios/impulse_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset paper, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
sliding_poles: [[-1.9590868973896094, 0.48911113932584244], [-1.9590868973896094, -0.48911113932584244], [-0.92346024634458568, 0]]
reaching_rate_per_s: 3.9287039070410188
switching:
  boundary_layer_Ns: 0.0055245081152323315
  gain_min_N: 0.1
  gain_max_N: 0.57334579837596877
  adaptation_rate_Nps: 9.0
  fuzzy_gain: true
rule_base: builtin
estimator:
  process_noise: 1.0379099751702461
  measurement_noise: 5.1949276332656478e-05
type: fsmc
