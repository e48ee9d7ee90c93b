# Tuned block of controller smc (smc) for scenarios/impulse_1N.yaml (preset ip02): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ip02, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
surface:
  Q: {diag: [6.703665299805798, 0.0, 195.46092264484938, 0.0]}
  R: 1.0
reaching:
  rate_per_s: 0.35217632878222488
  disturbance_bound_N: 1.0
  switching_margin: 0.34414550628960361
boundary_layer:
  noise_sigmas: 0.40079096116375401
  sample_factor: 2.0
  min_width: 1.0e-6
estimator:
  process_noise: 0.005224652247713504
  measurement_noise: 1.2437483441874806e-07
type: smc
