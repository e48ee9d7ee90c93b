# Tuned block of controller fuzzy (fuzzy) for scenarios/tuning/robust_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/tuning/robust_1N.yaml` (preset paper, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 1920 episodes per controller (1920 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008]. Robust tuning: every candidate, validation and test runs each of 4 variants (the scenario alone; plant.initial_state.theta=0.02; control.input_delay_s=0.01; sensors.resolution.theta=0.0015).
rule_base: builtin
universes:
  theta_rad: 0.05
  theta_dot_radps: 0.74733731692004801
  x_m: 0.10794018555126005
  x_dot_mps: 49.999999999999993
output_gains:
  pendulum_N: 6.8212116694099159
  cart_N: 0.37543986638937116
derivative_filter:
  theta_s: 0.054825561394754543
  x_s: 9.9999999999999929
type: fuzzy
