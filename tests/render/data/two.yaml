# Two LQR tunings, 1 s: the smallest side-by-side video (30 frames at 30 fps).
name: render_two
duration_s: 1.0
seed: 1
plant: {preset: ctms}
sensors: {noise_percent: 0}
disturbances:
  - {type: pulse, start_s: 0.2, duration_s: 0.1, amplitude_N: 4.0}
controllers:
  lqr: {}
  lqr_soft: {type: lqr, R: 100.0}
render:
  size: 320x240
  layout: row
  overlay: {chart_height_px: 120}
