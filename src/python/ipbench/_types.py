"""The classes a Python controller sees: Controller (its base), Context and Step. Pure Python, imported by the C++
adapter (src/python/py_controller.cpp) by name."""


class Context:
    """What configure() is told about the plant and the loop (all SI units).

    A (4x4), B (4x1): the continuous design model, state x [m], x_dot [m/s], theta [rad], theta_dot [rad/s], input
    the cart force [N]; C (q x 4): y = C x (+ noise); output_names: the q measured outputs, in the order of step.y;
    noise_std: their sensor noise std; control_period_s: compute() is called every period, u held between calls;
    u_max_N: the actuator's saturation (inf: none); preset: "paper", "ctms" or "" (a custom model);
    design_model: "analytic" or "mujoco"; reference_preview_s, x_ref_preview_samples: the cart reference preview.
    """

    def __init__(self, **fields):
        self.__dict__.update(fields)

    def __repr__(self):
        return "Context(" + ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items() if k not in ("A", "B", "C")) + ")"


class Step:
    """One call of compute(): t_s [s]; y, the measured outputs (noisy, context.output_names order; NumPy, read
    only); x_ref_m, the cart reference [m]; true_state, the plant's x, x_dot, theta, theta_dot (for ideal
    full-state designs only); x_ref_preview_m, r(t + k T) for k = 0 .. context.x_ref_preview_samples - 1 (or None).

    The same object and arrays are refilled at every step: copy what you keep beyond the call."""

    __slots__ = ("t_s", "y", "x_ref_m", "true_state", "x_ref_preview_m")

    def __repr__(self):
        return f"Step(t_s={self.t_s!r}, y={self.y!r}, x_ref_m={self.x_ref_m!r})"


class Controller:
    """Base class of controllers written in Python. Register a subclass with ipbench.register(); it then runs in
    run(), table4(), render() and tune() like a built-in: same plant, same noise samples, same metrics.

    configure(block, context): read parameters from ``block`` (an ipbench.Block: the scenario's YAML block over
    the defaults given to register(); ``block.to_dict()`` reads them all, ``block.get_float("k", min=0)`` one with
    a check) and design. Raise ``block.fail(key, "what was expected")`` for bad values (an ScenarioError naming the
    file, line and key); user keys the defaults do not declare are rejected the same way. Any other exception is a
    failed design (bad input too).
    reset(): clear internal state before each run.
    compute(step) -> u: the cart force [N] for this control period (the runner saturates it). An exception, NaN
    or a value that is not a number fails this controller's run (controller_exception, controller_nan); the other
    controllers go on.
    design_report() (optional) -> {"gains": {name: array}, "scalars": {name: float}, "state_space": {"A", "B",
    "C", "D"}, "warnings": [str]}: what ``ipbench.design()`` reports.
    run_statistics() (optional) -> {name: float}: counters written into metrics.json.
    """

    def configure(self, block, context):
        pass

    def reset(self):
        pass

    def compute(self, step):
        raise NotImplementedError("a Controller subclass must define compute(step)")
