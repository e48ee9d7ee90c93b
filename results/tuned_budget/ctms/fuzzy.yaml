# Tuned block of controller fuzzy (fuzzy) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 3840 episodes per controller (3840 used by each: 2 tuning seeds [1001, 1002] x 1920 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
rule_base: builtin
universes:
  theta_rad: 0.05
  theta_dot_radps: 0.93056667621197386
  x_m: 0.58432112159359995
  x_dot_mps: 0.24889351708782209
output_gains:
  pendulum_N: 4.3350864919216114
  cart_N: 2.4220683831079697
derivative_filter:
  theta_s: 0.025890873948092009
  x_s: 0.38408094007371313
type: fuzzy
