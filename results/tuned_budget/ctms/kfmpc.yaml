# Tuned block of controller kfmpc (kfmpc) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 3840 episodes per controller (3840 used by each: 2 tuning seeds [1001, 1002] x 1920 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outputs: [x, theta]
ideal_full_state: false
reference_preview: false
laguerre:
  p: 42.197603216464856
  N: 2
horizon_s: 2.7038417000906501
q1: [22.936034256543223, 12043751.137771999]
q_dx: [97.537780532727737, 9.8304995169701073, 0.15409702616584478, 6566.2334438120961]
R1: 1.0
weighting:
  alpha: 6.0
  beta: 0.0
  correct_Q: true
estimator:
  Q2: 68808537.452394396
  R2: 0.096664853561782504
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
