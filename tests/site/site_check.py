"""Opens the static site written by `ipbench report` in headless Chromium and lists what is broken.

The tests open the report the way a reader does: Chromium with a file:// URL and no network. `check_site()` returns
a dict whose "problems" list is empty when the page is sound; each problem is one line naming what failed.

What it checks, and why each choice:

* Chromium starts through selenium + chromedriver, headless (`--headless=new`, the real browser rather than the old
  headless shell), `--no-sandbox` only because the tests run as root. It gets no `--allow-file-access-from-files`,
  `--disable-web-security` or the like: those would let fetch()/XHR/ES modules read neighbouring files and hide the
  very failure a reader meets on double-clicking index.html (file:// is an opaque origin, so the page must pull its
  data in through plain `<script src>`). Autoplay and mute flags only spare us a user gesture. Each browser has its
  own --user-data-dir in a temporary folder so that two ctest jobs never share a profile (Chromium locks it).
* It waits for document.readyState == 'complete' and, when the page defines `window.ipbenchReady`, until that is
  true (the page sets it after drawing its charts); a page that never gets there is a problem, not a hang. The
  page must set `window.ipbenchReady = false` in a synchronous script, else the checker, which looks once the
  load event has fired, cannot know there is something to wait for.
* Console: every browser-log entry at level SEVERE (uncaught exceptions, console.error, "Failed to load resource",
  CORS refusals of file:// fetches) is a problem; warnings are reported only.
* Resources: the file behind every img/script/stylesheet/icon/video/source/poster URL must exist (a missing one
  may log nothing when the page catches the error, and Resource Timing lists no file:// loads), images must have
  decoded (complete, naturalWidth > 0; lazy images are made eager first, else those below the fold would count
  as broken), stylesheets must be in document.styleSheets. Nothing may come from the network: the report must
  work offline. Chromium keeps an empty sheet in document.styleSheets even for a stylesheet that failed to load,
  and file:// sheets refuse cssRules (SecurityError), so the file's existence and the console are the real test.
* Videos: metadata with a finite duration > 0 and a frame size, then a seek to the middle and
  requestVideoFrameCallback must report a presented frame, which proves the codec decodes here (Debian's Chromium
  plays H.264, VP9 and AV1; canPlayType is "" for MPEG-4 part 2 "mp4v", OpenCV's fallback codec). Drawing a
  file:// video into a canvas and reading it back throws SecurityError, so the picture is checked in a screenshot
  instead: Chromium 156 headless does composite video frames into screenshots, so a video whose rectangle (control
  bar hidden) is one flat colour is a problem.
* Charts: every canvas holding a Chart.js chart needs a dataset with >= 2 drawn points (finite element x/y, so a
  series of nulls does not pass); a canvas of class `ipbench-chart` without a chart is a problem.
* Tables: counted, with their rows; a table without a single data cell is a problem.
* Links: `#frag` must name an id (or a[name]) in the page; relative/file: links must reach an existing file or
  folder, and their fragment must exist in a linked .html (id/name) or .md (GitHub heading slug or explicit id);
  http(s) and other schemes are problems (the report must not link to the network), mailto: is allowed.
* Screenshot (optional): the whole page as one PNG, taken by enlarging the viewport to the page's height (capped
  at MAX_SCREENSHOT_HEIGHT), so that what is measured (the first table's rectangle) is what is captured. The shot
  must not be blank and the first table's rectangle in it must show text contrasting with its background.

Command line: /usr/bin/python3 tests/site/site_check.py INDEX.html [--screenshot OUT.png] [--timeout S]
prints the result as JSON and exits 0 without problems, 1 with.
"""
import argparse
import base64
import contextlib
import html.parser
import io
import json
import os
import pathlib
import re
import shutil
import sys
import tempfile
import time
import urllib.parse
import urllib.request

CHROMIUM = os.environ.get("IPBENCH_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("IPBENCH_CHROMEDRIVER", "/usr/bin/chromedriver")
WINDOW = (1400, 1000)
# Chromium captures pages of 40000 px and more fine (the repository's report is about that tall with the robust-
# tuning and budget-curve studies in it, their tables one click away); the cap bounds memory (1400 x 48000 RGBA is
# 269 MB) for a runaway page.
MAX_SCREENSHOT_HEIGHT = 48000
# Grey-level standard deviations (0..255): a blank page or a black video is ~0 (a flat frame's compression noise
# should stay well below 2); the test site's page measures ~55 and the example video's middle frame ~35.
BLANK_STD = 3.0
FLAT_VIDEO_STD = 2.0
# A table with text has at least this share of pixels far (> TEXT_CONTRAST grey levels) from its background.
TEXT_CONTRAST = 80
TEXT_SHARE = 0.002

BROWSER_FLAGS = [
    "--headless=new",
    "--no-sandbox",  # root cannot use the setuid/namespace sandbox
    f"--window-size={WINDOW[0]},{WINDOW[1]}",
    # Layout width then never changes when the screenshot enlarges the viewport (a vanishing scrollbar would
    # resize responsive charts mid-shot).
    "--hide-scrollbars",
    "--force-device-scale-factor=1",  # screenshot pixels == CSS pixels
    "--mute-audio",
    # Containers often give /dev/shm 64 MB, too little for Chromium's shared memory: use /tmp instead.
    "--disable-dev-shm-usage",
    "--autoplay-policy=no-user-gesture-required",
    # Less start-up work and no attempts to reach Google's servers from an offline machine.
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@contextlib.contextmanager
def browser(start_attempts=2):
    """Yields a selenium Chrome driver on headless Chromium; always quits it and removes its profile."""
    from selenium import webdriver
    from selenium.common.exceptions import WebDriverException
    from selenium.webdriver.chrome.service import Service

    for attempt in range(start_attempts):
        profile = tempfile.mkdtemp(prefix="ipbench-chromium-")
        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        for flag in BROWSER_FLAGS + [f"--user-data-dir={profile}"]:
            options.add_argument(flag)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        try:
            driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
            break
        except WebDriverException:
            shutil.rmtree(profile, ignore_errors=True)
            # Under a loaded machine (parallel ctest) Chromium sometimes misses chromedriver's start-up deadline.
            if attempt + 1 == start_attempts:
                raise
            time.sleep(1)
    try:
        yield driver
    finally:
        try:
            driver.quit()
        finally:
            shutil.rmtree(profile, ignore_errors=True)


# --- Link targets ----------------------------------------------------------------------------------------------------

class _IdCollector(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids = set()

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if value is not None and (name == "id" or (name == "name" and tag == "a")):
                self.ids.add(value)


def html_ids(path):
    """The fragment targets of an HTML file: element ids and a[name]."""
    parser = _IdCollector()
    with open(path, encoding="utf-8", errors="replace") as f:
        parser.feed(f.read())
    return parser.ids


def github_slug(heading):
    """GitHub's anchor for a heading's rendered text: lowercase, punctuation except - and _ dropped, spaces -> -."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links and images keep their text
    text = re.sub(r"<[^>]+>", "", text)  # inline HTML renders as nothing in the text
    text = re.sub(r"[^\w\- ]", "", text.strip().lower())
    return text.replace(" ", "-")


def markdown_anchors(path):
    """The fragments a .md file answers on GitHub: heading slugs (-1, -2 for repeats) and explicit id/name."""
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().splitlines()
    anchors, seen = set(), {}

    def add_heading(text):
        slug = github_slug(text)
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        anchors.add(slug if n == 0 else f"{slug}-{n}")

    fence = None
    previous = ""
    for line in lines:
        stripped = line.strip()
        marker = re.match(r"^ {0,3}(`{3,}|~{3,})", line)
        if fence:
            if marker and marker.group(1)[0] == fence[0] and len(marker.group(1)) >= len(fence):
                fence = None
            previous = ""
            continue
        if marker:
            fence = marker.group(1)
            previous = ""
            continue
        atx = re.match(r"^ {0,3}#{1,6}(?:\s+(.*?))?(?:\s+#+)?\s*$", line)
        if atx:
            add_heading(atx.group(1) or "")
            previous = ""
            continue
        # Setext: a paragraph line underlined with === or ---.
        if previous and re.match(r"^ {0,3}(=+|-+)\s*$", line) and not re.match(r"^\s*([-*+]|\d+[.)])\s", previous):
            add_heading(previous)
            previous = ""
            continue
        previous = stripped
    for match in re.finditer(r"""\b(?:id|name)\s*=\s*["']([^"']+)["']""", "\n".join(lines)):
        anchors.add(match.group(1))
    return anchors


def _file_path(url):
    return urllib.request.url2pathname(urllib.parse.urlsplit(url).path)


def _check_link(raw, url, page_path, page_ids, cache):
    """Returns a problem line or None."""
    if raw.startswith("#"):
        frag = urllib.parse.unquote(raw[1:])
        if frag and frag not in page_ids:
            return f"link {raw!r}: no element with id {frag!r} in the page"
        return None
    parts = urllib.parse.urlsplit(url)
    scheme = parts.scheme.lower()
    if scheme == "mailto":
        return None
    if scheme in ("http", "https"):
        return f"link {raw!r}: the report must not link to the network"
    if scheme != "file":
        return f"link {raw!r}: scheme {scheme}: is not allowed in the report"
    path = _file_path(url)
    if not os.path.exists(path):
        return f"link {raw!r}: {path} does not exist"
    frag = urllib.parse.unquote(parts.fragment)
    if not frag or os.path.isdir(path):
        return None
    if os.path.samefile(path, page_path):
        targets = page_ids
    else:
        suffix = os.path.splitext(path)[1].lower()
        if suffix in (".html", ".htm"):
            kind = html_ids
        elif suffix in (".md", ".markdown"):
            kind = markdown_anchors
        else:
            return None
        if path not in cache:
            cache[path] = kind(path)
        targets = cache[path]
    if frag not in targets:
        return f"link {raw!r}: {os.path.basename(path)} has no anchor {frag!r}"
    return None


# --- In-page scripts ------------------------------------------------------------------------------------------------

_WAIT_IMAGES_JS = """
const limitMs = arguments[0], done = arguments[arguments.length - 1];
const images = Array.from(document.images);
for (const img of images) if (img.loading === 'lazy') img.loading = 'eager';
const pending = images.filter(img => !img.complete);
if (!pending.length) return done(0);
const timer = setTimeout(() => done(pending.filter(img => !img.complete).length), limitMs);
Promise.all(pending.map(img => new Promise(r => {
  img.addEventListener('load', r, {once: true}); img.addEventListener('error', r, {once: true});
}))).then(() => { clearTimeout(timer); done(0); });
"""

_COLLECT_JS = """
const label = (el, i, what) => el.id ? '#' + el.id : `${what} ${i + 1}`;
const resources = [];
document.querySelectorAll('img').forEach(el => resources.push({kind: 'image', raw: el.getAttribute('src') || '',
  url: el.currentSrc || el.src, complete: el.complete, naturalWidth: el.naturalWidth}));
document.querySelectorAll('script[src]').forEach(el => resources.push({kind: 'script',
  raw: el.getAttribute('src'), url: el.src}));
const sheets = Array.from(document.styleSheets);
document.querySelectorAll('link[rel~="stylesheet" i][href]').forEach(el => resources.push({kind: 'stylesheet',
  raw: el.getAttribute('href'), url: el.href, inSheets: !!el.sheet && sheets.includes(el.sheet)}));
document.querySelectorAll('link[rel~="icon" i][href]').forEach(el => resources.push({kind: 'icon',
  raw: el.getAttribute('href'), url: el.href}));
document.querySelectorAll('video[src]').forEach(el => resources.push({kind: 'video',
  raw: el.getAttribute('src'), url: el.src}));
document.querySelectorAll('video[poster]').forEach(el => resources.push({kind: 'video poster',
  raw: el.getAttribute('poster'), url: el.poster}));
document.querySelectorAll('video source[src]').forEach(el => resources.push({kind: 'video source',
  raw: el.getAttribute('src'), url: el.src}));

const charts = [];
const chartJs = !!(window.Chart && window.Chart.getChart);
document.querySelectorAll('canvas').forEach((c, i) => {
  const chart = chartJs ? window.Chart.getChart(c) : undefined;
  const entry = {id: label(c, i, 'canvas'), ipbench: c.classList.contains('ipbench-chart'), chart: !!chart};
  if (chart) {
    entry.type = chart.config.type;
    entry.width = chart.width; entry.height = chart.height;
    entry.per_dataset = chart.data.datasets.map((ds, k) => {
      const meta = chart.getDatasetMeta(k);
      const drawn = (meta.data || []).filter(e => e && Number.isFinite(e.x) && Number.isFinite(e.y)).length;
      return {label: ds.label === undefined ? '' : String(ds.label), values: (ds.data || []).length, points: drawn};
    });
  }
  charts.push(entry);
});

const tables = Array.from(document.querySelectorAll('table')).map((t, i) => ({id: label(t, i, 'table'),
  rows: t.rows.length, cells: t.querySelectorAll('td').length}));

const links = Array.from(document.querySelectorAll('a[href]')).map(a => ({raw: a.getAttribute('href'),
  url: a.href}));
const ids = Array.from(document.querySelectorAll('[id]')).map(e => e.id)
  .concat(Array.from(document.querySelectorAll('a[name]')).map(e => e.getAttribute('name')));

return {resources, charts, chartJs, tables, links, ids, videos: document.querySelectorAll('video').length};
"""

# Proves one video decodes: metadata, then a presented frame after a seek to the middle (or, failing that, muted
# playback). Every path ends in done() before Selenium's script timeout.
_VIDEO_JS = """
const index = arguments[0], limitMs = arguments[1], done = arguments[arguments.length - 1];
const v = document.querySelectorAll('video')[index];
const res = {id: v.id ? '#' + v.id : `video ${index + 1}`, src: v.currentSrc || v.src || ''};
let finished = false, timer = 0, playTimer = 0;
function finish(how) {
  if (finished) return;
  finished = true; clearTimeout(timer); clearTimeout(playTimer);
  try { v.pause(); } catch (e) {}
  Object.assign(res, {how, src: v.currentSrc || v.src || '', readyState: v.readyState,
    duration_s: Number.isFinite(v.duration) ? v.duration : null, width: v.videoWidth, height: v.videoHeight,
    error: v.error ? `MediaError ${v.error.code} (${{1: 'aborted', 2: 'network', 3: 'decode',
      4: 'format or codec not supported'}[v.error.code]})${v.error.message ? ': ' + v.error.message : ''}` : null,
    networkState: v.networkState});
  done(res);
}
timer = setTimeout(() => finish('timeout'), limitMs);
v.muted = true;
v.addEventListener('error', () => finish('error'));
// With <source> children a failure fires on the source element and the video just ends up without a source.
v.querySelectorAll('source').forEach(s => s.addEventListener('error', () => {
  if (v.networkState === HTMLMediaElement.NETWORK_NO_SOURCE) finish('no usable source');
}));
v.scrollIntoView({block: 'center'});
function metadata() {
  if (!(Number.isFinite(v.duration) && v.duration > 0)) return finish('bad duration');
  if (!v.requestVideoFrameCallback) return finish('no requestVideoFrameCallback');
  v.requestVideoFrameCallback((now, meta) => {
    res.presented_frames = meta.presentedFrames; res.media_time_s = meta.mediaTime;
    // Two animation frames so that the compositor has painted the frame before the screenshot.
    requestAnimationFrame(() => requestAnimationFrame(() => finish('frame')));
  });
  v.currentTime = v.duration / 2;
  playTimer = setTimeout(() => { const p = v.play(); if (p) p.catch(() => {}); }, limitMs / 3);
}
if (v.error) finish('error');
else if (v.networkState === HTMLMediaElement.NETWORK_NO_SOURCE) finish('no usable source');
else if (v.readyState >= 1) metadata();
else {
  v.addEventListener('loadedmetadata', metadata, {once: true});
  if (v.preload === 'none' || v.networkState === HTMLMediaElement.NETWORK_EMPTY) v.load();
}
"""

_RECT_JS = """
const el = arguments[0] === null ? document.querySelector('table')
                                 : document.querySelectorAll('video')[arguments[0]];
if (!el) return null;
const r = el.getBoundingClientRect();
return {x: r.left + scrollX, y: r.top + scrollY, left: r.left, top: r.top, width: r.width, height: r.height,
        innerWidth, innerHeight};
"""

_TWO_FRAMES_JS = """
const done = arguments[arguments.length - 1];
requestAnimationFrame(() => requestAnimationFrame(() => done(true)));
"""


def _grey(png_bytes):
    import numpy as np
    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png_bytes)).convert("L"), dtype=float)


def _crop(grey, x, y, width, height):
    h, w = grey.shape
    x0, y0 = max(0, int(round(x))), max(0, int(round(y)))
    x1, y1 = min(w, int(round(x + width))), min(h, int(round(y + height)))
    return grey[y0:y1, x0:x1] if x1 > x0 and y1 > y0 else None


def _check_video(driver, index, timeout_s, problems):
    info = driver.execute_async_script(_VIDEO_JS, index, int(timeout_s * 1000))
    info["screen_std"] = None
    name = f"{'video ' if info['id'].startswith('#') else ''}{info['id']} ({info['src'] or 'no src'})"
    if info["how"] != "frame":
        why = {"timeout": f"no presented frame within {timeout_s:g} s (readyState {info['readyState']})",
               "error": f"cannot be played: {info['error']}",
               "no usable source": "none of its sources can be played",
               "bad duration": f"duration is {info['duration_s']}",
               "no requestVideoFrameCallback": "the browser has no requestVideoFrameCallback"}[info["how"]]
        problems.append(f"{name}: {why}")
        return info
    if not (info["width"] > 0 and info["height"] > 0):
        problems.append(f"{name}: frame size {info['width']}x{info['height']}")
    rect = driver.execute_script(_RECT_JS, index)
    if rect and rect["width"] > 0 and rect["height"] > 0:
        # Without its control bar the rectangle shows only the decoded picture.
        controls = driver.execute_script(
            "const v = document.querySelectorAll('video')[arguments[0]]; const c = v.controls; v.controls = false;"
            "return c;", index)
        try:
            driver.execute_async_script(_TWO_FRAMES_JS)
            crop = _crop(_grey(driver.get_screenshot_as_png()), rect["left"], rect["top"], rect["width"],
                         rect["height"])
        finally:
            driver.execute_script("document.querySelectorAll('video')[arguments[0]].controls = arguments[1];",
                                  index, controls)
        if crop is not None:
            info["screen_std"] = round(float(crop.std()), 2)
            if info["screen_std"] < FLAT_VIDEO_STD:
                problems.append(f"{name}: the frame on screen is one flat colour (grey std {info['screen_std']})")
    return info


def _screenshot(driver, path, problems):
    """Whole-page PNG at `path`; returns (grey std, first-table text share or None)."""
    driver.execute_script("window.scrollTo(0, 0)")
    width, height = driver.execute_script(
        "return [innerWidth, Math.max(document.documentElement.scrollHeight, document.body ? "
        "document.body.scrollHeight : 0, innerHeight)]")
    if height > MAX_SCREENSHOT_HEIGHT:
        problems.append(f"screenshot: the page is {height} px tall, only the top {MAX_SCREENSHOT_HEIGHT} px are shot")
        height = MAX_SCREENSHOT_HEIGHT
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
    try:
        driver.execute_async_script(_TWO_FRAMES_JS)
        table = driver.execute_script(_RECT_JS, None)
        png = base64.b64decode(driver.execute_cdp_cmd("Page.captureScreenshot", {"format": "png"})["data"])
    finally:
        driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "wb") as f:
        f.write(png)
    grey = _grey(png)
    std = round(float(grey.std()), 2)
    if std < BLANK_STD:
        problems.append(f"screenshot {path}: the page looks blank (grey std {std})")
    share = None
    if table:
        crop = _crop(grey, table["x"], table["y"], table["width"], table["height"])
        if crop is None:
            problems.append("screenshot: the first table is not inside the shot")
        else:
            import numpy as np
            share = round(float(np.mean(np.abs(crop - np.median(crop)) > TEXT_CONTRAST)), 4)
            if share < TEXT_SHARE:
                problems.append(f"screenshot: the first table shows no text (share of contrasting pixels {share})")
    return std, share


def check_site(index_html_path, screenshot_path=None, timeout_s=60, driver=None):
    """Checks the page at index_html_path in headless Chromium (a new browser unless `driver` is given).

    Returns {"problems": [str], "warnings": [str], "console": [{"level", "source", "message"}], "url": str,
    "ready": bool | None (window.ipbenchReady; None when the page does not define it), "videos": [{"id", "src",
    "duration_s", "presented_frames", "media_time_s", "width", "height", "screen_std", ...}], "charts": [{"id",
    "type", "datasets", "points", "per_dataset"}], "tables": N, "table_rows": [N], "images": N,
    "resources_checked": N, "links_checked": N, "screenshot": path | None, "screenshot_std": float | None,
    "table_text_share": float | None}. timeout_s bounds each wait (page load, readiness, each video)."""
    page_path = os.path.abspath(index_html_path)
    url = pathlib.Path(page_path).as_uri()
    problems, result = [], {"url": url, "problems": None, "warnings": [], "console": [], "ready": None,
                            "videos": [], "charts": [], "tables": 0, "table_rows": [], "images": 0,
                            "resources_checked": 0, "links_checked": 0, "screenshot": None,
                            "screenshot_std": None, "table_text_share": None}
    result["problems"] = problems
    if not os.path.isfile(page_path):
        problems.append(f"{page_path} does not exist")
        return result
    if driver is None:
        with browser() as own:
            return check_site(index_html_path, screenshot_path, timeout_s, own)
    from selenium.common.exceptions import TimeoutException

    # A shared driver: leave the previous page and drop its log entries, restore the window.
    driver.get("about:blank")
    driver.get_log("browser")
    driver.set_window_size(*WINDOW)
    driver.set_page_load_timeout(timeout_s)
    driver.set_script_timeout(timeout_s + 10)  # the in-page scripts give up first, with a reason

    try:
        driver.get(url)
    except TimeoutException:
        problems.append(f"the page did not finish loading within {timeout_s:g} s")
        driver.execute_script("window.stop()")
    deadline = time.monotonic() + timeout_s
    while driver.execute_script("return document.readyState") != "complete" and time.monotonic() < deadline:
        time.sleep(0.05)
    if driver.execute_script("return 'ipbenchReady' in window"):
        ready = driver.execute_script("return window.ipbenchReady")
        while ready is not True and time.monotonic() < deadline:
            time.sleep(0.05)
            ready = driver.execute_script("return window.ipbenchReady")
        result["ready"] = ready is True
        if ready is not True:
            problems.append(f"window.ipbenchReady is still {json.dumps(ready)} after {timeout_s:g} s")

    pending = driver.execute_async_script(_WAIT_IMAGES_JS, int(max(1.0, deadline - time.monotonic()) * 1000))
    if pending:
        problems.append(f"{pending} image(s) still loading after {timeout_s:g} s")
    dom = driver.execute_script(_COLLECT_JS)

    for res in dom["resources"]:
        what = f"{res['kind']} {res['raw']!r}"
        scheme = urllib.parse.urlsplit(res["url"]).scheme.lower()
        if not res["raw"] and res["kind"] == "image":
            problems.append("image without src")
            continue
        if scheme == "file":
            path = _file_path(res["url"])
            if not os.path.isfile(path):
                problems.append(f"{what}: {path} does not exist")
                continue
        elif scheme in ("http", "https"):
            problems.append(f"{what}: loaded from the network (the report must work offline)")
            continue
        elif scheme not in ("data", "blob"):
            problems.append(f"{what}: scheme {scheme}: cannot be loaded")
            continue
        if res["kind"] == "image" and not (res["complete"] and res["naturalWidth"] > 0):
            problems.append(f"{what}: did not load as an image")
        if res["kind"] == "stylesheet" and not res["inSheets"]:
            problems.append(f"{what}: not in document.styleSheets")
    result["resources_checked"] = len(dom["resources"])
    result["images"] = sum(1 for r in dom["resources"] if r["kind"] == "image")

    for chart in dom["charts"]:
        if not chart["chart"]:
            if chart["ipbench"]:
                why = "" if dom["chartJs"] else " (Chart.js is not loaded)"
                problems.append(f"canvas {chart['id']}: class ipbench-chart but no Chart.js chart{why}")
            continue
        per = chart["per_dataset"]
        entry = {"id": chart["id"], "type": chart["type"], "datasets": len(per),
                 "points": sum(d["points"] for d in per), "per_dataset": per}
        result["charts"].append(entry)
        if not per:
            problems.append(f"chart {chart['id']}: no datasets")
        elif max(d["points"] for d in per) < 2:
            problems.append(f"chart {chart['id']}: no dataset with 2 or more drawn points")
        if not (chart["width"] > 0 and chart["height"] > 0):
            problems.append(f"chart {chart['id']}: drawn at {chart['width']}x{chart['height']} px")

    result["tables"] = len(dom["tables"])
    result["table_rows"] = [t["rows"] for t in dom["tables"]]
    for table in dom["tables"]:
        if table["cells"] == 0:
            problems.append(f"table {table['id']}: no data cells")

    ids, cache = set(dom["ids"]), {}
    for link in dom["links"]:
        problem = _check_link(link["raw"], link["url"], page_path, ids, cache)
        if problem:
            problems.append(problem)
    result["links_checked"] = len(dom["links"])

    for index in range(dom["videos"]):
        result["videos"].append(_check_video(driver, index, timeout_s, problems))

    if screenshot_path:
        result["screenshot_std"], result["table_text_share"] = _screenshot(driver, screenshot_path, problems)
        result["screenshot"] = os.path.abspath(screenshot_path)

    # Last, so that whatever the checks above provoked (a video's decode error, a late exception) is included.
    for entry in driver.get_log("browser"):
        item = {"level": entry.get("level"), "source": entry.get("source"), "message": entry.get("message")}
        result["console"].append(item)
        if item["level"] == "SEVERE":
            problems.append(f"console error ({item['source']}): {item['message']}")
        elif item["level"] == "WARNING":
            result["warnings"].append(f"console warning ({item['source']}): {item['message']}")
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("index", help="the report's index.html")
    parser.add_argument("--screenshot", help="write a full-page PNG here and check it")
    parser.add_argument("--timeout", type=float, default=60, help="seconds for each wait (default 60)")
    args = parser.parse_args(argv)
    result = check_site(args.index, args.screenshot, args.timeout)
    json.dump(result, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 1 if result["problems"] else 0


if __name__ == "__main__":
    sys.exit(main())
