# The example video of the README (scripts/render_example.sh): four LQR tunings on the ctms plant, side by side,
# against the same 6 N pulse with the same 1 % sensor noise. One tuning is too weak: its cart hits the rail end.
name: render_example
description: 6 N rectangular pulse on the cart for 0.1 s from t = 0.5 s, 1 % sensor noise, four LQR tunings
duration_s: 4.0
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
  - {type: pulse, start_s: 0.5, duration_s: 0.1, amplitude_N: 6.0}
controllers:
  lqr: {}                                    # Table 3 weights, Kalman estimate from x and theta
  lqr_full_state: {type: lqr, ideal_full_state: true}   # the same gain on the true state (no estimator)
  lqr_R100: {type: lqr, R: 100.0}            # 100 x cheaper state, gentler force
  lqr_R10000: {type: lqr, R: 10000.0}        # too gentle: the cart runs into the rail end
render:
  size: 320x240                              # four tiles in a 2x2 grid: a 640x600 video with the chart
  overlay: {chart_height_px: 120}
