"""trajectories/recording.py: the offline meshcat page of a simulation.

The page must be one self-contained file (no server, no network), show every gripper and name
the running phase; Meshcat must listen on localhost only while it is used and not at all after.
In a headless Chromium (tests/browser.py, when installed) the page loads from file:// without
errors or outside requests, draws the part, and its banner follows the animation clock.
"""
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.recording import start_meshcat
from squeezeroll.trajectories.run_plan import simulate_plan

sys.path.insert(0, str(Path(__file__).parent))
from browser import Browser, find_chromium  # noqa: E402

PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))
MESHCAT_PORTS = range(7000, 7100)
ARTIFACTS = Path(__file__).parent / "artifacts"


def listening(ports=MESHCAT_PORTS):
    """{port: local address} of this process's listening TCP sockets on ``ports`` (from /proc)."""
    import os
    inodes = set()
    for fd in os.listdir("/proc/self/fd"):
        try:
            link = os.readlink(f"/proc/self/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            inodes.add(link[8:-1])
    out = {}
    for table in ("/proc/self/net/tcp", "/proc/self/net/tcp6"):
        try:
            lines = open(table).read().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            addr, port = f[1].split(":")
            if f[3] == "0A" and f[9] in inodes and int(port, 16) in ports:  # 0A: LISTEN
                out[int(port, 16)] = addr
    return out


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    part = load_part(PARTS / "trapezoid.json")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="edges", mech=mech)
    path = tmp_path_factory.mktemp("meshcat") / "sim.html"
    sim = simulate_plan(plan, mech, starts="2", workers=2, meshcat_html=path)
    return sim, path


def test_meshcat_listens_on_localhost_only_and_stops():
    before = listening()
    meshcat = start_meshcat()
    port = meshcat.port()
    ours = listening()
    assert port in ours and ours[port] in ("0100007F", "00000000000000000000000001000000")  # 127.0.0.1 / ::1
    del meshcat
    assert port not in listening() and set(listening()) <= set(before)


def test_page_is_one_self_contained_file_with_the_phases(page):
    sim, path = page
    html = path.read_text()
    assert sim.html == str(path) and len(html) > 100_000
    import re
    external = re.findall(r"<(?:script|img|iframe)[^>]*\ssrc=[\"']?https?:|<link[^>]*\shref=[\"']?https?:", html)
    assert not external, external
    assert "squeezeroll-banner" in html and "gripper" in html.lower()
    for ph in sim.trajectory.phases:
        assert ph.label.replace("'", "&#x27;") in html or ph.label in html
    assert "start 1: theta0" in html and "start 2: theta0" in html
    assert not listening()  # recording left no server behind


@pytest.mark.skipif(find_chromium() is None, reason="chromium is not installed (CI: apt-get install -y chromium)")
@pytest.mark.slow  # headless Chromium: CI runs it
def test_page_plays_offline_in_a_browser_and_names_the_phase(page):
    sim, path = page
    with Browser(window=(1200, 900)) as browser:
        tab = browser.new_page()
        try:
            tab.goto(path.resolve().as_uri())
            assert tab.errors == [], tab.errors
            outside = [u for u in tab.requests if not u.startswith(("file://", "data:", "blob:"))]
            assert not outside, outside
            roll = next(ph for ph in sim.trajectory.phases if ph.kind == "roll")
            t = 0.5 * (roll.t0 + roll.t1)
            tab.evaluate(f"viewer.animator.pause(); viewer.animator.seek({t}); true")
            import time
            text = ""
            for _ in range(40):
                text = tab.evaluate("document.getElementById('squeezeroll-phase').textContent")
                if "roll" in text:
                    break
                time.sleep(0.05)
            assert f"phase {roll.index + 1}/" in text and "roll" in text, text
            png = tab.screenshot(full_page=False)
            ARTIFACTS.mkdir(exist_ok=True)
            (ARTIFACTS / "meshcat_simulation.png").write_bytes(png)
            from io import BytesIO

            from PIL import Image
            shot = np.asarray(Image.open(BytesIO(png)).convert("RGB")).astype(float)
            r, g, b = shot[..., 0], shot[..., 1], shot[..., 2]
            part_pixels = int(((b - r > 60) & (b - g > 20)).sum())  # the part (0.35, 0.55, 0.85) is bluer than all else
            assert part_pixels > 50, part_pixels
        finally:
            tab.close()
