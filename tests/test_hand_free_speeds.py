"""The hand-free walker at a speed (scripts/hand_free/speeds.yaml) as docs/hand_free.md
describes it, and scripts/hand_scale_table.py's speeds and shipped hand."""

import importlib.util
from pathlib import Path

import pytest

from biped_drake.config import load_scenario, with_field
from biped_drake.controllers import simbicon

ROOT = Path(__file__).resolve().parents[1]
SPEEDS = ROOT / "scripts" / "hand_free" / "speeds.yaml"
spec = importlib.util.spec_from_file_location("hand_scale_table", ROOT / "scripts" / "hand_scale_table.py")
table = importlib.util.module_from_spec(spec)
spec.loader.exec_module(table)


def test_the_speeds_walker_has_no_hand_and_three_gaits():
    scenario = load_scenario(SPEEDS)
    assert all(getattr(scenario.hat_controller, gain) == 0.0 for gain in table.HAT_GAINS)
    p = simbicon.load_params(scenario.controller.params)
    assert p.speed_target == 1.3
    assert [g.speed for g in p.gaits] == [0.5, 0.9, 1.3]


def test_its_09_gait_is_the_hand_free_walkers_with_cv_03():
    """As the scenario's header says: simbicon.yaml's searched params, cv 0.3, the loop's gain 0.3."""
    shipped = load_scenario(ROOT / "scripts" / "hand_free" / "simbicon.yaml").controller.params
    gait = simbicon.load_params(load_scenario(SPEEDS).controller.params).gaits[1].params
    assert gait.pop("cv") == 0.3 and gait.pop("speed_ki") == 0.3
    assert gait == {name: pytest.approx(shipped[name]) for name in gait}


def test_a_speed_sets_the_hands_damper_and_the_loops_target():
    base = load_scenario(SPEEDS)
    shipped = load_scenario().hat_controller
    walk = table.at_speed(table.scaled(base, 0.5, "simbicon", shipped), 0.7)
    assert walk.hat_controller.forward_v_ref == 0.7
    assert walk.controller.params["speed_target"] == 0.7
    assert walk.hat_controller.rotation_kp == 0.5 * shipped.rotation_kp
    assert walk.hat_controller.forward_kv == 0.5 * shipped.forward_kv
    assert table.at_speed(base, None) is base
    # A controller with no speed_target keeps the damper's speed alone.
    open_loop = table.at_speed(with_field(load_scenario(), "duration", 1.0), 0.9)
    assert open_loop.hat_controller.forward_v_ref == 0.9 and "speed_target" not in open_loop.controller.params
