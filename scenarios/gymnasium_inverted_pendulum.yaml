# The paper's headline test on a foreign model: Gymnasium's mujoco/assets/inverted_pendulum.xml as the Farama
# Foundation ships it (models/third_party/gymnasium/SOURCE.md). Its pole is drawn 1 mm off vertical over 0.6 m, so
# theta is measured from the upright hinge angle (about -1.7 mrad, in metrics.json under plant). Masses come from
# the geoms (density 1000: cart about 10.5 kg, pole about 5.0 kg), damping 1 on both joints, motor gear 100 with
# ctrlrange -3..3 (|u| <= 300 N). Same pulse and noise as impulse_1N.yaml.
name: gymnasium_inverted_pendulum
description: Gymnasium inverted_pendulum.xml, 1 N rectangular pulse on the cart for 0.1 s from t = 1 s, 1 % sensor noise on x and theta
duration_s: 6.0
seed: 1
plant:
  model: ../models/third_party/gymnasium/inverted_pendulum.xml
  preset: none           # keep the MJCF's values
  slide_joint: slider
  hinge_joint: hinge
  hinge_sign: -1         # hinge axis +y: a +x cart force tips the pole to negative qpos
  actuator: slide        # u through the model's motor: ctrl = u / 100, so |u| <= 300 N
  timestep_s: 0.001      # the MJCF's 0.02 s is coarse for a 1 kHz trace; RK4 as in the MJCF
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
