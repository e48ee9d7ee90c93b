"""The classes a Python controller sees: Controller (its base), Context and Step. Pure Python, imported by the C++
adapter (src/python/py_controller.cpp) by name."""


class Context:
    """What configure() is told about the plant and the loop (all SI units).

    A (n x n), B (n x 1): the continuous design model, its n states named by state_names (x [m], x_dot [m/s],
    theta [rad], theta_dot [rad/s] for the cart-pole), input u in input_unit (the cart force [N], or a motor voltage [V]); C (q x n): y = C x (+ noise); output_names: the q measured outputs, in the order of step.y;
    noise_std: their sensor noise std; control_period_s: compute() is called every period, u held between calls;
    u_max: the actuator's saturation in input_unit (inf: none); input_unit: "N" or "V"; preset: "paper", "ctms", "ip02" or "" (a custom model);
    design_model: "analytic" or "mujoco"; reference_preview_s, x_ref_preview_samples: the cart reference preview;
    what sits between controller and plant (docs/plants.md, all 0/False by default): input_delay_s and
    input_delay_max_s (the u computed at t reaches the plant that much later; equal: no jitter), computation_delay
    (True: one control period more), measurement_delay_s and resolution (per output, output_names order: y_i at t
    is the state of t - measurement_delay_s[i], + noise, rounded to a whole multiple of resolution[i]; 0: none).
    A design_report() that returns {"compensates_delays": True} says the design accounts for the delays (else
    ipbench adds a warning when the scenario has any).
    """

    def __init__(self, **fields):
        self.__dict__.update(fields)

    def __repr__(self):
        return "Context(" + ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items() if k not in ("A", "B", "C")) + ")"


class Step:
    """One call of compute(): t_s [s]; y, the measured outputs (noisy, context.output_names order; NumPy, read
    only); x_ref_m, the cart reference [m]; true_state, the plant's state in context.state_names order, only for
    a controller that declares ``reads_true_state = True`` (otherwise an UndeclaredTrueState whose every use raises); x_ref_preview_m, r(t + k T) for k = 0 .. context.x_ref_preview_samples - 1 (or None).

    The same object and arrays are refilled at every step: copy what you keep beyond the call."""

    __slots__ = ("t_s", "y", "x_ref_m", "true_state", "x_ref_preview_m")

    def __repr__(self):
        return f"Step(t_s={self.t_s!r}, y={self.y!r}, x_ref_m={self.x_ref_m!r})"


class UndeclaredTrueState:
    """What step.true_state is for a controller that did not declare ``reads_true_state = True``: every use raises
    a RuntimeError that says so (the run then fails with controller_exception naming the true state)."""

    __slots__ = ()
    _MESSAGE = ("step.true_state read by a controller that does not declare reads_true_state = True (a class "
                "attribute, or ipbench.register(..., reads_true_state=True)): only declared full-state controllers "
                "are handed the true state")

    def _fail(self, *args, **kwargs):
        raise RuntimeError(UndeclaredTrueState._MESSAGE)

    __getitem__ = __iter__ = __len__ = __array__ = __float__ = _fail
    __matmul__ = __rmatmul__ = __mul__ = __rmul__ = __add__ = __radd__ = __sub__ = __rsub__ = __neg__ = _fail

    def __getattr__(self, name):
        self._fail()

    def __bool__(self):
        return False

    def __repr__(self):
        return "UndeclaredTrueState()"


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
    "C", "D"}, "time_base": "continuous" (default) or {"type": "discrete", "period_s": T}, "reads_true_state": bool,
    "warnings": [str]}: what ``ipbench.design()`` reports. With a discrete time_base the loop is closed with the
    plant under a zero-order hold at T and its poles are z-plane poles (stable when |z| < 1).
    reads_true_state (class attribute, default False): the class declares that compute() may read step.true_state;
    configure() may set self.reads_true_state = False for a configuration that does not. Undeclared controllers get
    an UndeclaredTrueState instead of the state.
    run_statistics() (optional) -> {name: float}: counters written into metrics.json.
    """

    reads_true_state = False

    def configure(self, block, context):
        pass

    def reset(self):
        pass

    def compute(self, step):
        raise NotImplementedError("a Controller subclass must define compute(step)")
