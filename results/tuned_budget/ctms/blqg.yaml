# Tuned block of controller blqg (blqg) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 3840 episodes per controller (3840 used by each: 2 tuning seeds [1001, 1002] x 1920 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outer_lqr:
  Q: {diag: [3.020820754367048, 4.1472479339826993]}
  R: 239.56294290158377
backstepping:
  theta_per_newton_rad: 0.0074796838481510928
  disturbance_bound_N: 1.0
  min_gain_per_s: 19.527339791708396
  last_step: nonlinear
estimator:
  process_noise: 0.2586388485132724
  measurement_noise: 1.6983695617650754e-06
type: blqg
