# Tuned block of controller kfmpc (kfmpc) for scenarios/impulse_1N.yaml (preset ip02): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ip02, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
outputs: [x, theta]
ideal_full_state: false
reference_preview: false
laguerre:
  p: 195.88597532559294
  N: 5
horizon_s: 1.0349545727530289
q1: [1226.989641302242, 21748.966966107888]
q_dx: [13732.582222009811, 0.0055763162244081704, 0.069341477972510529, 0.0075484268292127926]
R1: 1.0
weighting:
  alpha: 6.0
  beta: 0.0
  correct_Q: true
estimator:
  Q2: 15787.884130519591
  R2: 2.5198564326567435e-05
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
