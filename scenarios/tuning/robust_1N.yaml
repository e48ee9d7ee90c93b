# The 1 N scenario of Table 4 (scenarios/impulse_1N.yaml), with a tuning block that tunes for the bench the
# controller will meet rather than for the one small pulse: every candidate runs four variants of the scenario on
# each tuning seed (docs/tuning.md, "Robust tuning"). `run`, `table4` and `stress` see the same scenario as
# impulse_1N.yaml; only `ipbench tune` reads the block. scripts/robust_tuning.sh uses it.
name: impulse_1N
description: 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise on x and theta
duration_s: 6.0
seed: 1
plant:
  model: builtin
  preset: paper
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
tuning:
  # Four variants x 2 seeds = 8 episodes a candidate: 4 x the nominal budget buys the same 240 candidates.
  budget_episodes: 1920
  episodes:
    variants:
      - []                                 # the scenario alone
      - [plant.initial_state.theta=0.02]   # a larger initial angle (the defaults bring back 0.02 to 0.03 rad on paper)
      - [control.input_delay_s=0.01]       # 10 ms between the controller and the plant
      - [sensors.resolution.theta=0.0015]  # a coarse angle encoder (about 4096 counts a turn)
