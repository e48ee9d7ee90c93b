# Tuned block of controller blqg (blqg) for scenarios/impulse_1N.yaml (preset ip02): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ip02, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outer_lqr:
  Q: {diag: [2.4412064233955122, 0.0049098625541609637]}
  R: 102.29496299310171
backstepping:
  theta_per_newton_rad: 0.0052489316716414335
  disturbance_bound_N: 1.0
  min_gain_per_s: 28.643667178629613
  last_step: nonlinear
estimator:
  process_noise: 0.095485024049332637
  measurement_noise: 2.9056265602060361e-06
type: blqg
