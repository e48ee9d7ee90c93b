# A short impulse_1N for the table4 tests: same plant and disturbance, 4 s.
name: small_base
duration_s: 4.0
seed: 1
plant: {model: builtin, preset: paper}
sensors: {outputs: [x, theta], noise_percent: 1}
disturbances:
  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}
