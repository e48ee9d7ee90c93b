# Defaults of the pid controller (the one place they live; each run echoes them into resolved_scenario.yaml).
# Law (controllers/pid/pid_law.hpp), theta > 0 where a positive force tips the pole:
#   u = kp e + ki int(e) dt - kd d/dt(theta)_f,  e = theta_ref - theta
#   theta_ref = cart_loop.kp (x - x_ref) + cart_loop.kd d/dt(x)_f      (cascade: true; 0 otherwise)
# (.)_f = s / (derivative_filter_s s + 1). Run as the exact zero-order-hold discretization at control.period_s.
# The gains per preset come from the former tools/tuning program (git history before issue 11; README.md): they minimize the expected LQ cost of scenarios/impulse_1N.yaml on the
# sampled linear loop with the paper's Table 3 weights (README.md). A custom plant gets the paper values.
cascade: true                    # outer cart-position loop; false = theta loop only (the cart then drifts)
theta_loop:
  kp: 10.7217                 # [N/rad]
  ki: 789.067                 # [N/(rad s)]
  kd: 63.4979                 # [N s/rad]
  derivative_filter_s: 0.183525
cart_loop:
  kp: 0.0148197                 # [rad/m]
  kd: 0.0609852                 # [rad s/m]
  derivative_filter_s: 2.06886
anti_windup:                     # acts on the integral when control.u_max is finite
  method: back_calculation       # back_calculation, clamping (conditional integration) or none
  tracking_time_s: 0.0           # back-calculation time constant; 0 = sqrt(kd / ki) (Astrom & Hagglund)
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  - {key: theta_loop.kp, range: [0.1, 3000.0], scale: log}
  - {key: theta_loop.ki, range: [1.0e-2, 1.0e+4], scale: log}
  - {key: theta_loop.kd, range: [1.0e-2, 1000.0], scale: log}
  - {key: theta_loop.derivative_filter_s, range: [2.0e-3, 1.0], scale: log}
  - {key: cart_loop.kp, range: [1.0e-4, 3.0], scale: log}
  - {key: cart_loop.kd, range: [1.0e-4, 3.0], scale: log}
  - {key: cart_loop.derivative_filter_s, range: [2.0e-3, 10.0], scale: log}
by_preset:
  paper: {theta_loop: {kp: 10.7217, ki: 789.067, kd: 63.4979, derivative_filter_s: 0.183525},
          cart_loop: {kp: 0.0148197, kd: 0.0609852, derivative_filter_s: 2.06886}}
  ctms: {theta_loop: {kp: 46.3341, ki: 283.546, kd: 4.55726, derivative_filter_s: 0.0285026},
         cart_loop: {kp: 0.0593968, kd: 0.186767, derivative_filter_s: 0.647594}}
