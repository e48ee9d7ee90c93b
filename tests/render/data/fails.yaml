# A weak tuning against a large pulse: the cart runs into the rail end (rail_end at t = 1.035 s), the tile says FAILED.
name: render_fails
duration_s: 1.5
seed: 1
plant: {preset: ctms}
sensors: {noise_percent: 0}
disturbances:
  - {type: pulse, start_s: 0.2, duration_s: 0.1, amplitude_N: 8.0}
controllers:
  lqr_weak: {type: lqr, R: 10000.0}
render:
  size: 320x240
