# Tuned block of controller blqg (blqg) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outer_lqr:
  Q: {diag: [2.9237402870418587, 0.19389596882706606]}
  R: 98.845540918208513
backstepping:
  theta_per_newton_rad: 0.0061292126385746916
  disturbance_bound_N: 1.0
  min_gain_per_s: 7.2165607109136074
  last_step: nonlinear
estimator:
  process_noise: 0.56526196451424982
  measurement_noise: 5.5520358889912472e-06
type: blqg
