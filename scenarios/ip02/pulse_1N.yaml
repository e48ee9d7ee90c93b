# The Quanser IP02 (docs/plants.md) under the paper's headline test: a 1 N force on the cart for 0.1 s at t = 1 s,
# 1 % sensor noise on x and theta, 6 s. u is the motor voltage [V], saturated at the amplifier's +-10 V.
name: ip02_pulse_1N
description: Quanser IP02 driven in volts, 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise
duration_s: 6.0
seed: 1
plant:
  model: builtin
  preset: ip02           # models/quanser_ip02.xml: motor, gearbox, pinion, long pendulum, +-10 V, end stops at +-0.4 m
  timestep_s: 0.001
  integrator: RK4
control:
  period_s: 0.01
sensors:
  outputs: [x, theta]
  noise_percent: 1
  full_scale: {x: 0.1, theta: 0.05}
disturbances:
  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}
controllers:
  lqr: {}
