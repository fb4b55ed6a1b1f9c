import dataclasses

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from biped_drake.config import HatControllerConfig
from biped_drake.hat_control import HatPdController, hat_wrench, rotation_vector

GAINS = HatControllerConfig(rotation_kp=1000, rotation_kd=100, lateral_kp=1000, lateral_kd=200, forward_kv=100,
                            forward_v_ref=0.3, reference_rpy=[0.0, 0.0, 0.0])
I3 = np.eye(3)


def wrench(rpy=(0, 0, 0), w=(0, 0, 0), p=(0, 0, 1), v=(0.3, 0, 0)):
    R = RollPitchYaw(rpy).ToRotationMatrix().matrix()
    w = hat_wrench(R_error=R, w_WH=np.array(w, float), p_WCm=np.array(p, float), v_WCm=np.array(v, float), y_ref=0.0,
                   gains=GAINS)
    return w[:3], w[3:]


def test_zero_at_reference():
    m, f = wrench()
    np.testing.assert_allclose(np.concatenate([m, f]), 0, atol=1e-12)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_tilt_gives_restoring_moment(axis):
    rpy = np.zeros(3)
    rpy[axis] = 0.1
    m, _ = wrench(rpy=rpy)
    expected = np.zeros(3)
    expected[axis] = -1000 * 0.1
    np.testing.assert_allclose(m, expected, atol=1e-9)


def test_angular_velocity_damped():
    m, _ = wrench(w=(0.0, 2.0, 0.0))
    np.testing.assert_allclose(m, [0, -200, 0])


def test_lateral_pd_and_forward_velocity_only():
    _, f = wrench(p=(5.0, 0.02, 0.3), v=(0.5, -0.1, 0.7))
    # x: -kv (0.5 - 0.3); y: -1000·0.02 - 200·(-0.1); z: none. x position has no effect.
    np.testing.assert_allclose(f, [-20.0, 0.0, 0.0])
    _, f = wrench(p=(0.0, -0.01, 1.0), v=(0.1, 0.0, 0.0))
    np.testing.assert_allclose(f, [20.0, 10.0, 0.0])


def test_rotation_vector():
    R = RollPitchYaw(0, 0, 0.5).ToRotationMatrix().matrix()
    np.testing.assert_allclose(rotation_vector(R), [0, 0, 0.5])
    np.testing.assert_allclose(rotation_vector(I3), 0)


def test_leaf_system_applies_at_centre_of_mass(plant):
    system = HatPdController(plant, GAINS, y_ref=0.0)
    context = system.CreateDefaultContext()
    pc = plant.CreateDefaultContext()
    plant.SetVelocities(pc, np.r_[0, 0, 0, 1.3, 0, 0, np.zeros(13)])  # pelvis forward at 1.3 m/s
    system.GetInputPort("state").FixValue(context, plant.GetPositionsAndVelocities(pc))
    w = system.GetOutputPort("wrench").Eval(context)
    np.testing.assert_allclose(w, [0, 0, 0, -100 * (1.3 - 0.3), 0, 0], atol=1e-9)
    (force,) = system.GetOutputPort("spatial_forces").Eval(context)
    assert force.body_index == plant.GetBodyByName("hat").index()
    p_WCm = plant.CalcCenterOfMassPositionInWorld(pc)
    X_WH = plant.GetBodyByName("hat").EvalPoseInWorld(pc)
    np.testing.assert_allclose(X_WH.multiply(force.p_BoBq_B), p_WCm, atol=1e-12)


def test_leaf_system_turns_toward_its_reference(plant):
    """An upright HAT with a reference pitched 0.2 rad forward is pushed to pitch forward."""
    system = HatPdController(plant, dataclasses.replace(GAINS, reference_rpy=[0, 0.2, 0]), y_ref=0.0)
    context = system.CreateDefaultContext()
    pc = plant.CreateDefaultContext()
    np.testing.assert_allclose(plant.GetBodyByName("hat").EvalPoseInWorld(pc).rotation().matrix(), I3, atol=1e-12)
    system.GetInputPort("state").FixValue(context, plant.GetPositionsAndVelocities(pc))
    w = system.GetOutputPort("wrench").Eval(context)
    np.testing.assert_allclose(w[:3], [0, 1000 * 0.2, 0], atol=1e-9)


def test_each_context_keeps_its_own_force(plant):
    """The system refills one force at every evaluation; each output holds a copy, so a
    second context's evaluation does not change the first's."""
    system = HatPdController(plant, GAINS, y_ref=0.0)
    slow, fast = system.CreateDefaultContext(), system.CreateDefaultContext()
    pc = plant.CreateDefaultContext()
    for context, speed in ((slow, 0.3), (fast, 1.3)):
        plant.SetVelocities(pc, np.r_[0, 0, 0, speed, 0, 0, np.zeros(13)])
        system.GetInputPort("state").FixValue(context, plant.GetPositionsAndVelocities(pc))
    (first,) = system.GetOutputPort("spatial_forces").Eval(slow)
    system.GetOutputPort("spatial_forces").Eval(fast)
    (again,) = system.GetOutputPort("spatial_forces").Eval(slow)
    np.testing.assert_allclose(again.F_Bq_W.translational(), [0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(first.F_Bq_W.translational(), [0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(system.GetOutputPort("wrench").Eval(fast)[3:], [-100 * (1.3 - 0.3), 0, 0], atol=1e-9)
