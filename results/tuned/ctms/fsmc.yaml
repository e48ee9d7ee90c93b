# Tuned block of controller fsmc (fsmc) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
sliding_poles: [[-0.93924921414762419, 0.23054751269132798], [-0.93924921414762419, -0.23054751269132798], [-22.927371713473246, 0]]
reaching_rate_per_s: 26.246947324150792
switching:
  boundary_layer_Ns: 0.41806818717104083
  gain_min_N: 0.1
  gain_max_N: 0.12832327936617136
  adaptation_rate_Nps: 9.0
  fuzzy_gain: true
rule_base: builtin
estimator:
  process_noise: 0.002300069541743882
  measurement_noise: 1.7701167853173524e-08
type: fsmc
