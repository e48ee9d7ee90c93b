# Tuned block of controller smc (smc) for scenarios/tuning/robust_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/tuning/robust_1N.yaml` (preset paper, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 1920 episodes per controller (1920 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008]. Robust tuning: every candidate, validation and test runs each of 4 variants (the scenario alone; plant.initial_state.theta=0.02; control.input_delay_s=0.01; sensors.resolution.theta=0.0015).
surface:
  Q: {diag: [959847.88693001145, 0.0, 452.16782257675999, 0.0]}
  R: 1.0
reaching:
  rate_per_s: 0.39817850483359812
  disturbance_bound_N: 1.0
  switching_margin: 2.07667187923089
boundary_layer:
  noise_sigmas: 7.8721207163538907
  sample_factor: 2.0
  min_width: 1.0e-6
estimator:
  process_noise: 0.0010000000000000002
  measurement_noise: 3.4101100358477041e-06
type: smc
