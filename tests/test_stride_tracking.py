"""scripts/stride_tracking.py --suite: the stride controller's recovery bar over a suite's pushes."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "stride_tracking.py"


def run_suite(tmp_path, trials, *args):
    suite = tmp_path / "suite.yaml"
    suite.write_text("duration: 8.0\ntrials:\n" + "".join(f"  - {t}\n" for t in trials))
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, str(SCRIPT), "--suite", str(suite), "--out", str(out), *args],
                         capture_output=True, text=True)
    return run, out


def test_suite_recovery_of_a_push(tmp_path):
    # 45 N·s backward in the third cycle puts that cycle's stride far off its 1.20 m
    # target; the stride controller's walk is back on it within five cycles (docs/shipped_controllers.md, "The
    # stride controller"). A push timed at a gait event after the run's end never acts.
    run, out = run_suite(tmp_path, [
        "{name: nominal}",
        "{name: back, disturbances: [!Push {body: pelvis, force: [-450, 0, 0], duration: 0.1, start_time: 4.0}]}",
        "{name: late, disturbances: [!Push {body: pelvis, force: [-450, 0, 0], duration: 0.1, cycle: 20}]}",
    ], "--duration", "12", "--workers", "1")
    assert run.returncode == 0, run.stdout + run.stderr
    report = json.loads((out / "recovery.json").read_text())
    assert report["duration_s"] == 12.0
    back, late = report["trials"]  # the nominal trial pushes nothing
    assert back["trial"] == "back" and back["pushed"] and not back["fell"]
    assert back["push_start_s"] == pytest.approx(4.0, abs=0.005)
    assert back["push_cycle_error"] > 0.03
    assert 1 <= back["recovered_cycles"] <= 5  # the bar; 3 measured
    assert late == {"trial": "late", "fell": False, "fall_time_s": None, "pushed": False}
    assert "PASS  1 of 1 pushes survived, 1 back within ±3 %" in run.stdout
    assert "late                             ended at 12.00 s before its push" in run.stdout


def test_suite_without_pushes_is_a_one_line_error(tmp_path):
    run, out = run_suite(tmp_path, ["{name: nominal}"])
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "has no trial with one push" in run.stderr and "Traceback" not in run.stderr
    assert not out.exists()
