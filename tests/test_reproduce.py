"""scripts/reproduce_paper.py --quick end to end, and its page in a real browser."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    subprocess.run([sys.executable, str(ROOT / "scripts" / "reproduce_paper.py"), "--quick", "--out", str(out)],
                   check=True, capture_output=True, text=True)
    return out


def test_report_has_figures_replay_and_table(report):
    page = (report / "index.html").read_text()
    assert page.count("data:image/png;base64,") == 4
    assert 'src="walk/replay.html"' in page and (report / "walk" / "replay.html").is_file()
    assert "54 in 100 s" in page and "Stride vs hip extensor" in page
    assert "http://" not in page and "https://" not in page  # nothing to fetch


def test_report_renders_in_headless_chromium(report):
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("chromium is not installed (.ci/run installs it)")
    dom = subprocess.run(
        [browser, "--headless", "--no-sandbox", "--disable-gpu", "--virtual-time-budget=10000", "--dump-dom",
         (report / "index.html").as_uri()],
        capture_output=True, text=True, timeout=120,
    ).stdout
    assert 'data-figures-loaded="4"' in dom


def test_results_hold_the_figures_the_pages_quote(report):
    """results.json has the same figures as docs/results/paper.json, the full run's copy
    that tests/test_docs.py checks the pages against."""
    import json

    def keys(tree, prefix=""):
        return {f"{prefix}{k}" for k, v in tree.items()} | {
            key for k, v in tree.items() if isinstance(v, dict) for key in keys(v, f"{prefix}{k}.")}

    quick = json.loads((report / "results.json").read_text())
    full = json.loads((ROOT / "docs" / "results" / "paper.json").read_text())
    assert keys(quick) == keys(full)
    assert quick["walk"]["simulated_s"] == 12.0 and len(quick["sweep"]["levels_N_m"]) == 2
    assert quick["checked"]["strides"] >= quick["walk"]["strides"]  # every cycle, none skipped
