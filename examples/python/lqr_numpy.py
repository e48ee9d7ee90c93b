"""An LQR with a steady-state Kalman filter in NumPy and SciPy: the built-in `lqr` controller
(controllers/lqr) written as a Python controller, to show the interface and to check it against the C++ one.

    import ipbench, lqr_numpy
    lqr_numpy.register()                      # the controller type "numpy_lqr"
    ipbench.run("scenarios/impulse_1N.yaml", controllers=["lqr", "numpy_lqr"])

The design follows controllers/lqr/README.md: K = R^-1 B^T P from the continuous Riccati equation on the design
model, a Kalman filter on the measured outputs (process noise entering like u, white measurement noise) whose
continuous predictor is discretized by zero-order hold over the control period, and u = -K (x_hat - [r, 0, 0, 0]).
"""
import os

import numpy as np
from scipy.linalg import expm, solve_continuous_are

import ipbench

#: The defaults: the same keys and values as controllers/lqr/default.yaml.
DEFAULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "lqr_numpy.yaml")


class NumpyLqr(ipbench.Controller):
    """LQR state feedback with a steady-state Kalman filter, in NumPy/SciPy."""

    def configure(self, block, context):
        Q = block.get_matrix("Q", 4, 4)
        if not np.allclose(Q, Q.T) or np.linalg.eigvalsh(0.5 * (Q + Q.T)).min() < -1e-12:
            block.fail("Q", "a symmetric positive semi-definite 4x4 matrix")
        R = block.get_float("R", min=0.0, min_exclusive=True)
        est = block.child("estimator")
        process_noise = est.get_float("process_noise", min=0.0, min_exclusive=True)
        q = len(context.output_names)
        noise = est.value("measurement_noise")
        V = np.diag(np.asarray(noise, dtype=float)) if isinstance(noise, list) else float(noise) * np.eye(q)
        if V.shape != (q, q) or np.diag(V).min() <= 0.0:
            est.fail("measurement_noise", f"a positive number or {q} positive numbers")

        A, B, C = context.A, context.B, context.C
        P = solve_continuous_are(A, B, Q, np.array([[R]]))
        self.K = (B.T @ P / R).ravel()
        # The filter's Riccati equation is the regulator's dual: (A^T, C^T, B Qw B^T, V).
        W = process_noise * (B @ B.T)
        S = solve_continuous_are(A.T, C.T, 0.5 * (W + W.T), V)
        L = np.linalg.solve(V, C @ S).T
        # x_hat' = (A - L C) x_hat + B u + L y, held over one control period (zero-order hold).
        n, m = 4, 1 + q
        M = np.zeros((n + m, n + m))
        M[:n, :n] = (A - L @ C) * context.control_period_s
        M[:n, n:] = np.hstack([B, L]) * context.control_period_s
        E = expm(M)
        self.Phi, self.Gamma_u, self.Gamma_y = E[:n, :n], E[:n, n], E[:n, n + 1:]
        self.L, self.u_max = L, context.u_max
        self.x_hat = np.zeros(4)

    def reset(self):
        self.x_hat = np.zeros(4)

    def compute(self, step):
        e = self.x_hat.copy()
        e[0] -= step.x_ref_m
        u = -float(self.K @ e)
        # The estimate advances with the force the actuator applies, as in the C++ filter.
        applied = min(max(u, -self.u_max), self.u_max)
        self.x_hat = self.Phi @ self.x_hat + self.Gamma_y @ step.y + self.Gamma_u * applied
        return u

    def design_report(self):
        return {"gains": {"K": self.K.reshape(1, 4), "L": self.L}}


def register(name="numpy_lqr"):
    """Registers NumpyLqr as controller type `name` (once per process)."""
    if name not in ipbench.controllers():
        ipbench.register(name, NumpyLqr, DEFAULTS)
    return name
