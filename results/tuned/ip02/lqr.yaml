# Tuned block of controller lqr (lqr) for scenarios/impulse_1N.yaml (preset ip02): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ip02, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
Q: {diag: [3181.4812341746574, 0.00010000000000000009, 93355.826052544711, 0.019053161003891095]}
R: 1.0
ideal_full_state: false
estimator:
  process_noise: 42.900356551029454
  measurement_noise: 0.0022179567989211069
type: lqr
