"""The examples run: compare.py prints its table and figure, and the notebook executes headless (nbclient and
ipykernel) and produces its theta(t) figure and metrics table."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def test_compare_script_prints_the_table_and_writes_the_figure(tmp_path):
    png = tmp_path / "theta.png"
    p = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "compare.py"), "--plot", str(png)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    rows = [l for l in p.stdout.splitlines() if l.startswith("| ")]
    assert len(rows) == 1 + 9 and any(r.startswith("| numpy_lqr |") for r in rows)
    assert png.stat().st_size > 10000


def test_the_notebook_executes_and_produces_its_figure_and_table():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    path = os.path.join(SOURCE_DIR, "examples", "notebooks", "compare.ipynb")
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": os.path.dirname(path)}})
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) == 1 and len(images[0]["data"]["image/png"]) > 10000
    tables = [o for o in outputs if "<table" in o.get("data", {}).get("text/html", "")]
    assert tables and "kfmpc" in tables[-1]["data"]["text/html"] and "max_abs_theta_rad" in tables[-1]["data"]["text/html"]


def test_the_controller_example_of_docs_python_md_runs_as_written(monkeypatch, capsys):
    text = open(os.path.join(SOURCE_DIR, "docs", "python.md"), encoding="utf-8").read()
    section = text[text.index("## Writing a controller in Python"):]
    code = section[section.index("```python\n") + len("```python\n"):]
    code = code[:code.index("```")]
    monkeypatch.chdir(SOURCE_DIR)
    namespace = {}
    exec(compile(code, "docs/python.md", "exec"), namespace)
    lines = [l for l in capsys.readouterr().out.splitlines() if l.startswith(("paper", "ctms"))]
    assert [l.split(" ")[0] for l in lines] == ["paper", "ctms"]
    assert all(" {} " in l for l in lines), lines
