# A pulse large enough to tip the pole by about 0.25 rad (peak 0.255 rad), so its angle can be read from the pixels.
name: render_peak
duration_s: 2.0
seed: 1
plant: {preset: ctms}
sensors: {noise_percent: 0}
disturbances:
  - {type: pulse, start_s: 0.3, duration_s: 0.1, amplitude_N: 8.0}
controllers:
  lqr: {}
