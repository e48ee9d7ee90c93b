# Tuned block of controller kfmpc (kfmpc) for scenarios/impulse_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset paper, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outputs: [x, theta]
ideal_full_state: false
reference_preview: false
laguerre:
  p: 2.3160453702165342
  N: 12
horizon_s: 0.20054899782896757
q1: [107512.14423943007, 1649477.5709447693]
q_dx: [88220.062197176652, 32446.739447650722, 0.018256256926432259, 999999.99999999953]
R1: 1.0
weighting:
  alpha: 2.0
  beta: 0.0
  correct_Q: true
estimator:
  Q2: 134.36850967397501
  R2: 6.8574090726905238e-06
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
