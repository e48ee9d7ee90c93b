# Tuned block of controller hinf (hinf) for scenarios/impulse_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset paper, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
Q: {diag: [10.805613245007759, 2.8477024389369774, 46.203799645876828, 0.025708383972691807]}
R: 1.0
disturbance_intensity: 5.420718562040638
noise_intensity: 0.00055896536219070334
gamma_margin: 0.048712714370112736
gamma_rel_tol: 1.0e-3
type: hinf
