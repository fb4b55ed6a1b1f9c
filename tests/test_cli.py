import json
import re
import subprocess
import sys

import numpy as np
import pytest

from biped_drake.cli import main


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "biped_drake.cli", *args], capture_output=True, text=True)


def test_walk_writes_all_four_files_and_config_reproduces(tmp_path):
    out = tmp_path / "run"
    assert main(["walk", "--duration", "0.5", "--out", str(out), "--quiet"]) == 0
    for name in ("log.npz", "metrics.json", "config.yaml", "replay.html"):
        assert (out / name).stat().st_size > 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["simulated_s"] == pytest.approx(0.5)
    for key in ("wall_s", "realtime_factor", "fell", "fall_time_s"):
        assert key in metrics
    html = (out / "replay.html").read_text()
    assert "<html" in html.lower()
    # Self-contained: no script, style sheet or image is fetched from anywhere.
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=[\"']?https?:", html)
    again = tmp_path / "again"
    assert main(["walk", "--config", str(out / "config.yaml"), "--out", str(again), "--quiet", "--no-replay"]) == 0
    a, b = np.load(out / "log.npz"), np.load(again / "log.npz")
    for key in a.files:
        np.testing.assert_array_equal(a[key], b[key])
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary left
