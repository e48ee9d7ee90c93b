# Tuned block of controller smc (smc) for scenarios/impulse_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset paper, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
surface:
  Q: {diag: [5.6303057368717626, 0.0, 57.433633401160691, 0.0]}
  R: 1.0
reaching:
  rate_per_s: 0.43494021211161266
  disturbance_bound_N: 1.0
  switching_margin: 0.48593879427986747
boundary_layer:
  noise_sigmas: 11.564327983264258
  sample_factor: 2.0
  min_width: 1.0e-6
estimator:
  process_noise: 0.25389589083680553
  measurement_noise: 1.9180347282684864e-05
type: smc
