# Tuned block of controller smc (smc) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 3840 episodes per controller (3840 used by each: 2 tuning seeds [1001, 1002] x 1920 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
surface:
  Q: {diag: [141.88957701485779, 0.0, 6548.7683231403562, 0.0]}
  R: 1.0
reaching:
  rate_per_s: 0.10000000000000002
  disturbance_bound_N: 1.0
  switching_margin: 2.2153001212635308
boundary_layer:
  noise_sigmas: 0.30056217470470847
  sample_factor: 2.0
  min_width: 1.0e-6
estimator:
  process_noise: 0.0037616419996690568
  measurement_noise: 5.9828809268394706e-08
type: smc
