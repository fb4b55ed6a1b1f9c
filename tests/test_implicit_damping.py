import dataclasses

import numpy as np
import pytest

from biped_drake import implicit_damping, model
from biped_drake.actuators import ActuatorParams
from biped_drake.config import ConfigError, load_scenario, load_scenario_text
from biped_drake.diagram import build_diagram
from biped_drake.passive import PassiveParams, max_band_damping
from biped_drake.run import simulate

JOINTS = ("right_knee", "left_ankle")


def test_worst_explicit_damping_by_hand(scenario):
    passive = PassiveParams.from_config(scenario.passive)
    actuator = ActuatorParams(JOINTS, np.array([4.0, 6.0]), np.array([5.0, 3.0]), np.array([0.4, 0.02]), 0.2)
    rows = [[10.0, 0.0, 20.0, 5.0], [0.0, 40.0, 0.0, 0.0]]
    damping = implicit_damping.worst_explicit_damping(passive, actuator, rows)
    band = 0.1 * 100.0 / 0.5  # h·cap/ω_band, the band's slope at the cap
    assert max_band_damping(passive) == pytest.approx(band)
    # Knee: 2ζ√(c·J0·M) summed over both actuators of the first row; ankle: the second row.
    knee = 0.4 * (np.sqrt(4 * 0.4 * 10) + np.sqrt(5 * 0.4 * 20))
    ankle = 0.4 * np.sqrt(6 * 0.02 * 40)
    assert damping["right_knee"] == pytest.approx(band + knee)
    assert damping["left_ankle"] == pytest.approx(band + ankle)
    assert set(damping) == set(model.JOINT_NAMES)
    assert damping["lumbar_extension"] == pytest.approx(band)


@pytest.mark.parametrize("fraction", [0.5, 1.0])
def test_plant_damping_is_the_fraction_of_the_worst(scenario, fraction):
    passive = PassiveParams.from_config(scenario.passive)
    numerics = dataclasses.replace(scenario.numerics, implicit_damping_fraction=fraction)
    worst = implicit_damping.worst_explicit_damping(passive)
    damping = implicit_damping.plant_damping(numerics, passive)
    assert damping == pytest.approx({joint: fraction * b for joint, b in worst.items()})
    assert implicit_damping.plant_damping(dataclasses.replace(numerics, implicit_damping=False), passive) == {}


def test_fraction_below_a_half_is_refused():
    with pytest.raises(ConfigError, match="implicit_damping_fraction"):
        load_scenario_text("numerics:\n  implicit_damping_fraction: 0.4\n")


def test_compensation_gain_reads_each_joint_rate(plant):
    gain = implicit_damping.compensation_gain(plant, {"right_knee": 3.0, "lumbar_extension": 7.0})
    nq, nv = plant.num_positions(), plant.num_velocities()
    assert gain.shape == (nv, nq + nv)
    knee = plant.GetJointByName("right_knee").velocity_start()
    lumbar = plant.GetJointByName("lumbar_extension").velocity_start()
    assert gain[knee, nq + knee] == 3.0 and gain[lumbar, nq + lumbar] == 7.0
    assert np.count_nonzero(gain) == 2


@pytest.fixture(scope="module")
def walking(scenario):
    return build_diagram(scenario)


def _plant_damping(plant):
    """The plant's joint damping D as an nv vector."""
    d = np.zeros(plant.num_velocities())
    for name in model.JOINT_NAMES:
        joint = plant.GetJointByName(name)
        d[joint.velocity_start()] = joint.default_damping()
    return d


def test_applied_moment_is_the_model_plus_the_cancelling_term(walking):
    """The plant receives actuator + passive + D·ω; its own -D·ω takes the D·ω back."""
    w = walking
    context = w.diagram.CreateDefaultContext()
    plant_context = w.plant.GetMyMutableContextFromRoot(context)
    x = w.initial_state.copy()
    nq = w.plant.num_positions()
    x[nq + 6:] = np.linspace(-2.0, 2.0, w.plant.num_velocities() - 6)  # every joint moving
    w.plant.SetPositionsAndVelocities(plant_context, x)
    applied = w.plant.get_applied_generalized_force_input_port().Eval(plant_context)
    actuator = w.actuator.GetOutputPort("generalized_force").Eval(w.actuator.GetMyContextFromRoot(context))
    passive = w.passive.GetOutputPort("generalized_force").Eval(w.passive.GetMyContextFromRoot(context))
    d = _plant_damping(w.plant)
    assert np.all(d[6:] > 0) and np.all(d[:6] == 0)
    np.testing.assert_allclose(applied, actuator + passive + d * x[nq:], rtol=1e-12)


def test_default_step_is_beyond_the_explicit_damping_limit(walking, scenario):
    """h·λmax(M⁻¹B) > 2 for B the worst explicit damping (D / fraction, by the test
    above): without the implicit part the default step would be unstable. With it the
    step's factor (M + hD)⁻¹·hB has its eigenvalues in [0, 2) for any M."""
    w = walking
    h = scenario.plant.time_step
    context = w.plant.CreateDefaultContext()
    w.plant.SetPositionsAndVelocities(context, w.initial_state)
    mass = w.plant.CalcMassMatrix(context)
    d = np.diag(_plant_damping(w.plant))
    b = d / scenario.numerics.implicit_damping_fraction
    assert h * np.linalg.eigvals(np.linalg.solve(mass, b)).real.max() > 2
    step_factor = np.linalg.eigvals(np.linalg.solve(mass + h * d, h * b)).real
    assert step_factor.min() >= -1e-12 and step_factor.max() < 2


def test_tamsi_cannot_take_implicit_damping():
    with pytest.raises(ConfigError, match="numerics.implicit_damping"):
        load_scenario_text("plant:\n  discrete_contact_approximation: tamsi\n")


def test_the_default_step_walks_only_with_implicit_damping():
    """0.3 s at the default step: bounded joint rates with the implicit part, a blow-up
    (or the solver giving up) without it."""
    scenario = load_scenario()
    scenario.duration = 0.3
    with_it = simulate(scenario)
    assert not with_it.metrics["fell"] and np.abs(with_it.log["v"][:, 6:]).max() < 50
    scenario.numerics.implicit_damping = False
    without = simulate(scenario)
    assert without.metrics["fell"] or np.abs(without.log["v"][:, 6:]).max() > 100
