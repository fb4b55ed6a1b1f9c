"""The shipped default walks: a short version of the 100 s check (scripts/check_walk.py)."""

import dataclasses

import pytest

from biped_drake import outputs, run


@pytest.fixture(scope="module")
def walk(scenario, tmp_path_factory):
    result = run.simulate(dataclasses.replace(scenario, duration=10.0))
    out = tmp_path_factory.mktemp("walk")
    outputs.save_walk(result, out)
    return result, out


def test_default_walks_without_flight(walk):
    result, _ = walk
    m = result.metrics
    assert not m["fell"]
    g = m["gait"]
    s = g["summary"]
    assert g["strides"] + g["skipped_cycles"] >= 4
    assert s["flight_fraction_after_3s"] == 0.0
    assert s["lowest_non_foot_point_m"] > -0.005  # only the feet touch the ground
    assert s["leg_overlap_m"] == 0.0  # nor does one leg pass through the other
    assert s["stance_foot_turn_deg"] < 10.0  # nor a foot spin on the ground
    assert s["cycle_time_s"]["mean"] == pytest.approx(1.85, abs=0.05)
    assert s["hat_force_x_mean_N"] <= 0.0  # the HAT brakes, never propels
    assert s["forward_progress_m"] > 2.5


def test_figures_written(walk):
    _, out = walk
    for name in ("joint_angles.png", "hat_control.png"):
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
