import math

import numpy as np
import pytest

from biped_drake import model, passive
from biped_drake.diagram import build_diagram
from biped_drake.passive import PassiveJointMoments, PassiveParams


@pytest.fixture(scope="module")
def params(scenario):
    return PassiveParams.from_config(scenario.passive)


def knee_terms(theta):
    """Anderson & Pandy's knee, flexion +, by hand."""
    return 6.09 * math.exp(-33.94 * (theta + 0.13)), 11.03 * math.exp(11.33 * (theta - 2.4))


def test_mean_curve_is_equation_1_by_hand(params):
    i = params.joint_names.index("right_knee")
    for theta in (-0.1, 0.0, 0.5, 1.5):
        t1, t2 = knee_terms(theta)
        got = passive.mean_passive_moment(np.full(13, theta), params)[i]
        assert got == pytest.approx(t1 - t2, rel=1e-12)


@pytest.mark.parametrize("omega, branch", [(2.0, "ext_to_flex"), (-2.0, "flex_to_ext"), (0.0, "mean")])
def test_hysteresis_branches(params, omega, branch):
    i = params.joint_names.index("right_knee")
    theta = -0.05  # hyperextended: the flexing term dominates
    t1, t2 = knee_terms(theta)
    h = params.hysteresis_fraction
    expected = {
        "ext_to_flex": t1 * (1 - h) - t2 * (1 + h),  # moving into flexion: less flexing help
        "flex_to_ext": t1 * (1 + h) - t2 * (1 - h),
        "mean": t1 - t2,
    }[branch]
    got = passive.passive_moment(np.full(13, theta), np.full(13, omega), params)[i]
    assert got == pytest.approx(expected, rel=1e-12)


def test_band_blends_continuously_and_dissipates(params):
    theta = np.full(13, 0.3)
    band = params.velocity_band
    inside = passive.passive_moment(theta, np.full(13, 0.5 * band), params)
    m_ef, m_fe = passive.branch_moments(theta, params)
    np.testing.assert_allclose(inside, 0.75 * m_ef + 0.25 * m_fe)
    edge = passive.passive_moment(theta, np.full(13, band * (1 + 1e-12)), params)
    np.testing.assert_allclose(edge, m_ef, rtol=1e-9)
    # The branch for positive velocity is the lower one: the loop takes energy out.
    assert np.all(m_ef <= m_fe)


def test_cap_and_joint_range(params):
    lower, upper = params.saturation_angles
    cap = params.moment_cap
    np.testing.assert_allclose(passive.mean_passive_moment(lower - 0.3, params),
                               passive.mean_passive_moment(lower, params))
    assert np.all(passive.mean_passive_moment(lower, params) == pytest.approx(cap, rel=0.05))
    assert np.all(passive.mean_passive_moment(upper, params) == pytest.approx(-cap, rel=0.05))
    # Knee: A&P reaches 100 N·m at 12.2° of hyperextension.
    i = params.joint_names.index("right_knee")
    assert math.degrees(lower[i]) == pytest.approx(-(0.13 + math.log(100 / 6.09) / 33.94) * 180 / math.pi, abs=1e-9)


@pytest.mark.parametrize("moment", [-99.0, -10.0, -0.5, -1e-3, 0.0, 1e-3, 0.5, 10.0, 99.0])
def test_inverse_round_trips(params, moment):
    inverse = passive.MeanPassiveInverse(params)
    theta = inverse(np.full(13, moment))
    np.testing.assert_allclose(passive.mean_passive_moment(theta, params), moment, atol=1e-9 * max(1, abs(moment)))


def test_inverse_clamps_beyond_range(params):
    inverse = passive.MeanPassiveInverse(params)
    lower, upper = params.saturation_angles
    np.testing.assert_allclose(inverse(np.full(13, 1e4)), lower)
    np.testing.assert_allclose(inverse(np.full(13, -1e4)), upper)


def test_explicit_stiffness_is_stable(plant, params, scenario):
    """The capped exponentials' stiffness K = k·cap is explicit in the step, beside the
    worst explicit damping B and the plant's implicit D (implicit_damping.py). One joint's step,
    (J + hD)·ω_n+1 = (J + hD - hB)·ω_n - hK·θ_n, is stable while
    h²K/J < 4 + 2h(2D - B)/J: at 5 ms the ankles (the foot alone, J = 0.017 kg·m²,
    h²K/J = 5.6) need the margin that D above B/2 gives."""
    h = scenario.plant.time_step
    j_eff = model.effective_inertia(plant, plant.CreateDefaultContext(), params.joint_names)
    k_max = np.maximum(params.k1, -params.k2) * params.moment_cap
    walking = build_diagram(scenario).plant
    d = np.array([walking.GetJointByName(j).default_damping() for j in params.joint_names])
    b = d / scenario.numerics.implicit_damping_fraction
    assert np.all(h**2 * k_max / j_eff < 4 + 2 * h * (2 * d - b) / j_eff)


def test_leaf_system(plant, params):
    system = PassiveJointMoments(plant, params)
    context = system.CreateDefaultContext()
    assert system.get_input_port().get_name() == "state"
    assert system.GetOutputPort("generalized_force").size() == 19
    x = np.zeros(39)
    x[0] = 1.0  # unit quaternion
    knee_q = plant.GetJointByName("right_knee").position_start()
    knee_v = plant.GetJointByName("right_knee").velocity_start()
    x[knee_q] = -0.05
    x[20 + knee_v] = 2.0
    system.GetInputPort("state").FixValue(context, x)
    tau = system.GetOutputPort("generalized_force").Eval(context)
    t1, t2 = knee_terms(-0.05)
    h = params.hysteresis_fraction
    assert tau[knee_v] == pytest.approx(t1 * (1 - h) - t2 * (1 + h))
    assert np.all(tau[:6] == 0)
