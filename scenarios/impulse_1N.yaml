# The paper's headline test: a 1 N force on the cart for 0.1 s at t = 1 s, 1 % sensor noise, 6 s.
# ("1 N impulsive F(t) at 1.0 s" in the text; notes section 5 lists the other readings.)
name: impulse_1N
description: 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise on x and theta
duration_s: 6.0
seed: 1
plant:
  model: builtin
  preset: paper          # Table 2 as printed (I = 0.3 kg m^2); --preset ctms for I = 0.006
  timestep_s: 0.001
  integrator: RK4
control:
  period_s: 0.01
sensors:
  outputs: [x, theta]
  noise_percent: 1       # std = 1 % of full_scale per output (docs/scenarios.md)
  full_scale: {x: 0.1, theta: 0.05}
disturbances:
  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}
controllers:
  lqr: {}
