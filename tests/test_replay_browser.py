"""A 10 s walk's replay.html in headless Chromium: the walker stays in view as it plays.

The page plays its recording as it loads (Drake's recordings autoplay in Meshcat's
player), on a clock that Chromium's virtual time runs: a screenshot after a budget of T ms
shows about T ms of playback (loading adds up to 0.5 s). Headless Chromium draws few
animation frames under virtual time, but the screenshot's own frame brings the player up
to its clock. The body's pixels are the teal of the right leg (models/biped.sdf: 0.2 0.7
0.8), which faces the camera; the empty floor they are counted against is the same page
with the body hidden.
"""

import dataclasses
import shutil
import subprocess
import tempfile

import numpy as np
import pytest
from matplotlib.image import imread

from biped_drake import run
from biped_drake.config import load_scenario

BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(BROWSER is None, reason="chromium is not installed (.ci/run installs it)")

WIDTH, HEIGHT = 800, 600
# Nothing fetched, synced or updated in the background (each run gets a fresh profile).
FLAGS = (
    "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking "
    f"--disable-component-update --disable-sync --hide-scrollbars --window-size={WIDTH},{HEIGHT}"
).split()
# The right leg, side on from 4 m, covers 830 to 920 pixels of the 800x600 window.
MIN_BODY_PIXELS = 300
# Scripts put at the end of the page; they run before its scene arrives.
HIDE_BODY = """viewer.handle_command({type: "set_property", path: "/drake/visualizer/biped",
                                      property: "visible", value: false});"""
NO_ANIMATION = "viewer.set_animation = () => {};"


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    scenario = dataclasses.replace(load_scenario(), duration=10.0)
    result = run.simulate(scenario, replay=True)
    assert not result.metrics["fell"]
    path = tmp_path_factory.mktemp("replay") / "replay.html"
    path.write_text(result.replay_html)
    return path


def with_script(page, script, name):
    html = page.read_text()
    assert html.count("</body>") == 1
    path = page.with_name(name)
    path.write_text(html.replace("</body>", f"<script>{script}</script></body>"))
    return path


def screenshot(page, budget_ms):
    """The page after `budget_ms` of virtual time, as an (HEIGHT, WIDTH, 3) RGB array."""
    png = page.with_name(f"{page.stem}_{budget_ms}ms.png")
    with tempfile.TemporaryDirectory() as profile:
        flags = [f"--user-data-dir={profile}", f"--virtual-time-budget={budget_ms}", f"--screenshot={png}"]
        subprocess.run([BROWSER, *FLAGS, *flags, page.as_uri()], check=True, capture_output=True, timeout=120)
    return imread(png)[..., :3]


def body_mask(rgb):
    """Pixels of the teal leg, shaded or lit: far bluer and greener than red, and not far
    bluer than green (Meshcat's z axis runs from blue to a cyan the mask takes)."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (b - r > 0.2) & (g - r > 0.15) & (b - g < 0.25)


@pytest.fixture(scope="module")
def empty_floor_pixels(page):
    # At 1 s the axes, the grid's edge and the lit floor are all in view: everything the
    # mask could mistake for the body.
    return int(body_mask(screenshot(with_script(page, HIDE_BODY, "empty_floor.html"), 1000)).sum())


def assert_walker_in_view(rgb, empty_floor_pixels):
    mask = body_mask(rgb)
    assert mask.sum() - empty_floor_pixels >= MIN_BODY_PIXELS, f"{mask.sum()} body pixels"
    # Looked at, not glimpsed at the edge: the leg in the middle half of the window.
    assert WIDTH / 4 < np.nonzero(mask)[1].mean() < 3 * WIDTH / 4


def test_mask_finds_almost_nothing_on_the_empty_floor(empty_floor_pixels):
    assert empty_floor_pixels < MIN_BODY_PIXELS / 5  # the cyan end of the z axis, if in view


@pytest.mark.parametrize("budget_ms", [1000, 5000, 9000])
def test_replay_keeps_the_walker_in_view(page, empty_floor_pixels, budget_ms):
    assert_walker_in_view(screenshot(page, budget_ms), empty_floor_pixels)


def test_page_shows_the_walker_without_its_animation(page, empty_floor_pixels):
    static = with_script(page, NO_ANIMATION, "static.html")
    assert_walker_in_view(screenshot(static, 1000), empty_floor_pixels)
