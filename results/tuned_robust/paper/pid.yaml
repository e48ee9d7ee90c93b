# Tuned block of controller pid (pid) for scenarios/tuning/robust_1N.yaml (preset paper): `ipbench run|table4|render ... --tuned DIR` reads it.
# Made by `ipbench tune scenarios/tuning/robust_1N.yaml` (preset paper, revision 9539efd47902aa506cf960d85b0b3fdfe00872d6). Objective: J = mean over the tuning episodes of int (w_theta theta^2 + w_x (x - r)^2 + w_u u^2) dt with w_theta = 10000, w_x = 100, w_u = 1, plus 100 x (1 + the fraction of the run not reached) per failed episode. Budget: 1920 episodes per controller (1920 used by each: 2 tuning seeds [1001, 1002] x 240 candidates x 1 restarts; CMA-ES, population 12, optimizer seed 1). Reported on the held-out test seeds [2001, 2002, 2003, 2004, 2005, 2006, 2007, 2008]. Robust tuning: every candidate, validation and test runs each of 4 variants (the scenario alone; plant.initial_state.theta=0.02; control.input_delay_s=0.01; sensors.resolution.theta=0.0015).
cascade: true
theta_loop:
  kp: 69.970925116509974
  ki: 319.53132849004481
  kd: 37.142158139492224
  derivative_filter_s: 0.18100883326034761
cart_loop:
  kp: 0.003697131538220553
  kd: 0.052301933559958186
  derivative_filter_s: 4.9059351825053117
anti_windup:
  method: back_calculation
  tracking_time_s: 0.0
type: pid
