# Trajectory tracking (the paper's title): the cart reference steps from 0 to 0.2 m at t = 1 s; 1 % sensor noise.
# Acceptance for kfmpc: steady-state error mean |x - r| over the last second under 2 % of 0.2 m (4 mm),
# |theta| inside the stable range 0.05 rad.
name: track_step_0p2m
description: cart reference step 0 -> 0.2 m at t = 1 s, 1 % sensor noise on x and theta, no force disturbance
duration_s: 8.0
seed: 1
plant:
  model: builtin
  preset: paper
control:
  period_s: 0.01
  reference_preview_s: 2.0   # r(t .. t + 2 s) is shown to the controllers; only kfmpc_preview uses it
sensors:
  outputs: [x, theta]
  noise_percent: 1
  full_scale: {x: 0.1, theta: 0.05}
reference: {type: step, initial_m: 0.0, x_m: 0.2, start_s: 1.0}
controllers:
  kfmpc: {}
  kfmpc_preview: {type: kfmpc, reference_preview: true}   # the same design, told r over its horizon
  lqr: {}
