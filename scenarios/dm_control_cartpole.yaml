# The paper's headline test on a foreign model: dm_control's suite/cartpole.xml as DeepMind ships it
# (models/third_party/dm_control/SOURCE.md), with its own masses (cart 1 kg, pole 0.1 kg capsule of 1 m) and
# its own motor (gear 10, ctrlrange -1..1: |u| <= 10 N). Same pulse and noise as impulse_1N.yaml.
name: dm_control_cartpole
description: dm_control suite cartpole.xml, 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise on x and theta
duration_s: 6.0
seed: 1
plant:
  model: ../models/third_party/dm_control/cartpole.xml
  preset: none           # keep the MJCF's values
  slide_joint: slider
  hinge_joint: hinge_1
  hinge_sign: -1         # hinge axis +y: a +x cart force tips the pole to negative qpos
  actuator: slide        # u through the model's motor: ctrl = u / 10, so |u| <= 10 N
  timestep_s: 0.001      # the MJCF's 0.01 s is coarse for a 1 kHz trace; RK4 as in the MJCF
  integrator: RK4
control:
  period_s: 0.01
sensors:
  outputs: [x, theta]
  noise_percent: 1       # std = 1 % of full_scale per output (docs/scenarios.md)
  full_scale: {x: 0.1, theta: 0.05}
disturbances:
  - {type: pulse, start_s: 1.0, duration_s: 0.1, amplitude_N: 1.0}
controllers:             # every built-in controller, the paper's Table 4 order, then sliding mode
  pid: {}
  fuzzy: {}
  lqr: {}
  hinf: {}
  fsmc: {}
  blqg: {}
  kfmpc: {}
  smc: {}
