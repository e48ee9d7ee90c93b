"""ipbench.run() is `ipbench run` without the files: the same metrics (exactly), the same traces, the same
errors as Python exceptions; and the GIL is released while the C++ runs."""
import csv
import os
import threading
import time

import numpy as np
import pytest

import ipbench
from conftest import IMPULSE, read_json, run_cli

BUILTINS = ["lqr", "pid", "fuzzy", "fsmc", "hinf", "smc", "blqg", "kfmpc"]


@pytest.mark.parametrize("preset", ["paper", "ctms"])
def test_metrics_equal_the_clis_metrics_json_exactly(tmp_path, preset):
    every = ["lqr", "pid", "fuzzy", "fsmc", "hinf", "smc", "blqg", "kfmpc"]
    code, _, _ = run_cli("run", IMPULSE, "--preset", preset, "--out", str(tmp_path / "cli"),
                         *[a for c in every for a in ("--controller", c)])
    assert code == 0
    cli = read_json(tmp_path / "cli" / "metrics.json")
    r = ipbench.run(IMPULSE, preset=preset, controllers=every)
    assert r.out is None and not r.failed
    assert r.names == every and sorted(cli["controllers"]) == sorted(every)
    assert r.metrics == cli["controllers"]
    assert r.metrics_json == cli


def test_out_writes_the_same_files_as_the_cli(tmp_path):
    run_cli("run", IMPULSE, "--preset", "ctms", "--controller", "lqr", "--controller", "pid", "--out", str(tmp_path / "cli"))
    r = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr", "pid"], out=tmp_path / "py")
    assert r.out == str(tmp_path / "py")
    for rel in ["metrics.json", "resolved_scenario.yaml", "lqr/trace.csv", "pid/trace.csv"]:
        assert (tmp_path / "py" / rel).read_bytes() == (tmp_path / "cli" / rel).read_bytes(), rel


def test_trace_has_trace_csvs_columns_and_rows(tmp_path):
    run_cli("run", IMPULSE, "--preset", "ctms", "--controller", "lqr", "--out", str(tmp_path / "cli"))
    with open(tmp_path / "cli" / "lqr" / "trace.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], np.array(rows[1:], dtype=float)
    r = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"])
    t = r.trace("lqr")
    assert list(t.keys()) == header == r.columns("lqr")
    assert t["theta"].shape == (values.shape[0],)
    assert t["t"][-1] == pytest.approx(5.99)  # 6 s of samples, one per trace_period_s (0.01 s)
    for i, c in enumerate(header):
        # trace.csv prints 9 significant digits.
        np.testing.assert_allclose(t[c], values[:, i], rtol=1e-8, atol=1e-12, err_msg=c)
    full = r.trace("lqr", every_step=True)
    assert full["t"].shape[0] == r.trace_every * t["t"].shape[0]
    assert float(np.max(np.abs(full["theta"]))) == r.metrics["lqr"]["max_abs_theta_rad"]


def test_to_pandas_indexes_by_time():
    pd = pytest.importorskip("pandas")
    r = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"])
    df = r.to_pandas("lqr")
    assert isinstance(df, pd.DataFrame) and df.index.name == "t" and "theta" in df.columns
    assert len(df) == len(r.trace("lqr")["t"])
    assert list(r.metrics_frame().index) == ["lqr"]


def write(path, text):
    path.write_text(text)
    return str(path)


def test_a_bad_scenario_raises_scenario_error_with_file_line_and_key(tmp_path):
    bad = write(tmp_path / "bad.yaml", "name: bad\nduration_s: 2.0\nplant: {preset: ctms}\ncontrollers:\n  lqr:\n    R: -1.0\n")
    with pytest.raises(ipbench.ScenarioError) as e:
        ipbench.run(bad)
    assert e.value.file == bad and e.value.line == 6 and e.value.key == "controllers.lqr.R"
    code, _, err = run_cli("run", bad, "--out", str(tmp_path / "o"), check=False)
    assert code == 2 and err.strip() == "ipbench: error: " + str(e.value)
    assert not (tmp_path / "o").exists()


def test_bad_set_values_and_missing_files_are_scenario_errors(tmp_path):
    with pytest.raises(ipbench.ScenarioError) as e:
        ipbench.run(IMPULSE, set={"plant.pole_mass_kg": -2})
    assert e.value.key == "plant.pole_mass_kg"
    with pytest.raises(ipbench.ScenarioError) as e:
        ipbench.run(tmp_path / "nosuch.yaml")
    assert e.value.file == str(tmp_path / "nosuch.yaml")
    with pytest.raises(ipbench.ScenarioError):
        ipbench.run(IMPULSE, controllers=["nosuch"])
    with pytest.raises(ipbench.ScenarioError):
        ipbench.run(IMPULSE, isolation="sideways")
    # Nothing half-written when out is given and the input is bad.
    with pytest.raises(ipbench.ScenarioError):
        ipbench.run(IMPULSE, set=["controllers.lqr.R=-1"], out=tmp_path / "never")
    assert not (tmp_path / "never").exists()


def test_an_unwritable_out_is_a_run_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    with pytest.raises(ipbench.RunError):
        ipbench.run(IMPULSE, controllers=["lqr"], out=blocker / "sub")


def test_set_accepts_a_dict_of_typed_values_as_the_cli_accepts_strings(tmp_path):
    a = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"], set={"controllers.lqr.Q": {"diag": [10, 0, 100, 0]}})
    b = ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"], set=["controllers.lqr.Q={diag: [10, 0, 100, 0]}"])
    assert a.metrics == b.metrics
    assert a.metrics != ipbench.run(IMPULSE, preset="ctms", controllers=["lqr"]).metrics


def test_the_gil_is_released_while_the_engine_runs():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    # Threads of this process, so the engine's time is all in this call.
    t = threading.Thread(target=count)
    t.start()
    start = time.monotonic()
    # Every built-in, so the call lasts long enough (a few tenths of a second) to count ticks in.
    ipbench.run(IMPULSE, preset="ctms", isolation="none", jobs=1, controllers=BUILTINS)
    end = time.monotonic()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    assert end - start > 0.1
    # A held GIL would let the counter in only at the interpreter's switch interval (5 ms) at best, or never.
    assert len(during) > 0.15 * (end - start) / 0.001, (len(during), end - start)


def test_design_and_linearize_return_what_json_prints_with_numpy_arrays(tmp_path):
    d = ipbench.design(IMPULSE, "lqr", preset="ctms")
    code, out, _ = run_cli("design", IMPULSE, "--controller", "lqr", "--preset", "ctms", "--json")
    import json
    cli = json.loads(out)
    assert set(d) == set(cli)
    assert isinstance(d["gains"]["K"], np.ndarray) and d["gains"]["K"].shape == (1, 4)
    np.testing.assert_array_equal(d["gains"]["K"], np.array(cli["gains"]["K"]))
    assert np.iscomplexobj(d["closed_loop_poles"]) and np.all(d["closed_loop_poles"].real < 0)
    lin = ipbench.linearize(preset="ctms")
    code, out, _ = run_cli("linearize", "--preset", "ctms", "--json")
    cli = json.loads(out)
    np.testing.assert_array_equal(lin["mujoco"]["A"], np.array(cli["mujoco"]["A"]))
    assert lin["analytic"]["A"].shape == (4, 4) and lin["analytic"]["B"].shape == (4, 1)


def test_controllers_lists_the_built_ins():
    names = ipbench.controllers()
    assert names[:8] == ["lqr", "pid", "fuzzy", "fsmc", "hinf", "smc", "blqg", "kfmpc"]
    details = ipbench.controllers(details=True)
    assert all(c["default_yaml"] for c in details[:8])


def test_sweep_writes_the_same_files_as_the_cli(tmp_path):
    sweep = tmp_path / "s.yaml"
    sweep.write_text(f"base_scenario: {IMPULSE}\npreset: ctms\ncontrollers: [lqr, pid]\nseeds: [1]\n"
                     "set: [duration_s=2.0]\naxes:\n  plant.pole_mass_kg: [0.15, 0.25]\n")
    code, _, _ = run_cli("sweep", str(sweep), "--out", str(tmp_path / "cli"))
    assert code == 0
    r = ipbench.sweep(sweep, out=tmp_path / "py")
    assert r.code == 0 and r.out == str(tmp_path / "py")
    for name in ["runs.csv", "runs.json", "summary.csv", "resolved_sweep.yaml", "max_abs_theta_rad.png"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    pd = pytest.importorskip("pandas")
    runs = pd.read_csv(tmp_path / "py" / "runs.csv")
    assert len(runs) == 4 and set(runs["controller"]) == {"lqr", "pid"}
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"base_scenario: {IMPULSE}\naxes:\n  plant.pole_mas_kg: [0.1]\n")
    with pytest.raises(ipbench.ScenarioError) as e:
        ipbench.sweep(bad, out=tmp_path / "never")
    assert e.value.line == 3 and e.value.file == str(bad)
    assert not (tmp_path / "never").exists()


def test_stress_writes_the_same_files_as_the_cli(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text("seeds: {count: 2, batch: 2}\nonly: [input_delay]\ncategories: [delay]\n"
                    "effects:\n  input_delay: {levels: [10, 30], refine: 0}\n")
    args = [str(IMPULSE), "--spec", str(spec), "--preset", "ctms", "--controller", "lqr", "--controller", "pid"]
    code, _, _ = run_cli("stress", *args, "--out", str(tmp_path / "cli"))
    assert code == 0
    r = ipbench.stress(IMPULSE, spec=spec, preset="ctms", controllers=["lqr", "pid"], out=tmp_path / "py")
    assert r.code == 0 and r.out == str(tmp_path / "py") and r.failed == {}
    for name in ["stress.csv", "stress.json", "breaking_points.csv", "summary.md", "stress_input_delay.png"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    points = read_json(tmp_path / "py" / "stress.json")["breaking_points"]
    assert set(points) == {"lqr", "pid"} and "input_delay" in points["lqr"]
    with pytest.raises(ipbench.ScenarioError):
        ipbench.stress(IMPULSE, spec=spec, preset="ctms", controllers=["no_such_controller"], out=tmp_path / "never")
    assert not (tmp_path / "never").exists()
