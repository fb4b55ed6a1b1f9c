"""The Walker: the lookups, the equilibrium-point map both ways and the moment map, against
hand values and the actuator's own equation."""

import numpy as np
import pytest

from biped_drake import anthropometry, model
from biped_drake.actuators import actuator_moment
from biped_drake.config import load_scenario
from biped_drake.passive import mean_passive_moment, mean_passive_slope
from biped_drake.walker import Walker


def test_lookups(walker, scenario):
    assert walker.joints == tuple(model.expand_dofs(list(scenario.actuation.dofs)))
    assert walker.n == len(walker.joints) and walker.index("right_knee") == walker.joints.index("right_knee")
    with pytest.raises(KeyError, match="'right_elbow' is not an actuated joint"):
        walker.index("right_elbow")
    assert walker.mass == pytest.approx(anthropometry.BODY_MASS_KG, rel=1e-6)
    assert walker.gravity == pytest.approx(9.81)
    np.testing.assert_allclose(walker.up, [0.0, 0.0, 1.0])
    knee = walker.index("right_knee")
    assert walker.actuator.flexor_c[knee] == scenario.actuation.dofs["knee"].flexor_c
    x = walker.StateView(walker.initial_state)
    assert x.right_knee_q == walker.initial_state[walker.q_index[knee]]
    assert x.right_knee_w == walker.initial_state[walker.rate_index[knee]]


def test_the_map_both_ways(walker):
    """Set-point and stiffness -> moments -> set-point and stiffness, where no moment is clamped:
    P_mean(θ_ref) = -(M_f - M_e) and K = c_f·M_f + c_e·M_e by hand."""
    theta = np.where(np.arange(walker.n) % 2, 0.1, -0.05)
    stiffness = np.full(walker.n, 300.0)
    a = walker.activation(theta, stiffness)
    m_f, m_e = a[:walker.n], a[walker.n:]
    assert not walker.moments(theta, stiffness).clamped.any()
    np.testing.assert_allclose(m_f - m_e, -mean_passive_moment(theta, walker.passive), atol=1e-9)
    np.testing.assert_allclose(walker.actuator.flexor_c * m_f + walker.actuator.extensor_c * m_e, stiffness)
    back_theta, back_stiffness = walker.setpoints(a)
    np.testing.assert_allclose(back_theta, theta, atol=1e-9)
    np.testing.assert_allclose(back_stiffness, stiffness)


def test_no_modulation_is_the_schedule_exactly(walker):
    """Every row of the shipped schedule, the hip's push block too (0 / 165 N·m, whose net
    moment is past the capped passive curve, so the map does not invert there)."""
    hip = walker.index("right_hip_flexion")
    assert any(row[walker.n + hip] == 165.0 and row[hip] == 0.0 for row in walker.table.levels)
    for row in walker.table.levels:
        np.testing.assert_array_equal(walker.modulate(row), row)


def test_a_set_point_shift_moves_the_set_point_by_that_much(walker):
    theta = np.full(walker.n, 0.05)
    a = walker.activation(theta, np.full(walker.n, 400.0))
    moved = walker.modulate(a, setpoint_shift=0.1, stiffness_change=50.0)
    back_theta, back_stiffness = walker.setpoints(moved)
    np.testing.assert_allclose(back_theta, theta + 0.1, atol=1e-9)
    np.testing.assert_allclose(back_stiffness, 450.0)


def test_the_setpoint_table_is_each_rows_command(walker):
    theta, stiffness, table = walker.setpoint_table()
    assert table is walker.table and theta.shape == stiffness.shape == (len(table.levels), walker.n)
    for row, t, k in zip(table.levels, theta, stiffness):
        expected_t, expected_k = walker.setpoints(row)
        np.testing.assert_array_equal(t, expected_t)
        np.testing.assert_array_equal(k, expected_k)


def test_mean_passive_slope_is_the_curves_derivative(walker):
    for angle in np.linspace(-1.5, 2.5, 9):
        theta = np.full(walker.n, angle)
        numeric = (mean_passive_moment(theta + 1e-7, walker.passive)
                   - mean_passive_moment(theta - 1e-7, walker.passive)) / 2e-7
        assert mean_passive_slope(theta, walker.passive) == pytest.approx(numeric, rel=1e-5, abs=1e-5)
        assert np.all(mean_passive_slope(theta, walker.passive) <= 0)


def test_moment_activation_gives_the_asked_moment_by_the_actuators_equation(walker):
    """At rest near the joints' rest angles, where no set-point passes a saturation angle
    (the lumbar extension's 0.354 rad, the knee's -0.212), on 50 draws of every joint; and
    moving, away from the lumbar, whose damping moves the set-point far (docstring)."""
    lumbar = [walker.index(j) for j in walker.joints if j.startswith("lumbar")]
    for seed in range(50):
        rng = np.random.default_rng(seed)
        theta, omega = rng.uniform(-0.1, 0.2, walker.n), rng.uniform(-3.0, 3.0, walker.n) * (seed % 2)
        omega[lumbar] = 0.0
        moment = rng.uniform(-20.0, 20.0, walker.n)
        activation = walker.moment_activation(moment, theta, omega, np.full(walker.n, 300.0))
        theta_ref, stiffness = walker.setpoints(activation)
        given = actuator_moment(flexor_moment=activation[:walker.n], extensor_moment=activation[walker.n:],
                                theta=theta, omega=omega, theta_ref=theta_ref, p=walker.actuator)
        assert given == pytest.approx(moment, abs=1e-2 if seed % 2 else 1e-5), seed
        assert stiffness == pytest.approx(300.0)


def test_moment_activation_misses_past_a_saturation_angle_as_its_docstring_says(walker):
    """The lumbar extension at 0.3 rad asked +100 N·m would need a set-point past 0.354 rad,
    where the passive curve is flat: the solve misses (docstring), and says nothing."""
    lumbar = walker.index("lumbar_extension")
    theta, omega, moment = np.zeros(walker.n), np.zeros(walker.n), np.zeros(walker.n)
    theta[lumbar], moment[lumbar] = 0.3, 100.0
    activation = walker.moment_activation(moment, theta, omega, np.full(walker.n, 300.0))
    theta_ref, _ = walker.setpoints(activation)
    given = actuator_moment(flexor_moment=activation[:walker.n], extensor_moment=activation[walker.n:], theta=theta,
                            omega=omega, theta_ref=theta_ref, p=walker.actuator)
    assert abs(given[lumbar] - 100.0) > 1.0


@pytest.mark.parametrize("stiffness, steps, message", [(0.0, 5, "stiffness must be finite and > 0"),
                                                      (np.nan, 5, "stiffness must be finite and > 0"),
                                                      (300.0, 0, "newton_steps must be >= 1")])
def test_moment_activation_refuses_what_it_cannot_solve(walker, stiffness, steps, message):
    with pytest.raises(ValueError, match=message):
        walker.moment_activation(np.zeros(walker.n), np.zeros(walker.n), np.zeros(walker.n), stiffness,
                                 newton_steps=steps)


def test_moment_activation_cuts_a_moment_to_its_actuators_published_peak():
    scenario = load_scenario()
    scenario.actuation.strength = "adult_75kg"
    walker = Walker.from_scenario(scenario)
    knee = walker.index("right_knee")
    theta, omega = np.full(walker.n, 0.2), np.zeros(walker.n)
    moment = np.zeros(walker.n)
    moment[knee] = -1000.0  # extending, beyond the knee extensors' 210 N·m (Anderson et al. 2007)
    activation = walker.moment_activation(moment, theta, omega, np.full(walker.n, 3000.0))
    theta_ref, _ = walker.setpoints(activation)
    given = actuator_moment(flexor_moment=activation[:walker.n], extensor_moment=activation[walker.n:], theta=theta,
                            omega=omega, theta_ref=theta_ref, p=walker.actuator)
    assert given[knee] == pytest.approx(-walker.actuator.caps[walker.n + knee], abs=1e-3)
