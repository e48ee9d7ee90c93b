# Tuned block of controller fuzzy (fuzzy) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
rule_base: builtin
universes:
  theta_rad: 0.05
  theta_dot_radps: 1.788838564481029
  x_m: 0.39853347270289718
  x_dot_mps: 0.30811607859069962
output_gains:
  pendulum_N: 5.3098816774332374
  cart_N: 3.1876736627564304
derivative_filter:
  theta_s: 0.016963121138739944
  x_s: 0.46824436533415792
type: fuzzy
