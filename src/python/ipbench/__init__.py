"""ipbench from Python: run scenarios, read results as NumPy, and write controllers in Python.

The C++ engine does the work (the same code as the ``ipbench`` program, with the GIL released); this package
turns its results into dicts and NumPy arrays. See docs/python.md.

    import ipbench
    r = ipbench.run("scenarios/impulse_1N.yaml", preset="ctms", controllers=["lqr"])
    r.metrics["lqr"]["max_abs_theta_rad"], r.trace("lqr")["theta"]
"""
import json as _json
import os as _os

import numpy as _np

from .errors import Error, RunError, ScenarioError
from ._types import Context, Controller, Step, UndeclaredTrueState
from . import _ipbench

__all__ = [
    "Controller", "Context", "Step", "UndeclaredTrueState", "Result", "CommandResult", "Error", "RunError", "ScenarioError",
    "run", "design", "linearize", "controllers", "register", "unregister", "table4", "merge", "render", "report", "sweep", "stress",
    "tune",
    "version",
]

Block = _ipbench.Block


def version():
    """'ipbench VERSION (git REVISION)', as ``ipbench --version`` prints it."""
    return _ipbench.version()


# ---- controllers written in Python -----------------------------------------------------------------------------

def register(name, cls, defaults_yaml="", description="", reads_true_state=None):
    """Makes the Controller subclass ``cls`` a controller type named ``name`` for this process.

    defaults_yaml: its default block as YAML text, or the path of a YAML file (messages then name its lines);
    it may declare ``tunables:`` and ``by_preset:`` as a built-in's default.yaml does. reads_true_state: whether
    its compute() may read step.true_state (default: the class attribute ``cls.reads_true_state``, False unless
    set); an undeclared controller never gets the true state. A name already registered (or a built-in's) raises
    ScenarioError; unregister() it first."""
    if not (isinstance(cls, type) and issubclass(cls, Controller)):
        raise TypeError(f"register({name!r}, ...): expected a subclass of ipbench.Controller, got {cls!r}")
    source = f"python:{cls.__module__}.{cls.__qualname__}"
    text = defaults_yaml or ""
    if text and "\n" not in text and text.endswith((".yaml", ".yml")) and _os.path.isfile(text):
        source = text
        with open(text, encoding="utf-8") as f:
            text = f.read()
    declared = bool(cls.reads_true_state if reads_true_state is None else reads_true_state)
    _ipbench.register(name, cls, text, source, description or (cls.__doc__ or "").strip().split("\n")[0], declared)


def unregister(name):
    """Removes a controller registered with register(); returns whether there was one."""
    return _ipbench.unregister(name)


def controllers(plugins=None, details=False):
    """The registered controller names (built-ins, then Python ones, then the plugins'), or with details=True a
    list of dicts (name, description, source, default_yaml, reads_true_state: the type's declared capability)."""
    found = _ipbench.controllers(list(plugins or []))
    return found if details else [c["name"] for c in found]


# ---- commands --------------------------------------------------------------------------------------------------

def _sets(set):
    if set is None:
        return []
    if isinstance(set, str):
        return [set]
    if isinstance(set, dict):
        # JSON is YAML: every value keeps its type on the way in.
        return [f"{k}={v if isinstance(v, str) else _json.dumps(v)}" for k, v in set.items()]
    return [str(s) for s in set]


def _list(value):
    if value is None:
        return []
    if isinstance(value, str):
        return [value]
    return [str(v) for v in value]


def _common(preset=None, set=None, controllers=None, plugins=None, tuned=None, isolation="process"):
    c = _ipbench.Common()
    c.preset = preset
    c.sets = _sets(set)
    c.controllers = _list(controllers)
    c.plugins = _list(plugins)
    c.tuned = _os.fspath(tuned) if tuned else ""
    c.isolation = isolation
    return c


class Result:
    """What run() returns.

    metrics: {controller: its metrics}, the "controllers" section of metrics.json (same keys, same numbers);
    metrics_json: the whole metrics.json; names: the controllers in the scenario's order; failed: {controller:
    failure_reason} of the runs that failed; resolved_scenario: resolved_scenario.yaml's text; log: the lines
    `ipbench run` prints; out: the folder written (None without ``out=``)."""

    def __init__(self, raw):
        self.metrics_json = _json.loads(raw["metrics_json"])
        self.metrics = self.metrics_json["controllers"]
        self.names = [r[0] for r in raw["runs"]]
        self.types = {r[0]: r[1] for r in raw["runs"]}
        self._traces = {r[0]: (r[2], r[3]) for r in raw["runs"]}
        self.trace_every = raw["trace_every"]
        self.resolved_scenario = raw["resolved_scenario"]
        self.log = raw["log"]
        self.out = raw["out_dir"] or None
        self.failed = {n: m["failure_reason"] for n, m in self.metrics.items() if m.get("failure_reason")}

    def columns(self, name):
        """The trace's column names, as in trace.csv (t, x, x_dot, theta, theta_dot, u, F, y_..., x_ref)."""
        return list(self._traces[self._known(name)][0])

    def trace(self, name, every_step=False):
        """The trace of controller ``name`` as {column: 1-D NumPy array}, the rows of trace.csv (one every
        trace_period_s) in full precision; every_step=True gives every physics step."""
        cols, data = self._traces[self._known(name)]
        rows = data if every_step else data[:: self.trace_every]
        return {c: _np.ascontiguousarray(rows[:, i]) for i, c in enumerate(cols)}

    def to_pandas(self, name, every_step=False):
        """The trace as a pandas DataFrame indexed by t (pandas must be installed)."""
        import pandas as pd  # optional dependency

        return pd.DataFrame(self.trace(name, every_step)).set_index("t")

    def metrics_frame(self):
        """The metrics as a pandas DataFrame, one row per controller."""
        import pandas as pd

        return pd.DataFrame.from_dict(self.metrics, orient="index")

    def _known(self, name):
        if name not in self._traces:
            raise KeyError(f"no controller {name!r} in this result; it has {self.names}")
        return name

    def __repr__(self):
        return f"Result(scenario={self.metrics_json['scenario']!r}, controllers={self.names}, failed={self.failed})"


def run(scenario, preset=None, controllers=None, set=None, plugins=None, out=None, jobs=0, isolation="process",
        tuned=None):
    """``ipbench run``: every controller of the scenario (or only ``controllers``) on its plant.

    preset: "paper" or "ctms" (overrides the scenario's); set: {"plant.pole_mass_kg": 0.3} or ["KEY=VALUE", ...];
    plugins: shared libraries to load; tuned: a folder written by tune(); jobs: runs in parallel (0: one per
    core; results do not depend on it); isolation: "process" (default: a crashing controller fails alone) or
    "none". Nothing is written unless ``out`` names a folder (then exactly what the CLI writes there).
    Raises ScenarioError on bad input; a failed run is in ``result.failed``, not an exception."""
    raw = _ipbench.run(_os.fspath(scenario), _common(preset, set, controllers, plugins, tuned, isolation),
                       _os.fspath(out) if out else "", int(jobs))
    return Result(raw)


def _to_arrays(obj, key=""):
    if isinstance(obj, dict):
        return {k: _to_arrays(v, k) for k, v in obj.items()}
    if isinstance(obj, list) and obj:
        numeric = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)
        if all(isinstance(r, list) and r and all(numeric(x) for x in r) for r in obj):
            if "poles" in key and all(len(r) == 2 for r in obj):
                return _np.array([complex(re, im) for re, im in obj])
            if len({len(r) for r in obj}) == 1:
                return _np.array(obj, dtype=float)
        if all(numeric(x) for x in obj):
            return _np.array(obj, dtype=float)
        return [_to_arrays(v, key) for v in obj]
    return obj


def design(scenario, controller, preset=None, set=None, plugins=None, tuned=None, isolation="process"):
    """``ipbench design --json`` as a dict: gains, closed-loop poles (complex arrays), state space, warnings;
    matrices are NumPy arrays. Raises RunError when the controller's design worker dies."""
    j = _json.loads(_ipbench.design(_os.fspath(scenario), controller,
                                    _common(preset, set, None, plugins, tuned, isolation)))
    if "worker_failure" in j:
        raise RunError(f"design of {j['controller']} failed: {j['worker_failure']}: {j['detail']}")
    j.pop("controller", None)
    j.pop("type", None)
    return _to_arrays(j)


def linearize(model=None, preset=None, set=None):
    """``ipbench linearize --json`` as a dict: the analytic and MuJoCo (A, B) about upright, their poles, the
    parameters; matrices are NumPy arrays. model: an MJCF file (default: the built-in cart-pole)."""
    return _to_arrays(_json.loads(_ipbench.linearize(_os.fspath(model) if model else "", _common(preset, set))))


def _failures(out):
    """{what: failure_reason} of what a command wrote to ``out``, as Result.failed is for run(): Table 4's
    controllers that failed their own items ("preset/controller"), a sweep's failed runs ("point/controller/seed"),
    a tuning's controllers whose tuning failed, a video's failed runs, a stress study's runs its controller failed
    ("controller/effect/level/seed"). {} when out holds none of these."""
    import json as _json
    failed = {}
    if not out or not _os.path.exists(out):
        return failed
    def load(path):
        try:
            with open(path) as f:
                return _json.load(f)
        except (OSError, ValueError):
            return None
    if _os.path.isfile(out) and out.endswith(".mp4"):
        side = load(_os.path.splitext(out)[0] + ".json") or {}
        return {c: m["failure_reason"] for c, m in side.get("controllers", {}).items() if m.get("failure_reason")}
    if not _os.path.isdir(out):
        return failed
    stressed = load(_os.path.join(out, "stress.json"))
    if stressed and "runs_file" in stressed:  # a stress study: the runs its controllers failed by their own fault
        import csv as _csv
        faults = {"controller_failed", "controller_nan", "controller_exception", "controller_crashed",
                  "controller_timeout", "controller_out_of_memory"}
        with open(_os.path.join(out, stressed["runs_file"]), newline="") as f:
            for r in _csv.DictReader(f):
                if r["failure_reason"] in faults:
                    failed[f"{r['controller']}/{r['effect']}/{r['level']}/{r['seed']}"] = r["failure_reason"]
        return failed
    runs = load(_os.path.join(out, "runs.json"))
    if runs and "runs" in runs:
        for r in runs["runs"]:
            if r["metrics"].get("failure_reason"):
                failed[f"{r['point']}/{r['controller']}/{r['seed']}"] = r["metrics"]["failure_reason"]
    tuning = load(_os.path.join(out, "tuning.json"))
    if tuning and "controllers" in tuning:
        for c, t in tuning["controllers"].items():
            if t.get("failures") or not t.get("tuned"):
                failed[c] = (t.get("failures") or ["not tuned"])[0]
    for preset in sorted(_os.listdir(out)):
        table = load(_os.path.join(out, preset, "table4.json"))
        if table and "rows" in table:
            for c, f in table.get("controller_faults", {}).items():
                failed[f"{preset}/{c}"] = f["first"]["reason"]
    return failed


class CommandResult:
    """What table4(), merge(), sweep(), render() and tune() return: ``out`` (the folder or file written), ``code``
    (the CLI's exit code: 0, or 1 when a run failed; bad input raises instead), ``failed`` ({what: failure_reason}
    of the runs that failed, read from what the command wrote, as Result.failed is; empty when none did) and
    ``log``."""

    def __init__(self, out, code, log):
        self.out, self.code, self.log = out, code, log
        self.failed = _failures(_os.fspath(out)) if out else {}
        if code == 1 and not self.failed:
            self.failed = {"?": "failed (see log)"}

    def __repr__(self):
        return f"CommandResult(out={self.out!r}, code={self.code})"


def _command(out, code_log):
    code, log = code_log
    if code not in (0, 1):
        raise RunError(f"the command failed with exit code {code}: {log.strip().splitlines()[-1] if log.strip() else ''}")
    return CommandResult(out, code, log)


def _table4_options(out, preset, spec, controllers, set, plugins, jobs, shard, resume, figures, tuned,
                    tuning_tables, isolation, stress=None):
    o = _ipbench.Table4Options()
    o.out_dir = _os.fspath(out)
    if preset not in (None, "all"):
        o.presets = [preset]
    if spec:
        o.spec_path = _os.fspath(spec)
    o.controllers = _list(controllers)
    o.sets = _sets(set)
    o.plugins = _list(plugins)
    o.jobs = int(jobs)
    if shard:
        k, n = (int(v) for v in str(shard).split("/")) if isinstance(shard, str) else shard
        if not 1 <= k <= n:
            raise ScenarioError(f"--shard {k}/{n}: expected K/N with 1 <= K <= N, e.g. --shard 2/4", key="shard")
        o.shard_index, o.shard_count = k, n
    o.resume = bool(resume)
    o.figures = bool(figures)
    o.tuned_dir = _os.fspath(tuned) if tuned else ""
    o.tuning_tables_dir = _os.fspath(tuning_tables) if tuning_tables else ""
    o.stress_dir = _os.fspath(stress) if stress else ""
    o.isolation = isolation
    return o


def table4(out="results/table4", preset="all", spec=None, controllers=None, set=None, plugins=None, jobs=0,
           shard=None, resume=False, figures=True, tuned=None, tuning_tables=None, isolation="process", stress=None):
    """``ipbench table4``: the paper's Table 4 (and figures) for both presets or one; writes ``out`` as the CLI
    does (table4.md, table4.json, ... per preset). Python controllers registered with register() get columns
    like built-ins when listed in ``controllers`` (default: every registered controller)."""
    o = _table4_options(out, preset, spec, controllers, set, plugins, jobs, shard, resume, figures, tuned,
                        tuning_tables, isolation, stress)
    return _command(o.out_dir, _ipbench.table4(o))


def merge(dirs, out=None, spec=None, sweep=None, set=None, plugins=None, isolation="process"):
    """``ipbench merge``: combines the shard files of table4(shard=...), sweep(shard=...) or tune(shard=...) into the
    outputs of a single run. The shards record their study (spec, options, plugins); ``spec`` / ``sweep`` point at
    the file where it moved, ``set`` and ``plugins`` may only repeat what the shards recorded."""
    code_log = _ipbench.merge([_os.fspath(d) for d in _list(dirs)], _os.fspath(out) if out else "",
                              _os.fspath(spec) if spec else "", _os.fspath(sweep) if sweep else "", _list(set),
                              _list(plugins), isolation)
    written = out
    for line in code_log[1].splitlines():  # the study's default folder when out is None
        if line.startswith("wrote "):
            written = written or _os.path.dirname(line[len("wrote "):].split(" ")[0])
    return _command(_os.fspath(written) if written else None, code_log)


def render(scenario, out=None, gif=None, fps=None, size=None, layout=None, preset=None, controllers=None, set=None,
           plugins=None, tuned=None, isolation="process"):
    """``ipbench render``: an MP4 of the scenario's controllers side by side (off-screen) and FILE.json beside
    it; returns a CommandResult whose ``out`` is the video's path."""
    c = _common(preset, set, controllers, plugins, tuned, isolation)
    code_log = _ipbench.render(_os.fspath(scenario), c, _os.fspath(out) if out else "", _os.fspath(gif) if gif else "",
                               int(fps or 0), size or "", layout or "")
    path = _os.fspath(out) if out else None
    for line in code_log[1].splitlines():
        if line.startswith("wrote ") and line.rstrip().endswith(".mp4"):
            path = line[len("wrote "):].split(" ")[0]
    return _command(path, code_log)


def report(results="results", out=None):
    """``ipbench report``: the static site of a results folder (docs/report.md): who leads at a glance, Table 4,
    figures, interactive plots, videos, tuning, stress and sweeps; returns a CommandResult whose ``out`` is the
    site's index.html."""
    results = _os.fspath(results)
    out_dir = _os.fspath(out) if out else ""
    code_log = _ipbench.report(results, out_dir)
    return _command(_os.path.join(out_dir or _os.path.join(results, "report"), "index.html"), code_log)


def sweep(sweep_file, out=None, jobs=0, shard=None, resume=False, plugins=None, isolation="process", figures=True):
    """``ipbench sweep``: the runs of a sweep file (docs/sweep.md); writes ``out`` (default results/sweeps/<name>)
    as the CLI does: runs.csv, runs.json, summary.csv, the plots (or out/shard-K-of-N.json with ``shard="K/N"``).
    Read the runs with ``pandas.read_csv(result.out + "/runs.csv")``."""
    k, n = (0, 0)
    if shard:
        k, n = (int(v) for v in str(shard).split("/")) if isinstance(shard, str) else shard
        if not 1 <= k <= n:
            raise ScenarioError(f"--shard {k}/{n}: expected K/N with 1 <= K <= N, e.g. --shard 2/4", key="shard")
    out_dir = _os.fspath(out) if out else ""
    code_log = _ipbench.sweep(_os.fspath(sweep_file), out_dir, int(jobs), k, n, bool(resume), _list(plugins), isolation,
                              bool(figures))
    if not out_dir:
        out_dir = _os.path.join("results", "sweeps", _os.path.splitext(_os.path.basename(_os.fspath(sweep_file)))[0])
    return _command(out_dir, code_log)


def stress(scenario, spec=None, preset=None, controllers=None, set=None, tuned=None, seeds=0, out=None, jobs=0,
           shard=None, resume=False, plugins=None, isolation="process", figures=True):
    """``ipbench stress``: where each controller breaks (docs/stress.md). Runs the ladders of the stress spec (``spec``
    over src/stress/default.yaml) on ``scenario`` and writes ``out`` (default results/stress/<scenario>/<preset>,
    with ``tuned`` results/stress_tuned/...) as the CLI does: stress.csv, stress.json, breaking_points.csv,
    summary.md and the figures (or out/shard-K-of-N.json with ``shard="K/N"``). Read the breaking points with
    ``json.load(open(result.out + "/stress.json"))["breaking_points"]``."""
    k, n = (0, 0)
    if shard:
        k, n = (int(v) for v in str(shard).split("/")) if isinstance(shard, str) else shard
        if not 1 <= k <= n:
            raise ScenarioError(f"--shard {k}/{n}: expected K/N with 1 <= K <= N, e.g. --shard 2/4", key="shard")
    c = _common(preset, set, controllers, plugins, tuned, isolation)
    code, log = _ipbench.stress(_os.fspath(scenario), c, _os.fspath(spec) if spec else "", int(seeds),
                                _os.fspath(out) if out else "", int(jobs), k, n, bool(resume), bool(figures))
    written = _os.fspath(out) if out else None
    if written is None:  # the folder the command chose: named in its last "wrote DIR/..." line
        for line in reversed(log.splitlines()):
            if line.startswith("wrote "):
                written = _os.path.dirname(line[6:].split(" (")[0])
                break
    return _command(written, (code, log))


def tune(scenario, controllers=None, budget=None, seed=None, front=False, out=None, jobs=0, preset=None, set=None,
         plugins=None, isolation="process"):
    """``ipbench tune``: every controller (or ``controllers``) tuned by one optimizer, budget and cost; writes
    ``out`` (default results/tuned/<scenario name>) as the CLI does; its <controller>.yaml files are what
    run(tuned=out) reads."""
    c = _common(preset, set, controllers, plugins, None, isolation)
    code_log = _ipbench.tune(_os.fspath(scenario), c, _os.fspath(out) if out else "", int(budget or 0),
                             -1 if seed is None else int(seed), bool(front), int(jobs))
    return _command(_os.fspath(out) if out else None, code_log)
