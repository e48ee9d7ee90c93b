"""The report in a real browser: headless Chromium (Debian's) opens `ipbench report`'s site from file://, for the
small results folder of the C++ tests (ctest fixture site.results) and for the repository's own results/.

Checked (tests/site/site_check.py): no console errors and no failed resource loads, every image decoded, every
chart drawn with data, the video has a duration and presents frames, every link and anchor resolves, and a
full-page screenshot is not blank and shows the table. Then what the page says, read from the DOM: every row of
Table 4 has its definition linking to docs/table4.md#rows, the star sits on the best value of the row, every
table, figure, plot and video names the command and revision that made it, and the page opens with its At-a-glance
table (and, for the small folder, its stress figures decoded). Python's ipbench.report writes the
same bytes as the program."""
import json
import os
import shutil
import subprocess

import pytest

import site_check

SOURCE_DIR = os.environ["IPBENCH_SOURCE_DIR"]
CLI = os.environ["IPBENCH_CLI"]
SMALL_RESULTS = os.environ["IPBENCH_SITE_RESULTS"]
# Screenshots are kept in the build folder, to look at after a run.
SHOTS = os.environ.get("IPBENCH_SITE_SHOTS", os.getcwd())


def report(results, out):
    p = subprocess.run([CLI, "report", results, "--out", out], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return os.path.join(out, "index.html")


@pytest.fixture(scope="module")
def driver():
    with site_check.browser() as d:
        yield d


@pytest.fixture(scope="module")
def small_site(tmp_path_factory):
    return report(SMALL_RESULTS, str(tmp_path_factory.mktemp("small") / "site"))


@pytest.fixture(scope="module")
def repo_site(tmp_path_factory):
    results = os.path.join(SOURCE_DIR, "results")
    if not os.path.isfile(os.path.join(results, "table4", "paper", "table4.json")):
        pytest.fail("the repository's results/ has no Table 4: run `bash scripts/run_main.sh` first")
    return report(results, str(tmp_path_factory.mktemp("repo") / "site"))


def assert_clean(summary):
    assert summary["problems"] == [], "\n".join(summary["problems"])


def test_the_small_report_renders_in_chromium(driver, small_site):
    shot = os.path.join(SHOTS, "site_small.png")
    s = site_check.check_site(small_site, screenshot_path=shot, driver=driver)
    assert_clean(s)
    # At a glance, Table 4, the run's metrics, the tuning, the sweep's summary, two stress tables per stress folder
    assert s["tables"] >= 9
    # theta, x and u of the run, the tuning's front and the sweep's metric against the pole mass
    assert len(s["charts"]) == 5, s["charts"]
    assert all(c["points"] >= 2 for c in s["charts"]), s["charts"]
    assert len(s["videos"]) == 1
    video = s["videos"][0]
    assert 1.5 < video["duration_s"] < 2.5, video  # rendered with duration_s=2
    assert video["presented_frames"] >= 1, video
    assert s["links_checked"] > 10


def test_the_repository_report_renders_in_chromium(driver, repo_site):
    shot = os.path.join(SHOTS, "site_repo.png")
    s = site_check.check_site(repo_site, screenshot_path=shot, driver=driver)
    assert_clean(s)
    # Both presets' Table 4 of each table set, with every controller.
    assert s["tables"] >= 6
    assert len(s["charts"]) >= 6, s["charts"]  # theta, x, u of both presets' runs at least
    assert s["videos"] and all(v["duration_s"] > 0 and v["presented_frames"] >= 1 for v in s["videos"]), s["videos"]


def dom(driver, index, script):
    driver.get("file://" + os.path.abspath(index))
    return driver.execute_script(script)


def test_the_page_says_what_each_row_means_and_marks_the_best(driver, repo_site):
    rows = dom(driver, repo_site, """
        return Array.from(document.querySelectorAll('table.table4 tbody tr')).map(tr => ({
          id: tr.id,
          definition: (tr.querySelector('.definition') || {}).textContent || '',
          doc: Array.from(tr.querySelectorAll('.definition a')).map(a => a.getAttribute('href')),
          ours: Array.from(tr.querySelectorAll('td.ours')).map(td => ({
            best: td.classList.contains('best'), value: td.getAttribute('title') }))
        }));""")
    assert len(rows) >= 2 * 25
    folders = {}
    for preset_dir in ("table4/paper", "table4/ctms"):
        with open(os.path.join(SOURCE_DIR, "results", preset_dir, "table4.json"), encoding="utf-8") as f:
            folders[preset_dir.replace("/", "-")] = json.load(f)
    checked = 0
    for r in rows:
        assert r["definition"].strip(), r["id"]
        assert any(h.endswith("docs/table4.md#rows") for h in r["doc"]), r
        for key, table in folders.items():
            if not r["id"].startswith(key + "-"):
                continue
            metric = r["id"][len(key) + 1:]
            row = next(x for x in table["rows"] if x["metric"] == metric)
            if row["better"] not in ("lower", "higher"):
                assert not any(c["best"] for c in r["ours"]), r["id"]
                continue
            failed = next(x for x in table["rows"] if x["metric"] == "failed")["values"]
            values = {c: v["ours"] for c, v in row["values"].items()
                      if isinstance(v["ours"], (int, float)) and not isinstance(v["ours"], bool)
                      and failed[c]["ours"] is not True}
            if len(values) < 2:
                continue
            best = min(values.values()) if row["better"] == "lower" else max(values.values())
            starred = [c for c, cell in zip(table["controllers"], r["ours"]) if cell["best"]]
            expected = [c for c in table["controllers"] if c in values and values[c] == best]
            if len(expected) == len(values):
                expected = []  # everyone equal: nobody is better
            assert starred == expected, (r["id"], starred, values)
            checked += 1
    assert checked >= 2 * 15


def test_every_table_figure_plot_and_video_names_its_command_and_revision(driver, repo_site):
    made = dom(driver, repo_site, """
        const blocks = Array.from(document.querySelectorAll('.preset, .run, .video, .tuning, .sweep, .stress'));
        const figures = Array.from(document.querySelectorAll('figure'));
        return {
          blocks: blocks.map(b => ({ id: b.id, text: (b.querySelector('.made') || {}).textContent || '' })),
          figures: figures.map(f => f.querySelector('figcaption').textContent),
        };""")
    assert len(made["blocks"]) >= 6 + 2 + 1 + 2  # Table 4 folders, runs, a video, tunings
    for b in made["blocks"]:
        assert "Made by ipbench " in b["text"] and " at revision " in b["text"], b
    assert len(made["figures"]) >= 6
    for caption in made["figures"]:
        assert "Made by ipbench " in caption and " at revision " in caption, caption


def test_the_page_opens_with_who_leads_and_shows_the_stress_figures(driver, small_site):
    seen = dom(driver, small_site, """
        const glance = document.querySelector('main > section:first-child');
        const r = glance.getBoundingClientRect();
        const stress = Array.from(document.querySelectorAll('#stress .stress')).map(b => ({
          id: b.id, kind: b.querySelector('.kind').textContent,
          images: Array.from(b.querySelectorAll('figure img')).map(i => ({
            src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0 })),
          captions: Array.from(b.querySelectorAll('figcaption')).map(f => f.textContent),
          tables: b.querySelectorAll('table.stress-summary tbody tr').length }));
        return { id: glance.id, top: r.top + window.scrollY, height: r.height, viewport: window.innerHeight,
                 leaders: Array.from(glance.querySelectorAll('td[data-leader]')).map(td => td.dataset.leader),
                 stress };""")
    assert seen["id"] == "glance", seen
    # It starts on the first screen and fits in one.
    assert seen["top"] < seen["viewport"] / 2 and seen["height"] < seen["viewport"], seen
    assert set(seen["leaders"]) <= {"lqr", "pid"} and len(seen["leaders"]) >= 8, seen["leaders"]
    assert [b["kind"] for b in seen["stress"]] == ["defaults", "tuned controllers"], seen["stress"]
    for b in seen["stress"]:
        assert b["tables"] == 4, b  # lqr and pid in the breaking points' and in the scores' table
        assert [os.path.basename(i["src"]) for i in b["images"]] == ["scores.png", "stress_input_delay.png"], b
        assert all(i["ok"] for i in b["images"]), b
        assert b["captions"][1].startswith("input delay [ms]"), b


def test_python_report_writes_what_the_program_writes(tmp_path):
    import ipbench

    a = report(SMALL_RESULTS, str(tmp_path / "cli"))
    r = ipbench.report(SMALL_RESULTS, out=str(tmp_path / "py"))
    assert r.code == 0 and r.out == str(tmp_path / "py" / "index.html")

    def tree(d):
        return {os.path.relpath(os.path.join(root, f), d): open(os.path.join(root, f), "rb").read()
                for root, _, files in os.walk(d) for f in files}

    assert tree(os.path.dirname(a)) == tree(str(tmp_path / "py"))
    with pytest.raises(ipbench.ScenarioError, match="no such folder"):
        ipbench.report(str(tmp_path / "missing"), out=str(tmp_path / "none"))
    assert not os.path.exists(tmp_path / "none")
