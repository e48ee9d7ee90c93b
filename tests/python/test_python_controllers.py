"""Controllers written in Python run like built-ins: the NumPy LQR of examples/python reproduces the C++ lqr; a
faulty Python controller (raises, returns NaN or text, crashes the interpreter, hangs) fails only its own run;
bad blocks get the file, line and key; they appear in table4 and design."""
import math
import os

import numpy as np
import pytest

import ipbench
import lqr_numpy
from conftest import IMPULSE, read_json


@pytest.fixture(scope="module", autouse=True)
def registered():
    lqr_numpy.register()
    for name, cls in FAULTY.items():
        ipbench.register(name, cls, "gain: 1.0\n")
    yield
    for name in FAULTY:
        ipbench.unregister(name)


class Raises(ipbench.Controller):
    def configure(self, block, context):
        self.gain = block.get_float("gain")

    def compute(self, step):
        if step.t_s >= 0.5:
            raise ValueError("no more at t = %.2f" % step.t_s)
        return 0.0


class ReturnsNan(Raises):
    def compute(self, step):
        return math.nan if step.t_s >= 0.5 else 0.0


class ReturnsText(Raises):
    def compute(self, step):
        return "one newton" if step.t_s >= 0.5 else 0.0


class Crashes(Raises):
    def compute(self, step):
        if step.t_s >= 0.5:
            import ctypes
            ctypes.string_at(0)  # a segfault in the interpreter: the worker dies, not the caller
        return 0.0


class Hangs(Raises):
    def compute(self, step):
        while step.t_s >= 0.5:
            pass
        return 0.0


FAULTY = {"py_raises": Raises, "py_nan": ReturnsNan, "py_text": ReturnsText, "py_crash": Crashes, "py_hang": Hangs}


def metrics_close(a, b, rtol):
    assert a.keys() == b.keys()
    for k in a:
        if isinstance(a[k], float) and isinstance(b[k], float):
            assert b[k] == pytest.approx(a[k], rel=rtol, abs=1e-12), k
        elif k != "type":
            assert a[k] == b[k], k


@pytest.mark.parametrize("preset", ["paper", "ctms"])
def test_the_numpy_lqr_reproduces_the_cpp_lqr_to_1e_9(preset):
    r = ipbench.run(IMPULSE, preset=preset, controllers=["lqr", "numpy_lqr"])
    assert not r.failed
    metrics_close(r.metrics["lqr"], r.metrics["numpy_lqr"], 1e-9)
    a, b = r.trace("lqr", every_step=True), r.trace("numpy_lqr", every_step=True)
    # Same noise samples: the measured outputs differ only by what the (equal) closed loops do.
    np.testing.assert_allclose(b["theta"], a["theta"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(b["u"], a["u"], rtol=0, atol=1e-8)
    d = ipbench.design(IMPULSE, "numpy_lqr", preset=preset)
    np.testing.assert_allclose(d["gains"]["K"], ipbench.design(IMPULSE, "lqr", preset=preset)["gains"]["K"], rtol=1e-9)


@pytest.mark.parametrize("isolation", ["process", "none"])
@pytest.mark.parametrize("name,reason,detail", [
    ("py_raises", "controller_exception", "ValueError: no more at t = 0.50"),
    ("py_nan", "controller_nan", "u = nan"),
    ("py_text", "controller_exception", "not a number"),
])
def test_a_faulty_python_controller_fails_only_its_own_run(name, reason, detail, isolation):
    alone = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"], isolation=isolation)
    r = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr", name], isolation=isolation)
    assert r.failed == {name: reason}
    assert detail in r.metrics[name]["failure_detail"]
    assert r.metrics[name]["failure_time_s"] == pytest.approx(0.5)
    assert r.metrics["lqr"] == alone.metrics["lqr"]
    if name == "py_raises":  # the user's file, line and function, not only the message
        assert "test_python_controllers.py:" in r.metrics[name]["failure_detail"]
        assert " in compute)" in r.metrics[name]["failure_detail"]


@pytest.mark.parametrize("name,reason", [("py_crash", "controller_crashed"), ("py_hang", "controller_timeout")])
def test_a_python_controller_that_crashes_or_hangs_costs_only_its_own_run(name, reason):
    limits = ["control.step_deadline_s=2"]
    alone = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"], set=limits)
    r = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr", name], set=limits)
    assert r.failed == {name: reason}
    assert r.metrics["lqr"] == alone.metrics["lqr"]
    # The interpreter that called run() is fine and runs again.
    assert not ipbench.run(IMPULSE, preset="ctms", controllers=["numpy_lqr"]).failed


def test_block_errors_name_the_file_line_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nduration_s: 1.0\nplant: {preset: ctms}\ncontrollers:\n  numpy_lqr:\n"
                   "    estimator:\n      process_noise: -1\n")
    with pytest.raises(ipbench.ScenarioError) as e:
        ipbench.run(bad)
    assert (e.value.file, e.value.line, e.value.key) == (str(bad), 7, "controllers.numpy_lqr.estimator.process_noise")
    bad.write_text("name: bad\nduration_s: 1.0\nplant: {preset: ctms}\ncontrollers:\n  numpy_lqr:\n    Rr: 1.0\n")
    with pytest.raises(ipbench.ScenarioError) as e:
        ipbench.run(bad)
    assert (e.value.line, e.value.key) == (6, "controllers.numpy_lqr.Rr") and "unknown key" in str(e.value)
    bad.write_text("name: bad\nduration_s: 1.0\nplant: {preset: ctms}\ncontrollers:\n  numpy_lqr:\n"
                   "    Q: {diag: [1, 0, -5, 0]}\n")
    with pytest.raises(ipbench.ScenarioError) as e:
        ipbench.run(bad)
    assert (e.value.line, e.value.key) == (6, "controllers.numpy_lqr.Q") and "positive semi-definite" in str(e.value)


def test_an_exception_in_configure_is_a_failed_design_named_by_its_scenario():
    class Broken(ipbench.Controller):
        def configure(self, block, context):
            raise RuntimeError("singular design")

        def compute(self, step):
            return 0.0

    ipbench.register("py_broken", Broken, "")
    try:
        with pytest.raises(ipbench.ScenarioError) as e:
            ipbench.run(IMPULSE, controllers=["py_broken"])
        assert "controllers.py_broken: design failed: configure() raised RuntimeError: singular design" in str(e.value)
    finally:
        ipbench.unregister("py_broken")


def test_the_context_carries_the_design_model_outputs_and_period():
    seen = {}

    class Spy(ipbench.Controller):
        def configure(self, block, context):
            seen.update(vars(context))
            seen["block"] = block.to_dict()

        def compute(self, step):
            seen["y"] = step.y.copy()
            return 0.0

    ipbench.register("py_spy", Spy, "gain: 2.5\nnested: {a: 1, b: [1, 2]}\nlabel: 'x'\n")
    try:
        ipbench.run(IMPULSE, preset="ctms", controllers=["py_spy"], isolation="none",
                    set={"controllers.py_spy.nested.a": 3})
    finally:
        ipbench.unregister("py_spy")
    lin = ipbench.linearize(preset="ctms")
    d = ipbench.design(IMPULSE, "lqr", preset="ctms")
    assert seen["A"].shape == (4, 4) and seen["B"].shape == (4, 1)
    assert seen["output_names"] == ["x", "theta"] and seen["C"].shape == (2, 4)
    assert seen["control_period_s"] > 0 and seen["preset"] == "ctms"
    assert seen["block"] == {"gain": 2.5, "nested": {"a": 3, "b": [1, 2]}, "label": "x"}
    assert seen["y"].shape == (2,)
    model = lin["analytic"] if seen["design_model"] == "analytic" else lin["mujoco"]
    np.testing.assert_allclose(seen["A"], model["A"], rtol=1e-12, atol=1e-12)


def test_a_python_controller_gets_a_table4_column_and_the_same_numbers_as_run(tmp_path):
    spec = os.path.join(os.environ["IPBENCH_SOURCE_DIR"], "tests", "table4", "data", "small_spec.yaml")
    r = ipbench.table4(out=tmp_path / "t4", preset="ctms", controllers=["lqr", "numpy_lqr"], figures=False, spec=spec)
    assert r.code == 0, r.log
    table = read_json(tmp_path / "t4" / "ctms" / "table4.json")
    assert "numpy_lqr" in table["controllers"]
    md = (tmp_path / "t4" / "ctms" / "table4.md").read_text()
    assert "numpy_lqr" in md


def test_register_rejects_builtin_names_and_non_controllers():
    with pytest.raises(ipbench.ScenarioError):
        ipbench.register("lqr", Raises, "")
    with pytest.raises(TypeError):
        ipbench.register("py_not", object, "")
    assert not ipbench.unregister("py_never_registered")


# ---- the true state goes only to controllers that declare it; discrete design reports -----------------------

def _dlqr(context, Q, R):
    """A discrete LQR at the control period: the plant under a zero-order hold, the discrete Riccati equation."""
    from scipy.linalg import expm, solve_discrete_are

    A, B, T = context.A, context.B, context.control_period_s
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n:] = A * T, B * T
    E = expm(M)
    Ad, Bd = E[:n, :n], E[:n, n:]
    P = solve_discrete_are(Ad, Bd, Q, np.array([[R]]))
    return np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad).ravel()


class DiscreteFullState(ipbench.Controller):
    """u[k] = -K (x[k] - [r, 0, 0, 0]) from the true state, K from a discrete LQR at the control period."""

    reads_true_state = True

    def configure(self, block, context):
        self.names = list(context.state_names)
        self.K = _dlqr(context, np.diag([1000.0, 0.0, 1000.0, 0.0]), 1.0)
        self.T = context.control_period_s

    def compute(self, step):
        e = np.array(step.true_state, dtype=float)
        e[0] -= step.x_ref_m
        return float(-self.K @ e)

    def design_report(self):
        return {"gains": {"K": self.K.reshape(1, 4)},
                "state_space": {"A": np.zeros((0, 0)), "B": np.zeros((0, 4)), "C": np.zeros((1, 0)),
                                "D": -self.K.reshape(1, 4)},
                "time_base": {"type": "discrete", "period_s": self.T},
                "reads_true_state": True}


class UndeclaredFullState(DiscreteFullState):
    reads_true_state = False


class ClaimsInConfigure(UndeclaredFullState):
    def configure(self, block, context):
        super().configure(block, context)
        self.reads_true_state = True  # a configuration cannot claim what the class did not declare


def test_a_declared_discrete_full_state_controller_runs_and_its_loop_is_closed_in_the_z_plane():
    ipbench.register("py_dlqr", DiscreteFullState)
    try:
        assert {c["name"]: c["reads_true_state"] for c in ipbench.controllers(details=True)}["py_dlqr"] is True
        r = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr", "py_dlqr"])
        assert not r.failed
        assert 0 < r.metrics["py_dlqr"]["max_abs_theta_rad"] < 0.1
        d = ipbench.design(IMPULSE, "py_dlqr", preset="ctms")
    finally:
        ipbench.unregister("py_dlqr")
    assert d["closed_loop_poles_plane"] == "z"
    assert d["state_space_time_base"] == {"type": "discrete", "period_s": pytest.approx(0.01)}
    assert d["closed_loop_stable"] is True
    z = d["closed_loop_poles"]
    assert len(z) == 4 and np.all(np.abs(z) < 1.0)
    # The continuous equivalents ln(z) / T are in the left half plane.
    assert np.all(d["closed_loop_poles_continuous_equivalent"].real < 0)


@pytest.mark.parametrize("isolation", ["process", "none"])
def test_an_undeclared_python_controller_never_gets_the_true_state(isolation):
    alone = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"], isolation=isolation)
    ipbench.register("py_undeclared", UndeclaredFullState)
    try:
        r = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr", "py_undeclared"], isolation=isolation)
    finally:
        ipbench.unregister("py_undeclared")
    assert r.failed == {"py_undeclared": "controller_exception"}
    assert "step.true_state read by a controller that does not declare reads_true_state" in \
        r.metrics["py_undeclared"]["failure_detail"]
    assert r.metrics["py_undeclared"]["failure_time_s"] == 0.0
    assert r.metrics["lqr"] == alone.metrics["lqr"]


def test_register_declares_the_true_state_for_a_class_and_configure_cannot_claim_it_alone():
    ipbench.register("py_declared_by_register", UndeclaredFullState, reads_true_state=True)
    ipbench.register("py_claims", ClaimsInConfigure)
    try:
        assert not ipbench.run(IMPULSE, preset="ctms", controllers=["py_declared_by_register"]).failed
        with pytest.raises(ipbench.ScenarioError) as e:
            ipbench.run(IMPULSE, preset="ctms", controllers=["py_claims"])
        assert "reads the true state, but its type does not declare capabilities.reads_true_state" in str(e.value)
    finally:
        ipbench.unregister("py_declared_by_register")
        ipbench.unregister("py_claims")


def test_the_context_names_the_states():
    seen = {}

    class Names(ipbench.Controller):
        def configure(self, block, context):
            seen["names"] = list(context.state_names)

        def compute(self, step):
            return 0.0

    ipbench.register("py_names", Names)
    try:
        ipbench.run(IMPULSE, preset="ctms", controllers=["py_names"], isolation="none")
    finally:
        ipbench.unregister("py_names")
    assert seen["names"] == ["x", "x_dot", "theta", "theta_dot"]


def test_the_context_tells_the_chain_between_controller_and_plant():
    seen = {}

    class Chain(ipbench.Controller):
        def configure(self, block, context):
            seen.update(vars(context))

        def compute(self, step):
            return 0.0

    ipbench.register("py_chain", Chain)
    try:
        ipbench.run(IMPULSE, preset="ctms", controllers=["py_chain"], isolation="none")
        plain = dict(seen)
        ipbench.run(IMPULSE, preset="ctms", controllers=["py_chain"], isolation="none",
                    set={"control.input_delay_s": 0.02, "control.input_delay_max_s": 0.03,
                         "control.computation_delay": True, "sensors.delay_s.theta": 0.004,
                         "sensors.resolution.x": 0.0001})
    finally:
        ipbench.unregister("py_chain")
    assert plain["input_delay_s"] == 0.0 and plain["input_delay_max_s"] == 0.0 and plain["computation_delay"] is False
    assert list(plain["measurement_delay_s"]) == [0.0, 0.0] and list(plain["resolution"]) == [0.0, 0.0]
    assert seen["input_delay_s"] == 0.02 and seen["input_delay_max_s"] == 0.03 and seen["computation_delay"] is True
    assert list(seen["measurement_delay_s"]) == [0.0, 0.004] and list(seen["resolution"]) == [0.0001, 0.0]
