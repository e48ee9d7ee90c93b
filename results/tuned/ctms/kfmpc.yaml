# Tuned block of controller kfmpc (kfmpc) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outputs: [x, theta]
ideal_full_state: false
reference_preview: false
laguerre:
  p: 44.69935052686963
  N: 4
horizon_s: 1.3595230112338745
q1: [68.158498790952862, 2081465.3583082072]
q_dx: [1242.4574317810141, 0.47875208693317034, 0.12729081557930047, 376.16628281802525]
R1: 1.0
weighting:
  alpha: 6.0
  beta: 0.0
  correct_Q: true
estimator:
  Q2: 45039906.749163426
  R2: 0.085627485014209984
  regularization: 0.0
  disturbance_model: stochastic
quadrature:
  tolerance: 1.0e-6
  max_intervals: 16384
  prediction: exponential
constraints:
  enabled: false
  u_max: .inf
  du_max_per_s: .inf
  points_s: [0.0]
  max_iterations: 100
  tolerance: 1.0e-6
type: kfmpc
