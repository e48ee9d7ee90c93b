# Tuned block of controller kfmpc (kfmpc) for scenarios/tuning/robust_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/tuning/robust_1N.yaml` (preset paper, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 1920 episodes per controller (1920 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008]. Robust tuning: every candidate, validation and test runs each of 4 variants (the scenario alone; plant.initial_state.theta=0.02; control.input_delay_s=0.01; sensors.resolution.theta=0.0015).
outputs: [x, theta]
ideal_full_state: false
reference_preview: false
laguerre:
  p: 35.252852758172203
  N: 5
horizon_s: 0.20000000000000001
q1: [42177038.529596984, 100000000]
q_dx: [53.550929908942585, 0.0042318878501322061, 0.001988818039617635, 30.943291265233732]
R1: 1.0
weighting:
  alpha: 2.0
  beta: 0.0
  correct_Q: true
estimator:
  Q2: 1.9175133440556149
  R2: 0.011954417259771229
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
