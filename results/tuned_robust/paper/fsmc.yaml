# Tuned block of controller fsmc (fsmc) for scenarios/tuning/robust_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/tuning/robust_1N.yaml` (preset paper, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 1920 episodes per controller (1920 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008]. Robust tuning: every candidate, validation and test runs each of 4 variants (the scenario alone; plant.initial_state.theta=0.02; control.input_delay_s=0.01; sensors.resolution.theta=0.0015).
sliding_poles: [[-15.442746523820938, 0.63623761588285133], [-15.442746523820938, -0.63623761588285133], [-0.10000000000000006, 0]]
reaching_rate_per_s: 2.0059773093661373
switching:
  boundary_layer_Ns: 0.32339555001988157
  gain_min_N: 0.1
  gain_max_N: 0.1218081324911236
  adaptation_rate_Nps: 9.0
  fuzzy_gain: true
rule_base: builtin
estimator:
  process_noise: 6.0171017021035675
  measurement_noise: 0.002192652518937323
type: fsmc
