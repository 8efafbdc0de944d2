"""Report pages and a meshcat replay in a real headless Chromium (DevTools protocol, tests/browser.py).

Each page is loaded from file:// and must log no console error, make no request outside the
file (only file://, data: and blob: URLs), and show what it is for: the report's figures are
drawn in a full-page screenshot, the meshcat canvas is not blank.  Screenshots are kept in
tests/artifacts/ (gitignored).
"""
import shutil
import sys
import time
from importlib import resources
from io import BytesIO
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from browser import Browser, find_chromium  # noqa: E402

from squeezeroll.reports.batch import run_batch  # noqa: E402
from squeezeroll.trajectories.pipeline import PipelineConfig  # noqa: E402

# Headless Chromium pages: run with the slow tests (the README's test command and .ci/run).
pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(find_chromium() is None,
                                 reason="chromium is not installed (CI installs it: apt-get install -y chromium)")]
ARTIFACTS = Path(__file__).parent / "artifacts"
ALLOWED_SCHEMES = ("file://", "data:", "blob:")
PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))
#: The box's colour in the meshcat scene (RGBA): rendered pixels are clearly bluer than the grey sky.
BOX_RGBA = (0.1, 0.3, 0.9, 1.0)


def meshcat_replay(out_dir):
    """A meshcat page like the trajectories stage's replay: a static HTML of a scene with a box."""
    from pydrake.geometry import Box, Meshcat, MeshcatParams, Rgba
    from pydrake.math import RigidTransform
    params = MeshcatParams()
    params.host = "localhost"
    meshcat = Meshcat(params)
    meshcat.SetObject("part", Box(0.3, 0.2, 0.1), Rgba(*BOX_RGBA))
    meshcat.SetTransform("part", RigidTransform([0.0, 0.0, 0.05]))
    path = Path(out_dir) / "replay.html"
    path.write_text(meshcat.StaticHtml())
    return path


def simulator_with_meshcat(plan, mech, *, meshcat_html, mu=None):
    html = meshcat_replay(Path(meshcat_html).parent)
    return {"ok": True, "html": str(html), "per_start": [{"start": "[0,0]", "final_state": 0, "ok": True}]}


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """A batch of three good parts (a thin beam among them) and a broken one, each report with a meshcat
    replay beside it."""
    root = tmp_path_factory.mktemp("site")
    src = root / "parts"
    src.mkdir()
    shutil.copy(PARTS / "trapezoid.json", src / "trapezoid.json")
    shutil.copy(PARTS / "pentagon_fig6.json", src / "pentagon_fig6.json")  # long plan notations in its tables
    (src / "beam.json").write_text('{"name": "beam", "units": "um", '
                                   '"vertices": [[0, 0], [200, 0], [200, 10], [0, 10]]}')
    (src / "broken.svg").write_text("<svg")
    res = run_batch(src, root / "reports", PipelineConfig(mu_available=1.5, simulate=True), progress=False,
                    simulate=simulator_with_meshcat)
    assert [r["status"] for r in res.rows] == ["ok", "error", "ok", "ok"]
    return root / "reports"


@pytest.fixture(scope="module")
def browser():
    with Browser(window=(1280, 1000)) as b:
        yield b


def load(browser, path):
    page = browser.new_page()
    page.goto(Path(path).resolve().as_uri())
    return page


def assert_offline_and_clean(page):
    outside = [u for u in page.requests if not u.startswith(ALLOWED_SCHEMES)]
    assert not outside, f"requests outside the file: {outside}"
    assert page.requests and page.requests[0].startswith("file://")
    assert page.errors == [], page.errors


def pixels(png):
    from PIL import Image
    return np.asarray(Image.open(BytesIO(png)).convert("RGB")).astype(float)


def save(name, png):
    ARTIFACTS.mkdir(exist_ok=True)
    (ARTIFACTS / name).write_bytes(png)


def test_report_page_loads_offline_and_shows_its_figures(browser, site):
    page = load(browser, site / "trapezoid" / "index.html")
    try:
        assert_offline_and_clean(page)
        images = page.evaluate("""Array.from(document.images).map(i => {
            const r = i.getBoundingClientRect();
            return {src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0,
                    x: r.left + window.scrollX, y: r.top + window.scrollY, w: r.width, h: r.height};
        })""")
        figures = {i["src"] for i in images}
        assert {"figures/part.png", "figures/functions.png", "figures/thresholds.png", "figures/plan.png",
                "figures/friction.png"} <= figures
        assert all(i["ok"] for i in images), [i["src"] for i in images if not i["ok"]]
        png = page.screenshot(full_page=True)
        save("report.png", png)
        shot = pixels(png)
        for i in images:  # each figure is drawn where the page puts it: not a blank box
            x0, y0 = int(i["x"]), int(i["y"])
            region = shot[y0:y0 + int(i["h"]), x0:x0 + int(i["w"])]
            assert region.size and i["w"] > 100 and i["h"] > 100, i
            dark = (region.mean(axis=2) < 128).mean()
            assert region.std() > 20 and dark > 0.005, (i["src"], region.std(), dark)
        assert page.evaluate("document.body.innerText.includes('CERTIFIED')")
        frame = page.evaluate("(document.querySelector('iframe') || {getAttribute: () => null}).getAttribute('src')")
        assert frame == "simulation/replay.html"
    finally:
        page.close()


def test_meshcat_replay_is_offline_and_not_blank(browser, site):
    page = load(browser, site / "trapezoid" / "simulation" / "replay.html")
    try:
        assert_offline_and_clean(page)
        rect = page.evaluate("""(() => { const c = document.querySelector('canvas');
            if (!c) return null; const r = c.getBoundingClientRect();
            return {x: r.left, y: r.top, w: r.width, h: r.height}; })()""")
        assert rect and rect["w"] > 200 and rect["h"] > 200
        png = page.screenshot(full_page=False)
        save("meshcat.png", png)
        shot = pixels(png)
        canvas = shot[int(rect["y"]):int(rect["y"] + rect["h"]), int(rect["x"]):int(rect["x"] + rect["w"])]
        assert canvas.std() > 5  # not one flat colour
        blue = box_pixels(canvas)
        assert blue > 100, f"only {blue} box-coloured pixels: is the scene drawn?"
    finally:
        page.close()


def box_pixels(region):
    r, g, b = region[..., 0], region[..., 1], region[..., 2]
    return int(((b - r > 60) & (b - g > 30)).sum())  # the box (0.1, 0.3, 0.9): the grey sky is never this blue


def test_report_shows_the_replay_beside_the_results(browser, site):
    page = load(browser, site / "trapezoid" / "index.html")
    try:
        page.evaluate("document.querySelector('iframe').scrollIntoView()")
        rect = page.evaluate("""(() => { const r = document.querySelector('iframe').getBoundingClientRect();
            return {x: r.left, y: r.top, w: r.width, h: r.height}; })()""")
        for _ in range(40):  # WebGL draws once the frame is in view
            png = page.screenshot(full_page=False)
            shot = pixels(png)
            frame = shot[max(0, int(rect["y"])):int(rect["y"] + rect["h"]), int(rect["x"]):int(rect["x"] + rect["w"])]
            if box_pixels(frame) > 100:
                break
            time.sleep(0.1)
        save("report_replay.png", png)
        assert box_pixels(frame) > 100
        assert_offline_and_clean(page)
    finally:
        page.close()


def test_batch_index_page(browser, site):
    page = load(browser, site / "index.html")
    try:
        assert_offline_and_clean(page)
        links = page.evaluate("Array.from(document.querySelectorAll('a')).map(a => a.getAttribute('href'))")
        assert "trapezoid/index.html" in links and "index.csv" in links
        text = page.evaluate("document.body.innerText")
        assert "broken.svg" in text and "not a readable SVG file" in text and "trapezoid.json" in text
        save("index.png", page.screenshot(full_page=True))
    finally:
        page.close()


#: The width of a designer's browser window the pages must fit (CSS pixels).
PAGE_WIDTH = 1400


@pytest.mark.parametrize("name", ["trapezoid/index.html", "pentagon_fig6/index.html", "beam/index.html",
                                  "index.html"])
def test_no_element_is_wider_than_the_page(browser, site, name):
    page = browser.new_page()
    try:
        page.set_viewport(PAGE_WIDTH, 1000)
        page.goto((site / name).resolve().as_uri())
        wide = page.overflowing()
        save(f"width_{PAGE_WIDTH}_{name.replace('/', '_').replace('.html', '')}.png", page.screenshot(full_page=True))
        assert wide["viewport"] == PAGE_WIDTH and wide["document"] <= PAGE_WIDTH, wide
        assert wide["elements"] == [], wide["elements"][:5]
    finally:
        page.close()
