import math

import numpy as np
import pytest

from biped_drake import actuators, passive
from biped_drake.actuators import ActuatorParams, StiffnessFromMomentActuator
from biped_drake.passive import PassiveParams

JOINTS = ("right_knee", "left_ankle")


@pytest.fixture(scope="module")
def setup(scenario):
    pp = PassiveParams.from_config(scenario.passive, joint_names=JOINTS)
    ap = ActuatorParams(JOINTS, np.array([4.0, 6.0]), np.array([5.0, 3.0]), np.array([0.4, 0.02]), 0.2)
    return pp, ap, passive.MeanPassiveInverse(pp)


def test_gains_by_hand(setup):
    _, ap, _ = setup
    k, b = actuators.actuator_gains(np.array([10.0, 0.0]), np.array([20.0, 5.0]), ap)
    np.testing.assert_allclose(k, [4 * 10 + 5 * 20, 3 * 5])
    np.testing.assert_allclose(
        b, [0.4 * (math.sqrt(40 * 0.4) + math.sqrt(100 * 0.4)), 0.4 * math.sqrt(15 * 0.02)]
    )


def test_zero_activation_gives_zero_moment(setup):
    _, ap, _ = setup
    z = np.zeros(2)
    assert np.all(actuators.actuator_moment(flexor_moment=z, extensor_moment=z, theta=np.array([0.3, -0.2]),
                                            omega=np.array([1.0, -1.0]), theta_ref=z, p=ap) == 0)


def test_damping_opposes_velocity(setup):
    _, ap, _ = setup
    m = np.array([30.0, 30.0])
    theta = np.zeros(2)
    still = actuators.actuator_moment(flexor_moment=m, extensor_moment=m, theta=theta, omega=np.zeros(2),
                                      theta_ref=theta, p=ap)
    moving = actuators.actuator_moment(flexor_moment=m, extensor_moment=m, theta=theta, omega=np.array([1.0, -1.0]),
                                       theta_ref=theta, p=ap)
    assert moving[0] < still[0] and moving[1] > still[1]


def test_reference_angle_balances_passive(setup):
    pp, ap, inverse = setup
    m_f, m_e = np.array([12.0, 3.0]), np.array([10.0, 9.0])  # net +2 and -6 N·m
    theta_ref = inverse(m_e - m_f)
    np.testing.assert_allclose(passive.mean_passive_moment(theta_ref, pp), -(m_f - m_e), atol=1e-9)
    # At θ_ref and rest the joint is in equilibrium with its passive moment.
    total = actuators.actuator_moment(flexor_moment=m_f, extensor_moment=m_e, theta=theta_ref, omega=np.zeros(2),
                                      theta_ref=theta_ref, p=ap) + passive.mean_passive_moment(
        theta_ref, pp
    )
    np.testing.assert_allclose(total, 0.0, atol=1e-9)


def test_leaf_system(plant, setup):
    _, ap, inverse = setup
    system = StiffnessFromMomentActuator(plant, ap, inverse)
    context = system.CreateDefaultContext()
    assert system.GetInputPort("activation").size() == 4
    m_f, m_e = np.array([12.0, 3.0]), np.array([10.0, 9.0])
    system.GetInputPort("activation").FixValue(context, np.concatenate([m_f, m_e]))
    x = plant.GetPositionsAndVelocities(plant.CreateDefaultContext())  # standing straight, at rest
    system.GetInputPort("state").FixValue(context, x)
    tau = system.GetOutputPort("generalized_force").Eval(context)
    theta_ref = inverse(m_e - m_f)
    k, _ = actuators.actuator_gains(m_f, m_e, ap)
    idx = [plant.GetJointByName(j).velocity_start() for j in JOINTS]
    np.testing.assert_allclose(tau[idx], m_f - m_e + k * theta_ref)
    assert np.count_nonzero(tau) == 2


def test_leaf_system_follows_a_changing_activation(plant, setup):
    """The system caches the activation's terms: a new activation must not reuse them."""
    _, ap, inverse = setup
    system = StiffnessFromMomentActuator(plant, ap, inverse)
    context = system.CreateDefaultContext()
    x = plant.GetPositionsAndVelocities(plant.CreateDefaultContext())
    idx = [plant.GetJointByName(j).velocity_start() for j in JOINTS]
    q_idx = [plant.GetJointByName(j).position_start() for j in JOINTS]
    rate_idx = [plant.num_positions() + i for i in idx]  # v follows the positions in [q; v]
    x[q_idx] = [0.2, -0.1]
    x[rate_idx] = [0.5, -1.5]
    system.GetInputPort("state").FixValue(context, x)
    for m_f, m_e in [([12.0, 3.0], [10.0, 9.0]), ([0.0, 40.0], [25.0, 0.0]), ([12.0, 3.0], [10.0, 9.0])]:
        m_f, m_e = np.array(m_f), np.array(m_e)
        system.GetInputPort("activation").FixValue(context, np.concatenate([m_f, m_e]))
        tau = system.GetOutputPort("generalized_force").Eval(context)
        k, b = actuators.actuator_gains(m_f, m_e, ap)
        expected = m_f - m_e + k * (inverse(m_e - m_f) - x[q_idx]) - b * x[rate_idx]
        np.testing.assert_allclose(tau[idx], expected, rtol=1e-12)


def test_a_capped_actuator_gives_its_cap_and_says_so(plant, setup):
    """A knee flexor capped at 50 N·m asked 80 gives 50 (and K = c·50); the ankle and the
    knee's extensor, uncapped, give what they are asked."""
    import dataclasses

    _, ap, inverse = setup
    capped = dataclasses.replace(ap, max_moment=np.array([50.0, np.inf, np.inf, np.inf]))
    system = StiffnessFromMomentActuator(plant, capped, inverse)
    context = system.CreateDefaultContext()
    system.GetInputPort("state").FixValue(context, plant.GetPositionsAndVelocities(plant.CreateDefaultContext()))
    system.GetInputPort("activation").FixValue(context, [80.0, 300.0, 10.0, 20.0])
    np.testing.assert_array_equal(system.GetOutputPort("capped").Eval(context), [1.0, 0.0, 0.0, 0.0])
    tau = system.GetOutputPort("generalized_force").Eval(context)
    m_f, m_e = np.array([50.0, 300.0]), np.array([10.0, 20.0])
    k, _ = actuators.actuator_gains(m_f, m_e, ap)
    idx = [plant.GetJointByName(j).velocity_start() for j in JOINTS]
    # At θ = 0 the knee's stiffness, K = 4·50 + 5·10, pulls past the flexor's cap: the pair gives the cap.
    uncut = m_f - m_e + k * inverse(m_e - m_f)
    assert uncut[0] > 50.0
    np.testing.assert_allclose(tau[idx], [50.0, uncut[1]])


def test_a_capped_pair_gives_no_joint_moment_beyond_its_caps(plant, setup):
    """The stiffness term can pass a cap: a knee at K = 4·10 + 5·10 = 90 N·m/rad held 1.5
    rad from its set-point would give about 135 N·m. Capped at 50 (flexor) and 80
    (extensor), the pair gives 50 flexing and, the other way, -80; between the caps it
    gives its equation's moment."""
    import dataclasses

    _, ap, inverse = setup
    capped = dataclasses.replace(ap, max_moment=np.array([50.0, np.inf, 80.0, np.inf]))
    m = np.array([10.0, 10.0])
    theta_ref = inverse(np.zeros(2))
    offset = np.array([1.5, 0.0])
    for sign, expected in ((-1.0, 50.0), (1.0, -80.0)):
        given = actuators.actuator_moment(flexor_moment=m, extensor_moment=m, theta=theta_ref + sign * offset,
                                          omega=np.zeros(2), theta_ref=theta_ref, p=capped)
        assert given[0] == expected
    small = actuators.actuator_moment(flexor_moment=m, extensor_moment=m, theta=theta_ref - 0.1, omega=np.zeros(2),
                                      theta_ref=theta_ref, p=capped)
    # 0.1 rad from the set-point: K·0.1 on both joints, 90·0.1 at the knee, (6·10 + 3·10)·0.1 at the ankle.
    np.testing.assert_allclose(small, [9.0, 9.0])
    # The LeafSystem cuts as the function does.
    system = StiffnessFromMomentActuator(plant, capped, inverse)
    context = system.CreateDefaultContext()
    x = plant.GetPositionsAndVelocities(plant.CreateDefaultContext())
    knee = plant.GetJointByName("right_knee")
    x[knee.position_start()] = theta_ref[0] - 1.5
    system.GetInputPort("state").FixValue(context, x)
    system.GetInputPort("activation").FixValue(context, [10.0, 10.0, 10.0, 10.0])
    assert system.GetOutputPort("generalized_force").Eval(context)[knee.velocity_start()] == 50.0


@pytest.mark.parametrize("bad, needle", [(np.nan, "right_knee_flexor is nan"), (-2.0, "right_knee_flexor is -2"),
                                         (np.inf, "right_knee_flexor is inf")])
def test_an_activation_that_is_no_moment_is_named(bad, needle):
    with pytest.raises(ValueError, match=needle):
        actuators.check_activation(np.array([bad, 1.0, 1.0, 1.0]), JOINTS, 0.5)
    actuators.check_activation(np.array([0.0, 1.0, 1.0, 1.0]), JOINTS, 0.5)  # zero is a moment
