# Tuned block of controller pid (pid) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 3840 episodes per controller (3840 used by each: 2 tuning seeds [1001, 1002] x 1920 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
cascade: true
theta_loop:
  kp: 66.453388680209969
  ki: 142.48872789923686
  kd: 5.4156955115356817
  derivative_filter_s: 0.027960043857325614
cart_loop:
  kp: 0.013023746261066668
  kd: 0.034270546945707914
  derivative_filter_s: 1.1579122644031212
anti_windup:
  method: back_calculation
  tracking_time_s: 0.0
type: pid
