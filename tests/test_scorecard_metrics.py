"""The scorecard's HAT hand work (biped_drake/hand_work.py): the hand's power by hand, its
work replayed from a walk."""

import dataclasses

import numpy as np
import pytest

from biped_drake import hand_work, run, scorecard_metrics
from biped_drake.config import load_scenario
from biped_drake.disturbances.payload import Payload
from biped_drake.hat_control import hat_power

ZERO_GAINS = dict(rotation_kp=0.0, rotation_kd=0.0, lateral_kp=0.0, lateral_kd=0.0, forward_kv=0.0)


def test_hat_power_by_hand():
    # A pure moment on a spinning HAT: 2 N·m about z at 3 rad/s about z, the point at rest.
    assert hat_power([0, 0, 2, 0, 0, 0], [0, 0, 3], [0, 0, 0]) == pytest.approx(6.0)
    # A moment across the spin does no work.
    assert hat_power([2, 0, 0, 0, 0, 0], [0, 0, 3], [0, 0, 0]) == pytest.approx(0.0)
    # A force on a moving point: 10 N forward at 0.5 m/s forward and 1 m/s up.
    assert hat_power([0, 0, 0, 10, 0, 0], [0, 0, 0], [0.5, 0, 1.0]) == pytest.approx(5.0)
    # A braking force: 10 N backward on a point moving forward at 1 m/s.
    assert hat_power([0, 0, 0, -10, 0, 0], [0, 0, 0], [1.0, 0, 0]) == pytest.approx(-10.0)
    # No wrench, no power, however the body moves.
    assert hat_power(np.zeros(6), [1, 2, 3], [4, 5, 6]) == 0.0
    # Per sample: both parts add.
    wrench = np.array([[0, 0, 2, 10, 0, 0], [0, 0, 0, -10, 0, 0]], float)
    np.testing.assert_allclose(hat_power(wrench, [[0, 0, 3], [0, 0, 0]], [[0.5, 0, 0], [1, 0, 0]]), [11.0, -10.0])


def test_time_integral_by_hand():
    t = np.array([0.0, 1.0, 3.0])
    assert hand_work.time_integral(t, [6.0, 6.0, 6.0]) == pytest.approx(18.0)
    # Trapezoids: (4 + 4) / 2 · 1 + (4 - 4) / 2 · 2.
    assert hand_work.time_integral(t, [4.0, 4.0, -4.0]) == pytest.approx(4.0)
    assert hand_work.time_integral(t, np.zeros(3)) == 0.0


def test_hat_kinematics_of_a_rigid_body(plant):
    """The body standing rigid: translating, every point moves alike; turning about the
    pelvis's origin, the point at the centre of mass moves at ω × (p_Cm - p_pelvis)."""
    context = plant.CreateDefaultContext()
    q = plant.GetPositions(context)
    p_WCm = plant.CalcCenterOfMassPositionInWorld(context)
    p_WPo = plant.GetBodyByName("pelvis").EvalPoseInWorld(context).translation()
    v = np.zeros((2, plant.num_velocities()))
    v[0, 3:6] = [1.3, 0.0, 0.2]  # the pelvis translates
    v[1, :3] = [0.0, 0.5, 1.0]  # the pelvis turns about its origin
    log = {"q": np.tile(q, (2, 1)), "v": v, "position_names": np.array(plant.GetPositionNames(False))}
    w_WH, v_WQ = hand_work.hand_kinematics(log)
    np.testing.assert_allclose(w_WH, [[0, 0, 0], [0, 0.5, 1.0]], atol=1e-12)
    np.testing.assert_allclose(v_WQ, [[1.3, 0, 0.2], np.cross([0, 0.5, 1.0], p_WCm - p_WPo)], atol=1e-12)


@pytest.fixture(scope="module")
def walks():
    """A 3 s walk with the shipped HAT gains and one with every HAT gain 0."""
    scenario = dataclasses.replace(load_scenario(), duration=3.0)
    unheld = dataclasses.replace(scenario, hat_controller=dataclasses.replace(scenario.hat_controller, **ZERO_GAINS))
    return {name: (s, run.simulate(s)) for name, s in (("shipped", scenario), ("unheld", unheld))}


def test_the_hand_works_with_its_gains_and_not_without(walks):
    scenario, result = walks["shipped"]
    trial = scorecard_metrics.TrialRun(result.metrics, result.log, scenario)
    work = trial.hat_work_J
    assert work > 0
    row = scorecard_metrics.row(trial)
    assert row["hat_work_J"] == work
    assert row["hat_work_J_per_m"] == pytest.approx(work / result.metrics["gait"]["summary"]["forward_progress_m"])
    # Without the scenario, the bare body's mass says nothing is carried: the same work.
    assert scorecard_metrics.TrialRun(result.metrics, result.log).hat_work_J == work

    scenario, result = walks["unheld"]
    assert not np.any(result.log["hat_wrench"])
    row = scorecard_metrics.row(scorecard_metrics.TrialRun(result.metrics, result.log, scenario))
    assert row["hat_work_J"] == 0.0


def test_hat_work_needs_the_wrench_and_the_load(walks):
    scenario, result = walks["shipped"]
    lean = {k: v for k, v in result.log.items() if k != "hat_wrench"}
    row = scorecard_metrics.row(scorecard_metrics.TrialRun(result.metrics, lean, scenario))
    assert row["hat_work_J"] is None and row["hat_work_J_per_m"] is None
    # A carried load moves the centre of mass, where the hand pushes: without the scenario to
    # place it, no work; with it, the work at the loaded body's centre of mass.
    heavier = dict(result.metrics, total_mass_kg=result.metrics["total_mass_kg"] + 20.0)
    assert scorecard_metrics.TrialRun(heavier, result.log).hat_work_J is None
    loaded = dataclasses.replace(scenario, disturbances=[Payload(body="hat", mass=20.0, offset=[-0.15, 0.0, 0.1])])
    work = scorecard_metrics.TrialRun(heavier, result.log, loaded).hat_work_J
    assert work > 0 and work != scorecard_metrics.TrialRun(result.metrics, result.log, scenario).hat_work_J


def test_hat_work_sits_beside_survival_on_the_page():
    names = scorecard_metrics.NAMES
    assert names.index("hat_work_J") == names.index("survived") + 1
    by_name = {m.name: m for m in scorecard_metrics.METRICS}
    assert by_name["hat_work_J"].on_page and by_name["hat_work_J"].unit == "J"
    assert by_name["hat_work_J_per_m"].unit == "J/m"


def test_lateral_drift_is_the_pelvis_farthest_from_its_start_sideways(walks):
    """What `biped-drake check` bounds at 0.5 m, a column for a search to weigh: the pelvis's
    largest |y - y0| over the walk, worked out from the log."""
    scenario, result = walks["shipped"]
    y = result.log["q"][:, list(result.log["position_names"]).index("pelvis_y")]
    drift = scorecard_metrics.row(scorecard_metrics.TrialRun(result.metrics, result.log, scenario))["lateral_drift_m"]
    assert drift == pytest.approx(np.abs(y - y[0]).max()) and drift > 0
    assert {m.name: m.unit for m in scorecard_metrics.METRICS}["lateral_drift_m"] == "m"


def test_step_width_is_the_feet_apart_sideways_at_their_strikes():
    """The mean over the walk's strikes after the transient of the striking ankle's distance
    from the line through the other ankle at its strikes before and after, worked out from
    the log; a straight walk along x reads nearly the ankles' y apart at each strike (the
    ellipsoid feet roll, and an ankle moves a little in its stance)."""
    from biped_drake import gait_cycles, model

    scenario = dataclasses.replace(load_scenario(), duration=8.0)  # 4 cycles: 2 past the transient
    result = run.simulate(scenario)
    row = scorecard_metrics.row(scorecard_metrics.TrialRun(result.metrics, result.log, scenario))
    _, origins = model.replay_points(result.log["q"])
    xy = {side: origins[f"{side}_foot"][:, :2] for side in ("right", "left")}
    strikes = {side: gait_cycles.contact_events(result.log["t"], result.log[f"{side}_foot_force"][:, 2])[0]
               for side in ("right", "left")}
    widths = []
    for side, other, sign in (("right", "left", -1), ("left", "right", 1)):
        for i in strikes[side][2:]:
            before, after = strikes[other][strikes[other] < i], strikes[other][strikes[other] > i]
            if len(before) and len(after):
                a, b = xy[other][before[-1]], xy[other][after[0]]
                (ux, uy), (px, py) = b - a, xy[side][i] - a
                widths.append(sign * (ux * py - uy * px) / np.hypot(ux, uy))
    assert len(widths) >= 3 and row["step_width_m"] == pytest.approx(np.mean(widths))
    apart = origins["left_foot"][:, 1] - origins["right_foot"][:, 1]
    at_strikes = np.concatenate([strikes["right"][2:], strikes["left"][2:]])
    assert row["step_width_m"] == pytest.approx(apart[at_strikes].mean(), abs=0.02)
    assert {m.name: m.unit for m in scorecard_metrics.METRICS}["step_width_m"] == "m"
