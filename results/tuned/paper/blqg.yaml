# Tuned block of controller blqg (blqg) for scenarios/impulse_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset paper, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outer_lqr:
  Q: {diag: [204.03627374545584, 0.0074713989028129778]}
  R: 16395.889452993997
backstepping:
  theta_per_newton_rad: 0.0076946628773689064
  disturbance_bound_N: 1.0
  min_gain_per_s: 0.79098339137156204
  last_step: nonlinear
estimator:
  process_noise: 0.87781664323790431
  measurement_noise: 1.3142918681826274e-05
type: blqg
