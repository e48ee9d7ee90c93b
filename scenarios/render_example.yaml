# The example video of the README (scripts/render_example.sh): every built-in controller at its defaults on the
# ctms plant, side by side, against the same 3 N pulse with the same 1 % sensor noise and the same seed.
name: render_example
description: 3 N rectangular pulse on the cart for 0.1 s from t = 0.5 s, 1 % sensor noise, every built-in controller
duration_s: 5.0
seed: 1
plant:
  preset: ctms
control:
  period_s: 0.01
sensors:
  outputs: [x, theta]
  noise_percent: 1
  full_scale: {x: 0.1, theta: 0.05}
disturbances:
  - {type: pulse, start_s: 0.5, duration_s: 0.1, amplitude_N: 3.0}
controllers:   # the paper's Table 4 order, then sliding mode
  pid: {}
  fuzzy: {}
  lqr: {}
  hinf: {}
  fsmc: {}
  blqg: {}
  kfmpc: {}
  smc: {}
render:
  size: 320x240                              # eight tiles in a 3x3 grid: a 960x840 video with the chart
  overlay: {chart_height_px: 120}
  preview: {fps: 10, width_px: 640}
