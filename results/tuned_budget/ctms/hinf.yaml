# Tuned block of controller hinf (hinf) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 3840 episodes per controller (3840 used by each: 2 tuning seeds [1001, 1002] x 1920 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
Q: {diag: [56.863539362235073, 0.00090765639999794412, 2382.5104642725523, 0.0012445523364819574]}
R: 1.0
disturbance_intensity: 1.1303662057816593
noise_intensity: 2.7605850157025235e-06
gamma_margin: 0.35346042296578256
gamma_rel_tol: 1.0e-3
type: hinf
