# A stress spec for comparing the breaking input delay with the delay margin of a linear loop (docs/stress.md):
# success is only "the pole does not fall" (abs(theta) < 0.79 rad, inside the base's 0.8 rad failure limit), not
# "settled within 0.05 rad", and the ladder reaches past the margins of the built-in linear controllers. Run it on a
# longer episode so a loop just past its margin has time to fall:
#   build/ipbench stress scenarios/impulse_1N.yaml --spec scenarios/stress/delay_margin.yaml --preset ctms \
#     --controller lqr --controller hinf --controller pid --controller kfmpc --set duration_s=20
seeds: {count: 2, batch: 2}     # the loop's stability does not depend on the noise seed; two are a check of that
success: {max_abs_theta_rad: 0.79, settled: false}
only: [input_delay]
categories: [delay]
effects:
  input_delay: {levels: [10, 20, 25, 30, 35, 40, 50, 60]}
