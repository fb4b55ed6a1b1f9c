import json
import os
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


BAD_YAML = {
    "unknown key": ("durration: 3\n", "durration"),
    "wrong type": ("duration: soon\n", "soon"),
    "negative stiffness": ("actuation:\n  dofs:\n    knee: {flexor_c: -1.0}\n", "stiffness constant"),
    "unknown joint": ("initial_state:\n  joint_angles: {right_elbow: 0.1}\n", "right_elbow"),
    "unknown actuated joint": ("actuation:\n  dofs:\n    elbow: {flexor_c: 1.0}\n", "elbow"),
    "unknown log output": ("log:\n  outputs: [hat_wrench, foot_forces, torque]\n", "torque"),
    "log without what the metrics read": ("log:\n  outputs: [activation, hat_wrench]\n", "foot_forces"),
}


@pytest.mark.parametrize("case", sorted(BAD_YAML))
def test_bad_config_is_one_clear_line(tmp_path, case):
    text, needle = BAD_YAML[case]
    config = tmp_path / "bad.yaml"
    config.write_text(text)
    result = run_cli("walk", "--config", str(config), "--out", str(tmp_path / "o"), "--quiet")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len([line for line in lines if line.startswith("biped-drake: error:")]) == 1, result.stderr
    assert needle in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--config", "/nonexistent/scenario.yaml"], "not found"),
        (["--duration", "0"], "duration must be positive"),
        (["--duration", "-2"], "duration must be positive"),
    ],
)
def test_bad_arguments(tmp_path, args, needle):
    result = run_cli("walk", *args, "--out", str(tmp_path / "o"), "--quiet")
    assert result.returncode == 2 and needle in result.stderr and "Traceback" not in result.stderr


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_unwritable_output_folder(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    result = run_cli("walk", "--duration", "0.1", "--out", str(locked / "o"), "--quiet")
    assert result.returncode == 2 and "output folder" in result.stderr


def test_output_path_that_is_a_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("keep me")
    result = run_cli("walk", "--duration", "0.1", "--out", str(blocker / "o"), "--quiet")
    assert result.returncode == 2 and "output folder" in result.stderr and "Traceback" not in result.stderr
    assert blocker.read_text() == "keep me"
