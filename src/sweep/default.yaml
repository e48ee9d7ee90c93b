# Defaults of a sweep file (docs/sweep.md); `ipbench sweep` echoes them into resolved_sweep.yaml.
# Paths are relative to the sweep file.
base_scenario: ~        # required: the scenario every run starts from
preset: ~               # paper or ctms, over the base scenario's (~: the base's own)
controllers: ~          # the controllers to run (~: the base scenario's)
seeds: ~                # noise and disturbance seeds, one run each (~: the base scenario's seed)
set: []                 # KEY=VALUE overrides of every run, applied before the swept values
axes: {}                # KEY: [v1, v2, ...] (a grid) or KEY: {from: A, to: B, num: N, log: false} (a range);
                        # the product of all axes is the grid, the first axis varying slowest
samples:                # points drawn at random, combined with every grid point
  count: 0              # 0: none
  seed: 1
  method: random        # random or latin_hypercube (one draw per stratum of 1/count for every key)
  keys: {}              # KEY: {distribution: uniform, low: A, high: B} | {distribution: loguniform, low, high}
                        #      | {distribution: normal, mean: M, std: S}
summary:
  metrics: [max_abs_theta_rad, settling_time_s, max_abs_u, control_energy]
  quantiles: [0.05, 0.5, 0.95]   # per controller and point, over the runs that did not fail
plot:
  metric: max_abs_theta_rad      # drawn against a 1-D axis (with the quantile band) or as a heat map of 2 axes
