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
    # Each value half way to its bar's edge; the tilt in the middle of its 8-12° band.
    assert search.bar_fractions(summary()) == pytest.approx([0.5] * 5 + [0.0] + [0.5] * 4)
    # A tilt of 5°, 3° below the band, is 1.5 bars' worth past its edge.
    assert search.bar_fractions(summary(pelvic_tilt_mean_deg={"mean": 5.0}))[5] == pytest.approx(2.5)


def test_score_weights_robust_trials_and_charges_missed_bars():
    survived = ["payload_10kg", "slope_up_2deg", "push_left_60Ns_at_10pct"]
    assert search.score(survived, [0.5] * 10, robust_weight=2.0) == pytest.approx(5.0)
    # The sagittal moment 10 % over its bar costs 5 · 0.1.
    assert search.score(survived, [1.1] + [0.5] * 9, robust_weight=2.0) == pytest.approx(4.5)


def test_mutate_is_seeded_and_starts_a_zero_gain_small():
    import numpy as np

    defaults = {key: 1.0 for key in search.KEYS}
    a = search.mutate({}, np.random.default_rng(7), defaults)
    assert a == search.mutate({}, np.random.default_rng(7), defaults)
    assert 1 <= len(a) <= 3 and set(a) <= set(search.KEYS)
    assert all(np.exp(-2) < v < np.exp(2) for v in a.values())  # 5.7 SD of the step
    zeros = search.mutate({key: 0.0 for key in search.KEYS}, np.random.default_rng(7), defaults)
    moved = {k: v for k, v in zeros.items() if v != 0.0}
    assert set(moved) == set(a) and all(0 < v < 0.05 * np.exp(2) or k == "pitch_p_limit" for k, v in moved.items())


def test_a_candidate_that_falls_never_becomes_the_best():
    walks, falls = {"score": -3.0}, {"score": None}
    assert search.better_or_equal(walks, falls) and not search.better_or_equal(falls, walks)
    assert search.better_or_equal({"score": -3.0}, walks) and not search.better_or_equal({"score": -4.0}, walks)


def test_one_step_of_the_search(tmp_path):
    out = tmp_path / "search.jsonl"
    run = subprocess.run([sys.executable, str(SCRIPT), "--iterations", "1", "--trials", "slope_up_2deg",
                          "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    start, candidate = [json.loads(line) for line in out.read_text().splitlines()]
    # The shipped gains meet every walking bar and walk 2° uphill (docs/shipped_controllers.md).
    assert start["survived"] == ["slope_up_2deg"] and start["crashed"] == [] and max(start["bars"]) <= 1.0
    assert start["score"] == pytest.approx(2.0)
    assert 1 <= len(candidate["params"]) <= 3


@pytest.mark.parametrize("args, needle", [
    (["--trials", "nope"], "no trial 'nope'"),
    (["--trials", ""], "no trial ''"),
    (["--trials", "slope_up_2deg,slope_up_2deg"], "a trial named twice"),
    (["--robust-weight", "-1"], "--robust-weight must be >= 0"),
    (["--workers", "0"], "--workers must be >= 1"),
    (["--start", "MISSING"], "MISSING"),
    (["--start", "BAD"], "BAD: not JSON"),
    (["--start", "TYPO"], "controller.params"),
])
def test_bad_arguments_are_one_line_errors(tmp_path, args, needle):
    (tmp_path / "BAD").write_text("{not json")
    (tmp_path / "TYPO").write_text('{"pitch_kpp": 1.0}')
    args = [str(tmp_path / a) if a in ("MISSING", "BAD", "TYPO") else a for a in args]
    run = subprocess.run([sys.executable, str(SCRIPT), *args, "--out", str(tmp_path / "s.jsonl")],
                         capture_output=True, text=True)
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and needle in run.stderr, run.stderr
    assert not (tmp_path / "s.jsonl").exists()
