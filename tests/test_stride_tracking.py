"""scripts/stride_tracking.py --suite: the stride controller's recovery bar over a suite's pushes."""

import json
import subprocess
import sys
from pathlib import Path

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
    # 20 N·s backward in the third cycle: the stride controller's walk is back on its
    # 1.20 m target within a cycle (README, "The stride controller").
    run, out = run_suite(tmp_path, [
        "{name: nominal}",
        "{name: back, disturbances: [!Push {body: pelvis, force: [-200, 0, 0], duration: 0.1, start_time: 4.0}]}",
    ], "--duration", "9", "--workers", "1")
    assert run.returncode == 0, run.stdout + run.stderr
    report = json.loads((out / "recovery.json").read_text())
    assert report["duration_s"] == 9.0
    (trial,) = report["trials"]  # the nominal trial pushes nothing
    assert trial["trial"] == "back" and not trial["fell"]
    assert trial["push_start_s"] == 4.0
    assert trial["push_cycle_error"] > 0.0
    assert 1 <= trial["recovered_cycles"] <= 2
    assert "PASS  1 of 1 pushes survived, 1 back within ±3 %" in run.stdout


def test_suite_without_pushes_is_a_one_line_error(tmp_path):
    run, out = run_suite(tmp_path, ["{name: nominal}"])
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "has no push trial" in run.stderr and "Traceback" not in run.stderr
    assert not out.exists()
