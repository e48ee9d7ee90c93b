# The IP02 as a lab measures it: its two optical encoders and nothing else. No Gaussian noise; the cart's position
# and the pendulum's angle are whole counts (4096 counts/rev in quadrature: 2.275e-5 m and 2 pi / 4096 rad per
# count, docs/plants.md), so every controller estimates velocities from a staircase. The 1 N, 0.1 s pulse at t = 1 s.
name: ip02_encoders_1N
description: Quanser IP02, encoder-only sensing (quantized x and theta, no noise), 1 N pulse for 0.1 s from t = 1 s
duration_s: 6.0
seed: 1
plant:
  model: builtin
  preset: ip02
  timestep_s: 0.001
  integrator: RK4
control:
  period_s: 0.002        # Quanser's labs sample at 500 Hz
sensors:
  outputs: [x, theta]
  noise_percent: 0
  full_scale: {x: 0.1, theta: 0.05}
  resolution: {x: 2.275e-5, theta: 0.0015339807878856412}
disturbances:
  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}
controllers:
  lqr: {}
