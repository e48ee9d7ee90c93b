# Defaults of the numpy_lqr example controller (examples/python/lqr_numpy.py): the keys and values of
# controllers/lqr/default.yaml, so the two designs are the same.
Q: {diag: [1000.0, 0.0, 1000.0, 0.0]}   # state weight (x, x_dot, theta, theta_dot)
R: 1.0                                  # input weight
estimator:
  process_noise: 1.0                    # force disturbance entering like u [N^2 s]
  measurement_noise: 1.0e-4             # per measured output; a number or a list
tunables:   # what `ipbench tune` may change, as for lqr
  - {key: Q.diag.0, range: [1.0e-2, 1.0e+6], scale: log}
  - {key: Q.diag.2, range: [1.0e-1, 1.0e+7], scale: log}
