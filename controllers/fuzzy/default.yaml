# Defaults of the fuzzy controller (the one place they live; each run echoes them into resolved_scenario.yaml).
#   u = output_gains.pendulum_N * u_pendulum(theta / theta_rad, theta_dot_f / theta_dot_radps)
#     + output_gains.cart_N * u_cart((x - x_ref) / x_m, x_dot_f / x_dot_mps)
# with u_pendulum, u_cart the two rule blocks of the rule base (inputs clamped to [-1, 1]) and (.)_f the
# filtered derivative s / (tf s + 1) of the measurement. The values per preset come from
# the former tools/tuning program (git history before issue 11; README.md):
# theta_rad = 0.05 (the paper's stable range) and x_m = 0.5 (half the rail) are chosen; the output gains,
# velocity universes and filters make the controller's linearization at the origin equal to the PD cascade
# that minimizes the expected LQ cost of scenarios/impulse_1N.yaml (README.md). A custom plant gets the paper values.
rule_base: builtin               # builtin = controllers/fuzzy/rules.fll (embedded), or a path to an FLL file
universes:                       # physical value at the edge (+-1) of each normalized input
  theta_rad: 0.05
  theta_dot_radps: 0.970956
  x_m: 0.5
  x_dot_mps: 0.758933
output_gains:                    # force of a full (+-1) output of each rule block [N]
  pendulum_N: 17.1167
  cart_N: 10.7062
derivative_filter:               # time constants of the filtered derivatives [s]
  theta_s: 0.101012
  x_s: 0.714188
tunables:   # what `ipbench tune` may change (docs/tuning.md): the values above are its first candidate
  - {key: universes.theta_dot_radps, range: [0.02, 50.0], scale: log}
  - {key: universes.x_dot_mps, range: [0.02, 50.0], scale: log}
  - {key: output_gains.pendulum_N, range: [0.1, 1000.0], scale: log}
  - {key: output_gains.cart_N, range: [0.1, 1000.0], scale: log}
  - {key: derivative_filter.theta_s, range: [2.0e-3, 1.0], scale: log}
  - {key: derivative_filter.x_s, range: [2.0e-3, 10.0], scale: log}
  - {key: universes.x_m, range: [0.02, 2.0], scale: log}
by_preset:
  paper: {universes: {theta_dot_radps: 0.970956, x_dot_mps: 0.758933}, output_gains: {pendulum_N: 17.1167, cart_N: 10.7062},
          derivative_filter: {theta_s: 0.101012, x_s: 0.714188}}
  ctms: {universes: {theta_dot_radps: 1.55878, x_dot_mps: 1.73822}, output_gains: {pendulum_N: 4.38461, cart_N: 20.1024},
         derivative_filter: {theta_s: 0.0211492, x_s: 0.271738}}
