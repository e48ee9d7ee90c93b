"""Tests of site_check.py, the headless-Chromium checker of `ipbench report`'s site, on small sites built here.

A good site (table, Chart.js chart, PNG, the project's H.264 example video, a .md heading link, an in-page anchor)
must pass clean; each fault planted in a copy of it must be named by a problem. One browser serves the whole
module: starting Chromium costs more than checking a page."""
import json
import os
import shutil
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import site_check  # noqa: E402

SOURCE_DIR = os.environ.get("IPBENCH_SOURCE_DIR", os.path.abspath(os.path.join(HERE, "..", "..")))
VIDEO = os.path.join(SOURCE_DIR, "results", "videos", "render_example.mp4")
VIDEO_JSON = os.path.join(SOURCE_DIR, "results", "videos", "render_example.json")
CHART_JS = "/usr/share/javascript/chart.js/chart.min.js"  # Debian's libjs-chart.js, what the report vendors

INDEX = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>ipbench report</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="report.css">
<script>window.ipbenchReady = false;</script>
</head><body>
<h1 id="top">ipbench report</h1>
<nav><a href="#results">Results</a> <a href="docs/notes.md#step-response-3-n-pulse">Notes</a>
<a href="docs/">Docs</a> <a href="mailto:someone@example.org">Mail</a></nav>
<h2 id="results">Results</h2>
<table id="table4"><thead><tr><th>controller</th><th>settling time (s)</th></tr></thead>
<tbody><tr><td>lqr</td><td>1.23</td></tr><tr><td>pid</td><td>2.34</td></tr></tbody></table>
<div style="width: 640px"><canvas id="chart-step" class="ipbench-chart"></canvas></div>
<img src="figures/step.png" alt="step response" width="160">
<video src="videos/render_example.mp4" controls muted preload="metadata" width="480"></video>
{extra}
<script src="vendor/chart.js/chart.min.js"></script>
<script src="data/series.js"></script>
<script src="report.js"></script>
</body></html>
"""

REPORT_JS = """
const d = window.ipbenchData;
new Chart(document.getElementById('chart-step'), {type: 'line',
  data: {labels: d.t, datasets: [{label: 'theta (rad)', data: d.theta, borderColor: '#1f77b4'}]},
  options: {animation: false}});
{ready}
"""

NOTES_MD = """# Notes

Some text.

## Step response: 3 N pulse

```
## not a heading inside a fence
```
"""


def write_site(root, extra="", ready="window.ipbenchReady = true;", files=None):
    """Writes the good site under root, with `extra` HTML before the scripts; returns index.html's path."""
    from PIL import Image, ImageDraw
    for sub in ("vendor/chart.js", "data", "figures", "videos", "docs"):
        os.makedirs(os.path.join(root, sub), exist_ok=True)
    shutil.copy(CHART_JS, os.path.join(root, "vendor", "chart.js", "chart.min.js"))
    shutil.copy(VIDEO, os.path.join(root, "videos", "render_example.mp4"))
    image = Image.new("RGB", (64, 48), "white")
    ImageDraw.Draw(image).line([(0, 40), (63, 8)], fill="black", width=3)
    image.save(os.path.join(root, "figures", "step.png"))
    contents = {
        "index.html": INDEX.replace("{extra}", extra),
        "report.css": "body { font-family: sans-serif; color: #111; background: #fff; }\n"
                      "td, th { padding: 2px 8px; }\n",
        "report.js": REPORT_JS.replace("{ready}", ready),
        "data/series.js": "window.ipbenchData = " + json.dumps(
            {"t": [0, 0.5, 1, 1.5, 2], "theta": [0.05, -0.02, 0.01, 0.0, 0.0]}) + ";\n",
        "docs/notes.md": NOTES_MD,
    }
    contents.update(files or {})
    for name, text in contents.items():
        with open(os.path.join(root, name), "w", encoding="utf-8") as f:
            f.write(text)
    return os.path.join(root, "index.html")


@pytest.fixture(scope="module")
def driver():
    with site_check.browser() as d:
        yield d


def test_good_site_passes(driver, tmp_path):
    shot = tmp_path / "shot.png"
    result = site_check.check_site(write_site(str(tmp_path)), str(shot), timeout_s=30, driver=driver)
    assert result["problems"] == [], result["problems"]
    assert result["ready"] is True
    with open(VIDEO_JSON, encoding="utf-8") as f:
        meta = json.load(f)
    (video,) = result["videos"]
    assert video["duration_s"] == pytest.approx(meta["frames"] / meta["fps"], abs=0.1)
    assert video["presented_frames"] >= 1
    assert [video["width"], video["height"]] == meta["size"]
    assert video["screen_std"] > site_check.FLAT_VIDEO_STD
    (chart,) = result["charts"]
    assert (chart["id"], chart["datasets"], chart["points"]) == ("#chart-step", 1, 5)
    assert result["tables"] == 1 and result["table_rows"] == [3]
    assert result["images"] == 1
    assert result["links_checked"] == 4
    assert result["screenshot"] == str(shot) and shot.stat().st_size > 0
    assert result["table_text_share"] > site_check.TEXT_SHARE
    # Chromium asks file:// pages for no favicon and logs nothing for this page.
    assert result["console"] == []


FAULTS = {
    "console_error": ('<script>console.error("deliberate console error")</script>', None,
                      ["deliberate console error"]),
    "exception": ('<script>throw new Error("deliberate exception")</script>', None,
                  ["Uncaught Error: deliberate exception"]),
    "missing_image": ('<img src="figures/missing.png" alt="">', None, ["image 'figures/missing.png'"]),
    "image_not_png": ('<img src="figures/text.png" alt="">', {"figures/text.png": "not a png"},
                      ["image 'figures/text.png': did not load"]),
    "missing_script": ('<script src="data/missing.js"></script>', None, ["script 'data/missing.js'"]),
    "missing_stylesheet": ('<link rel="stylesheet" href="missing.css">', None, ["stylesheet 'missing.css'"]),
    "broken_link": ('<a href="docs/nothing.md">x</a>', None, ["link 'docs/nothing.md'"]),
    "broken_anchor": ('<a href="#nowhere">x</a>', None, ["link '#nowhere'"]),
    "md_wrong_anchor": ('<a href="docs/notes.md#no-such-heading">x</a>', None,
                        ["link 'docs/notes.md#no-such-heading'"]),
    "html_wrong_anchor": ('<a href="other.html#gone">x</a>', {"other.html": '<p id="here">x</p>'},
                          ["link 'other.html#gone'"]),
    "http_link": ('<a href="https://example.org/">x</a>', None, ["'https://example.org/'", "network"]),
    "network_script": ('<script src="https://cdn.example.org/x.js"></script>', None,
                       ["script 'https://cdn.example.org/x.js'"]),
    "not_a_video": ('<video src="videos/not_a_video.mp4" muted></video>',
                    {"videos/not_a_video.mp4": "this is text, not H.264\n"},
                    ["not_a_video.mp4", "cannot be played"]),
    "canvas_without_chart": ('<canvas id="empty-chart" class="ipbench-chart"></canvas>', None,
                             ["canvas #empty-chart"]),
    "chart_one_point": ("<canvas id='lonely'></canvas><script>addEventListener('load', () => new Chart("
                        "document.getElementById('lonely'), {type: 'line', data: {labels: [0], datasets: "
                        "[{data: [1]}]}, options: {animation: false}}))</script>", None, ["chart #lonely"]),
    "table_without_data": ('<table id="hollow"><tr><th>nothing</th></tr></table>', None, ["table #hollow"]),
}


@pytest.mark.parametrize("fault", sorted(FAULTS))
def test_fault_is_named(driver, tmp_path, fault):
    extra, files, expected = FAULTS[fault]
    result = site_check.check_site(write_site(str(tmp_path), extra, files=files), timeout_s=20, driver=driver)
    assert any(all(e in p for e in expected) for p in result["problems"]), result["problems"]


def test_never_ready_times_out(driver, tmp_path):
    result = site_check.check_site(write_site(str(tmp_path), ready=""), timeout_s=2, driver=driver)
    assert result["ready"] is False
    assert any("window.ipbenchReady is still false" in p for p in result["problems"]), result["problems"]


def test_invisible_table_text(driver, tmp_path):
    index = write_site(str(tmp_path), '<style>table { color: #fff; }</style>')
    result = site_check.check_site(index, str(tmp_path / "shot.png"), timeout_s=20, driver=driver)
    assert any("first table shows no text" in p for p in result["problems"]), result["problems"]


def test_command_line(tmp_path):
    # Its own browser, as ctest would run it; a planted broken anchor makes it exit 1.
    index = write_site(str(tmp_path), '<a href="#nowhere">x</a>')
    p = subprocess.run([sys.executable, os.path.join(HERE, "site_check.py"), index, "--timeout", "20"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 1, p.stderr
    assert json.loads(p.stdout)["problems"] == ["link '#nowhere': no element with id 'nowhere' in the page"]


def test_markdown_anchors(tmp_path):
    md = tmp_path / "x.md"
    md.write_text("# Table 4: settling times (s)\n\n## `ipbench run` options\n\n## Repeat\n\n## Repeat\n\n"
                  "Setext heading\n---\n\n```\n# fenced\n```\n\n<a id=\"custom-anchor\"></a>\n"
                  "## [Linked](other.md) heading\n", encoding="utf-8")
    assert site_check.markdown_anchors(str(md)) == {
        "table-4-settling-times-s", "ipbench-run-options", "repeat", "repeat-1", "setext-heading",
        "custom-anchor", "linked-heading"}
