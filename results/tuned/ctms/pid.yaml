# Tuned block of controller pid (pid) for scenarios/impulse_1N.yaml (preset ctms): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/impulse_1N.yaml` (preset ctms, revision 255ed9cc9d28589310b2e988409bc9e35ba0c1a3). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 480 episodes per controller (480 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008].
cascade: true
theta_loop:
  kp: 77.190295095434593
  ki: 203.75155718262417
  kd: 4.6013820172279178
  derivative_filter_s: 0.025202965250694664
cart_loop:
  kp: 0.011229272269480697
  kd: 0.053812027677322287
  derivative_filter_s: 0.7162485770031829
anti_windup:
  method: back_calculation
  tracking_time_s: 0.0
type: pid
