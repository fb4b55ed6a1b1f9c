import dataclasses

import numpy as np
import pytest
from pydrake.systems.framework import LeafSystem

from biped_drake import model, run
from biped_drake.config import LOG_OUTPUTS, LOG_OUTPUTS_NEEDED
from biped_drake.diagram import LOGGED_OUTPUTS, actuated_joints


@pytest.fixture(scope="module")
def short(scenario):
    return dataclasses.replace(scenario, duration=1.0)


@pytest.fixture(scope="module")
def result(short):
    return run.simulate(short)


def test_log_is_finite_with_expected_shapes(result, short):
    log = result.log
    n = int(round(short.duration * short.log.sample_rate)) + 1  # samples at 0, 1/rate, ..., duration
    assert log["t"].shape == (n,)
    assert log["q"].shape == (n, 20) and log["v"].shape == (n, 19)
    n_act = len(actuated_joints(short))
    assert log["activation"].shape == (n, 2 * n_act)
    for key in ("passive_moment", "actuator_moment"):
        assert log[key].shape == (n, 19)
    assert log["hat_wrench"].shape == (n, 6)
    assert log["right_foot_force"].shape == (n, 3)
    for key, value in log.items():
        if value.dtype.kind == "f":
            assert np.all(np.isfinite(value)), key
    assert list(log["position_names"][7:]) == [f"{j}_q" for j in model.JOINT_NAMES]
    assert np.all(log["hat_wrench"][:, 5] == 0)  # no vertical force
    assert not result.metrics["fell"]


def test_lean_log_keeps_the_state_and_what_the_metrics_read(result, short):
    lean = dataclasses.replace(short, log=dataclasses.replace(short.log, outputs=list(LOG_OUTPUTS_NEEDED)))
    lean_result = run.simulate(lean)
    assert set(LOGGED_OUTPUTS) == set(LOG_OUTPUTS)
    for key in ("activation", "passive_moment", "actuator_moment"):
        assert key not in lean_result.log
    for key in ("q", "v", "hat_wrench", "right_foot_force", "left_foot_force"):
        np.testing.assert_array_equal(lean_result.log[key], result.log[key])
    assert lean_result.metrics["gait"]["summary"] == result.metrics["gait"]["summary"]


def test_same_scenario_same_log(result, short):
    again = run.simulate(short)
    for key in result.log:
        np.testing.assert_array_equal(again.log[key], result.log[key])


class HoldStill(LeafSystem):
    """A tiny feedback controller: co-contraction that rises with the knee angle."""

    def __init__(self, n, knee_q):
        super().__init__()
        self._n, self._knee_q = n, knee_q
        self._state = self.DeclareVectorInputPort("state", 39)
        self.DeclareVectorOutputPort("activation", 2 * n, self._calc)

    def _calc(self, context, output):
        level = 50.0 + 10.0 * abs(self._state.Eval(context)[self._knee_q])
        output.SetFromVector(np.full(2 * self._n, level))


def test_user_controller_takes_the_schedules_place(short):
    n = len(actuated_joints(short))
    result = run.simulate(short, controller=HoldStill(n, 13))
    assert np.all(result.log["activation"] >= 50.0)
    assert np.ptp(result.log["activation"][:, 0]) > 0  # it reacted to the state


@pytest.mark.parametrize("compliant_side", ["segments", "ground"])
def test_hydroelastic_feet_carry_the_weight(scenario, compliant_side):
    from biped_drake.config import load_scenario

    s = load_scenario()
    s.duration = 0.3
    s.plant.contact_model = "hydroelastic_with_fallback"
    s.contact.hydroelastic_compliant_side = compliant_side
    log = run.simulate(s).log
    weight = 75.0 * 9.81
    total_z = log["right_foot_force"][-20:, 2] + log["left_foot_force"][-20:, 2]
    assert np.all(total_z > 0.3 * weight) and np.all(np.isfinite(log["q"]))
