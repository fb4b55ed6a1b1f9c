"""scripts/balance_search.py: its score by hand, and one step of the search end to end."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "balance_search.py"
spec = importlib.util.spec_from_file_location("balance_search", SCRIPT)
search = importlib.util.module_from_spec(spec)
spec.loader.exec_module(search)


def summary(**changes):
    s = {"hat_effort_rms": {"moment_y": {"mean": 10.0}, "moment_x": {"mean": 5.0}},
         "hat_force_rms_percent_body_weight": {"x": 1.0, "y": 1.0}, "hat_force_x_mean_N": -2.5,
         "pelvic_tilt_excursion_deg": {"mean": 3.5}, "pelvic_tilt_mean_deg": {"mean": 10.0},
         "rms_to_normal_deg": {"hip": 3.0, "knee": 4.0, "ankle": 2.5}}
    s.update(changes)
    return s


def test_bar_fractions_by_hand():
    assert search.bar_fractions(summary()) == pytest.approx([0.5] * 9 + [1.0])
    # A tilt of 5°, 3° below the band, is 1.5 bars' worth.
    assert search.bar_fractions(summary(pelvic_tilt_mean_deg={"mean": 5.0}))[-1] == pytest.approx(2.5)


def test_score_weights_robust_trials_and_charges_missed_bars():
    survived = ["payload_10kg", "slope_up_2deg", "push_left_60Ns_at_10pct"]
    assert search.score(survived, [0.5] * 10, robust_weight=2.0) == pytest.approx(5.0)
    # The sagittal moment 10 % over its bar costs 5 · 0.1.
    assert search.score(survived, [1.1] + [0.5] * 9, robust_weight=2.0) == pytest.approx(4.5)


def test_one_step_of_the_search(tmp_path):
    out = tmp_path / "search.jsonl"
    run = subprocess.run([sys.executable, str(SCRIPT), "--iterations", "1", "--trials", "slope_up_2deg",
                          "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    start, candidate = [json.loads(line) for line in out.read_text().splitlines()]
    assert start["params"] == {} and start["survived"] == ["slope_up_2deg"] and max(start["bars"]) <= 1.0
    assert 1 <= len(candidate["params"]) <= 3 and set(candidate["params"]) <= set(search.KEYS)


def test_unknown_trial_is_a_one_line_error(tmp_path):
    run = subprocess.run([sys.executable, str(SCRIPT), "--trials", "nope", "--out", str(tmp_path / "s.jsonl")],
                         capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and "no trial 'nope'" in run.stderr
    assert not (tmp_path / "s.jsonl").exists()
