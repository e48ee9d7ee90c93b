# Tuned block of controller fuzzy (fuzzy) for scenarios/impulse_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset paper, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
rule_base: builtin
universes:
  theta_rad: 0.05
  theta_dot_radps: 0.88918775066338307
  x_m: 0.85344974847653665
  x_dot_mps: 49.999999999999993
output_gains:
  pendulum_N: 6.8038222588020387
  cart_N: 4.7531138163368372
derivative_filter:
  theta_s: 0.098602735078029191
  x_s: 0.39460713497143102
type: fuzzy
