# Tuned block of controller fsmc (fsmc) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 3840 episodes per controller (3840 used by each: 2 tuning seeds [1001, 1002] x 1920 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
sliding_poles: [[-0.99732969828976792, 0.34834542628705761], [-0.99732969828976792, -0.34834542628705761], [-26.685472927408398, 0]]
reaching_rate_per_s: 19.182368299112479
switching:
  boundary_layer_Ns: 0.021840790256951848
  gain_min_N: 0.1
  gain_max_N: 0.52935382616385718
  adaptation_rate_Nps: 9.0
  fuzzy_gain: true
rule_base: builtin
estimator:
  process_noise: 0.15162853828579473
  measurement_noise: 1.0607387456452652e-06
type: fsmc
