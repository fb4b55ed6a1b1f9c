"""The hand-free walker at a speed (scripts/hand_free/speeds.yaml) as docs/hand_free.md
describes it, and scripts/hand_scale_table.py's speeds and shipped hand."""

import dataclasses
import importlib.util
from pathlib import Path

import pytest

from biped_drake.config import ConfigError, dump_scenario, load_scenario, with_field
from biped_drake.controllers import simbicon

ROOT = Path(__file__).resolve().parents[1]
SPEEDS = ROOT / "scripts" / "hand_free" / "speeds.yaml"
spec = importlib.util.spec_from_file_location("hand_scale_table", ROOT / "scripts" / "hand_scale_table.py")
table = importlib.util.module_from_spec(spec)
spec.loader.exec_module(table)


def test_the_speeds_walker_has_no_hand_and_four_gaits():
    scenario = load_scenario(SPEEDS)
    assert all(getattr(scenario.hat_controller, gain) == 0.0 for gain in table.HAT_GAINS)
    p = simbicon.load_params(scenario.controller.params)
    assert p.speed_target == 1.3
    assert [g.speed for g in p.gaits] == [0.5, 0.7, 0.8, 1.3]
    assert p.stance_hip_yaw == "vertical"
    assert p.line_gain > 0  # it holds its line


def test_its_08_gait_is_the_hand_free_walkers_with_cv_03():
    """As the scenario's header says: at 0.8 m/s every param is simbicon.yaml's but cv 0.3,
    the loop's gain 0.3, what sets the loop and the line's gain, and the stance hip's hold
    (vertical, where simbicon.yaml's is leg)."""
    shipped = simbicon.load_params(load_scenario(ROOT / "scripts" / "hand_free" / "simbicon.yaml").controller.params)
    at = simbicon.gait_at(simbicon.load_params(load_scenario(SPEEDS).controller.params), 0.8)
    assert at.cv == 0.3 and at.speed_ki == 0.3
    assert (at.stance_hip_yaw, shipped.stance_hip_yaw) == ("vertical", "leg")
    loop = {"cv", "speed_ki", "speed_target", "speed_ramp", "gaits", "line_gain", "stance_hip_yaw"}
    for field in dataclasses.fields(at):
        if field.name not in loop:
            assert getattr(at, field.name) == pytest.approx(getattr(shipped, field.name)), field.name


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


def test_the_table_puts_the_shipped_hand_on_a_scenario_with_none(tmp_path):
    """`--hand shipped` on the hand-free scenario: half the shipped gains do work on the
    HAT within 0.3 s; scale 0 does none."""
    import csv
    import subprocess
    import sys

    out = tmp_path / "table"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "hand_scale_table.py"), "--config", str(SPEEDS),
                        "--controllers", "simbicon", "--hand", "shipped", "--hand-pitch", "walker", "--scales", "0",
                        "0.5", "--speeds", "0.7",
                        "--duration", "0.3", "--workers", "1", "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    rows = {float(row["hat_scale"]): row for row in csv.DictReader((out / "table.csv").open())}
    assert float(rows[0.0]["hat_work_J"]) == 0.0 < float(rows[0.5]["hat_work_J"])
    assert {row["speed_target_m_per_s"] for row in rows.values()} == {"0.7"}
    lean = simbicon.gait_at(simbicon.load_params(load_scenario(SPEEDS).controller.params), 0.7).torso_lean
    assert {float(row["hat_pitch_reference_rad"]) for row in rows.values()} == {lean}


def test_the_hands_pitch_at_the_walkers_lean():
    """`--hand-pitch walker`: the hand's pitch reference is the gait's torso_lean at the
    speed (interpolated between gaits, held beyond), its roll and yaw the scenario's."""
    base = load_scenario(SPEEDS)
    gaits = {g.speed: g.params["torso_lean"] for g in simbicon.load_params(base.controller.params).gaits}
    assert table.at_walkers_lean(base, 0.5).hat_controller.reference_rpy == [0.0, gaits[0.5], 0.0]
    middle = table.at_walkers_lean(base, 0.75).hat_controller.reference_rpy[1]
    assert middle == pytest.approx(0.5 * (gaits[0.7] + gaits[0.8]))
    assert table.at_walkers_lean(base, 2.0).hat_controller.reference_rpy[1] == gaits[1.3]
    at_07 = with_field(base, "controller.params.speed_target", 0.7)
    assert table.at_walkers_lean(at_07, None).hat_controller.reference_rpy[1] == gaits[0.7]  # its speed_target
    rolled = with_field(base, "hat_controller.reference_rpy", [0.1, 0.0, -0.2])
    assert table.at_walkers_lean(rolled, 0.8).hat_controller.reference_rpy == [0.1, gaits[0.8], -0.2]
    with pytest.raises(ConfigError, match="simbicon controller's torso_lean; the controller is none"):
        table.at_walkers_lean(load_scenario(), 0.9)


SEARCHES = ROOT / "scripts" / "hand_free" / "speed_search"


@pytest.mark.parametrize("start, space, objective, suite", [  # 4 s each: load_space checks every start
    ("start_0.5_stage2", "space_0.5", "objective_0.5_stage2", "suite"),
    ("start_0.5_vertical", "space_0.5_vertical", "objective_0.5_vertical", "suite"),
    ("start_0.7", "space_0.7", "objective_0.7", "suite"),
    ("start_1.3_robust", "space_1.3_robust", "objective_1.3_robust", "suite_1.3_robust"),
    ("../slow_search/start", "../slow_search/space", "objective_0.5_vertical", "../slow_search/suite"),
    ("../slow_search/start_noise", "../slow_search/space_noise", "../slow_search/objective_noise",
     "../slow_search/suite_noise"),
])
def test_each_speed_search_loads(start, space, objective, suite):
    """The inputs of the searches in speed_search/ (docs/hand_free.md's table says what
    each is) still load as `optimize` reads them, each start inside its space."""
    from biped_drake import evaluate, objective as objectives, search_space

    scenario = load_scenario(SEARCHES / f"{start}.yaml")
    assert scenario.controller.factory == "simbicon" and scenario.controller.params["speed_target"] in (0.5, 0.7, 1.3)
    assert search_space.load_space(SEARCHES / f"{space}.yaml", scenario).parameters
    assert objectives.load_objective(SEARCHES / f"{objective}.yaml").terms
    assert evaluate.load_suite(SEARCHES / f"{suite}.yaml").trials


SLOW = ROOT / "scripts" / "hand_free" / "slow_search"


def _searched(space_file, start):
    from biped_drake import search_space

    return {d.path.rsplit(".", 1)[1]: (d.lower, d.upper) for d in search_space.load_space(space_file, start).parameters}


def test_the_slow_searchs_first_start_is_the_05_gait_with_a_stiffer_twist_hold_and_longer_steps():
    """As its header says: speed_search's 0.5 m/s start but for the hold's gains and the shortest step."""
    ours, theirs = load_scenario(SLOW / "start.yaml"), load_scenario(SEARCHES / "start_0.5_vertical.yaml")
    moved = theirs
    for name, value in (("hip_rotation_kp", 600.0), ("hip_rotation_kd", 40.0), ("step_time_min", 0.6)):
        assert theirs.controller.params[name] != value
        moved = with_field(moved, f"controller.params.{name}", value)
    assert dump_scenario(ours) == dump_scenario(moved)


def test_the_second_stage_starts_from_the_first_with_sensor_noise():
    """The second stage's start differs from the first's only in the first stage's searched
    params (its best's) and the sensor noise, on a seed the walks are not judged on."""
    first, second = load_scenario(SLOW / "start.yaml"), load_scenario(SLOW / "start_noise.yaml")
    searched = _searched(SLOW / "space.yaml", first)
    moved = dataclasses.replace(first, controller=dataclasses.replace(
        first.controller, sensor_noise=second.controller.sensor_noise))
    for name in searched:
        moved = with_field(moved, f"controller.params.{name}", second.controller.params[name])
    assert dump_scenario(second) == dump_scenario(moved)
    assert all(lo <= second.controller.params[k] <= hi for k, (lo, hi) in searched.items())
    assert (second.controller.sensor_noise.position, second.controller.sensor_noise.velocity) == (0.002, 0.02)
    assert second.controller.sensor_noise.seed not in range(1, 6)  # scripts/noise_seeds.py's seeds
    noise_space = _searched(SLOW / "space_noise.yaml", second)
    assert noise_space.pop("line_gain") == (0.0, 0.3) and noise_space == searched


def test_speeds_slow_is_speeds_with_the_slow_gait_at_05_and_speeds_05_gait_at_06():
    """speeds_slow.yaml: speeds.yaml but for its gaits, the first the second stage's start
    but for its searched params, then speeds.yaml's 0.5 m/s gait at 0.6 and its other gaits."""
    slow, speeds = load_scenario(ROOT / "scripts" / "hand_free" / "speeds_slow.yaml"), load_scenario(SPEEDS)
    gaits, theirs = slow.controller.params["gaits"], speeds.controller.params["gaits"]
    assert [g["speed"] for g in gaits] == [0.5, 0.6, 0.7, 0.8, 1.3]
    assert gaits[1]["params"] == theirs[0]["params"] and gaits[2:] == theirs[1:]
    assert {k: v for k, v in slow.controller.params.items() if k != "gaits"} == \
        {k: v for k, v in speeds.controller.params.items() if k != "gaits"}
    assert dump_scenario(dataclasses.replace(slow, controller=speeds.controller)) == dump_scenario(speeds)
    start = load_scenario(SLOW / "start_noise.yaml")
    searched = _searched(SLOW / "space_noise.yaml", start)
    for name, value in gaits[0]["params"].items():
        if name in searched:
            assert searched[name][0] <= value <= searched[name][1], name
        else:
            assert value == start.controller.params[name], name
    assert set(gaits[0]["params"]) == set(theirs[0]["params"]) | {"line_gain"}
    slow_gait, its_own = gaits[0]["params"], theirs[0]["params"]  # the header's figures
    assert (round(slow_gait["hip_rotation_kp"]), round(slow_gait["hip_rotation_kd"], 1),
            round(slow_gait["step_time_min"], 2)) == (549, 38.8, 0.59)
    assert (round(its_own["hip_rotation_kp"], 1), its_own["hip_rotation_kd"], round(its_own["step_time_min"], 2)) == \
        (98.8, 10.0, 0.38)


def test_speeds_soft_sideways_is_speeds_with_its_fast_gaits_sideways_gains_at_06():
    """speeds_soft_sideways.yaml: speeds.yaml but for the 0.8 and 1.3 m/s gaits' sideways
    placement gains, 0.6 times speeds.yaml's, the 0.8 m/s gait's step width, 0.015 rad
    outward, and a push's sideways velocity met with lateral_cv_push 0.3 (the band
    simbicon.yaml's); the 0.5 and 0.7 m/s gaits, every other param and the rest of the
    scenario are speeds.yaml's."""
    soft, speeds = load_scenario(ROOT / "scripts" / "hand_free" / "speeds_soft_sideways.yaml"), load_scenario(SPEEDS)
    gaits, theirs = soft.controller.params["gaits"], speeds.controller.params["gaits"]
    assert [g["speed"] for g in gaits] == [g["speed"] for g in theirs] == [0.5, 0.7, 0.8, 1.3]
    assert gaits[:2] == theirs[:2]
    softened = {"lateral_cd", "lateral_cv", "step_width"}
    for ours, its in zip(gaits[2:], theirs[2:]):
        for name in ("lateral_cd", "lateral_cv"):
            assert ours["params"][name] == pytest.approx(0.6 * its["params"][name], rel=1e-12), (ours["speed"], name)
        assert {k: v for k, v in ours["params"].items() if k not in softened} == \
            {k: v for k, v in its["params"].items() if k not in softened}
    assert [g["params"]["step_width"] for g in gaits[2:]] == [0.015, 0.0]
    assert [g["params"]["step_width"] for g in theirs[2:]] == [0.0, 0.0]
    off = simbicon.load_params(speeds.controller.params).lateral_cv_push
    assert (soft.controller.params["lateral_cv_push"], off) == (0.3, 0.0)
    with_its_gaits = dataclasses.replace(soft, controller=dataclasses.replace(
        soft.controller, params={**soft.controller.params, "lateral_cv_push": off, "gaits": theirs}))
    assert dump_scenario(with_its_gaits) == dump_scenario(speeds)


def test_speeds_quick_is_the_soft_walker_with_its_08_gait_at_05():
    """speeds_quick.yaml: speeds_soft_sideways.yaml with its 0.5 and 0.7 m/s gaits replaced by
    one at 0.5 m/s, its 0.8 m/s gait but for the sideways gains, 0.8 times speeds.yaml's 0.8
    m/s gait's, and its line's gain 0.3 rad/m, and its goal's ramp 0.12 m/s² for 0.1; the 0.8
    and 1.3 m/s gaits, every other param and the rest of the scenario are the soft walker's."""
    hand_free = ROOT / "scripts" / "hand_free"
    quick, soft = (load_scenario(hand_free / f"speeds_{w}.yaml") for w in ("quick", "soft_sideways"))
    gaits, theirs = quick.controller.params["gaits"], soft.controller.params["gaits"]
    assert [g["speed"] for g in gaits] == [0.5, 0.8, 1.3] and gaits[1:] == theirs[2:]
    speeds_08 = load_scenario(SPEEDS).controller.params["gaits"][2]
    assert speeds_08["speed"] == 0.8
    changed = {"lateral_cd", "lateral_cv", "line_gain"}
    for name in ("lateral_cd", "lateral_cv"):
        assert gaits[0]["params"][name] == pytest.approx(0.8 * speeds_08["params"][name], rel=1e-12), name
    assert gaits[0]["params"]["line_gain"] == 0.3
    assert {k: v for k, v in gaits[0]["params"].items() if k not in changed} == \
        {k: v for k, v in theirs[2]["params"].items() if k not in changed}
    assert (quick.controller.params["speed_ramp"], soft.controller.params["speed_ramp"]) == (0.12, 0.1)
    with_its_gaits = dataclasses.replace(quick, controller=dataclasses.replace(
        quick.controller, params={**quick.controller.params, "gaits": theirs, "speed_ramp": 0.1}))
    assert dump_scenario(with_its_gaits) == dump_scenario(soft)
