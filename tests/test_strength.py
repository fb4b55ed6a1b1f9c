"""Actuator caps (biped_drake/strength.py): the published set, caps by hand, their errors."""

import dataclasses

import numpy as np
import pytest

from biped_drake import model, run, strength
from biped_drake.config import ConfigError, load_scenario_text
from biped_drake.diagram import build_diagram

JOINTS = ["right_knee", "left_knee", "lumbar_extension"]


def test_the_published_set_caps_every_dof_with_a_source():
    adult = strength.strength_sets()["adult_75kg"]
    for dof in model.GENERIC_DOFS:
        joint = getattr(adult, dof)
        assert 40.0 <= joint.flexor <= 250.0 and 40.0 <= joint.extensor <= 250.0, dof
        assert joint.source, dof
    # Anderson, Madigan & Nussbaum 2007, Table 3: c1·m·g·h for 75 kg, 1.75 m.
    assert (adult.hip_flexion.flexor, adult.hip_flexion.extensor) == (145.0, 207.0)
    assert (adult.ankle.flexor, adult.ankle.extensor) == (42.0, 122.0)


def test_caps_by_hand_by_dof_and_by_actuator_over_the_set():
    caps = strength.dof_caps("adult_75kg", {"knee_extensor": 300.0, "lumbar_extension": 150.0})
    assert caps["knee"] == {"flexor": 112.0, "extensor": 300.0}  # the set's flexor, the hand's extensor
    assert caps["lumbar_extension"] == {"flexor": 150.0, "extensor": 150.0}  # a DOF: both actuators
    # Flexors, then extensors; a leg DOF caps both legs.
    np.testing.assert_array_equal(strength.actuator_caps(caps, JOINTS), [112.0, 112.0, 150.0, 300.0, 300.0, 150.0])
    only = strength.dof_caps("", {"ankle_flexor": 30.0})
    np.testing.assert_array_equal(strength.actuator_caps(only, ["right_ankle", "right_knee"]),
                                  [30.0, np.inf, np.inf, np.inf])
    assert strength.actuator_caps(strength.dof_caps("", {}), JOINTS).tolist() == [np.inf] * 6


@pytest.mark.parametrize("text, message", [
    ("actuation: {strength: giant}", "actuation.strength: unknown set 'giant'; known: adult_75kg"),
    ("actuation: {max_moment: {knee_elbow: 10}}", "actuation.max_moment: 'knee_elbow' is not an actuated joint"),
    ("actuation: {max_moment: {knee_flexor: 0}}", "actuation.max_moment.knee_flexor must be > 0 N·m"),
    ("actuation: {max_moment: {1: 100}}", "actuation.max_moment: 1 is not an actuated joint"),
    ("actuation: {max_moment: {knee: 100, knee_flexor: 90}}", "knee's flexor is capped twice ('knee' and "
                                                              "'knee_flexor')"),
])
def test_a_bad_cap_is_one_line(text, message):
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)")) as error:
        load_scenario_text(text)
    assert "\n" not in str(error.value)


def test_an_actuator_cap_caps_that_actuator_alone():
    scenario = load_scenario_text("actuation: {max_moment: {hip_flexion_flexor: 150.0}}")
    result = run.simulate(dataclasses.replace(scenario, duration=0.7))
    # Over the first third of its cycle the schedule asks 165 N·m of the right hip's flexor
    # and of its extensor: only the flexor is capped (and, its net moment cut, the walk
    # falls at 0.73 s).
    reported = result.metrics["actuators_capped"]
    assert set(reported) == {"right_hip_flexion_flexor"}
    peaks = result.metrics["actuator_peak_N_m"]
    assert peaks["right_hip_flexion_flexor"] == 150.0 and peaks["right_hip_flexion_extensor"] == pytest.approx(165.0)
    names = list(build_diagram(scenario).walker.ActivationView.get_fields())
    for name, fraction in reported.items():
        assert fraction == np.mean(result.log["activation"][:, names.index(name)] > 150.0) > 0.3


def test_actuator_peaks_are_the_largest_moments_given_after_the_caps():
    log = {"activation": np.array([[10.0, 200.0], [30.0, 120.0], [20.0, 90.0]])}
    peaks = run.actuator_peaks(log, np.array([25.0, np.inf]), ["knee_flexor", "knee_extensor"])
    assert peaks == {"knee_flexor": 25.0, "knee_extensor": 200.0}
    assert run.actuator_peaks({}, np.array([np.inf]), ["knee_flexor"]) is None


def test_joint_moment_peaks_are_the_largest_flexing_and_extending_moments_given():
    log = {"velocity_names": np.array(["pelvis_wx", "right_knee_w", "left_knee_w"]),
           "actuator_moment": np.array([[0.0, 40.0, -5.0], [0.0, -250.0, -7.0], [9.0, 10.0, -1.0]])}
    assert run.joint_moment_peaks(log, ["right_knee", "left_knee"]) == {"right_knee": [40.0, 250.0],
                                                                         "left_knee": [0.0, 7.0]}
    assert run.joint_moment_peaks({}, ["right_knee"]) is None


def test_the_within_strength_pattern_is_its_generators_output_and_within_the_caps():
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location("within_strength", root / "scripts" / "within_strength.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert (root / "scripts" / "within_strength.yaml").read_text() == script.text(), "run scripts/within_strength.py"
    scenario = load_scenario_text(script.text())
    caps = strength.dof_caps(scenario.actuation.strength, scenario.actuation.max_moment)
    for dof, pattern in scenario.actuation.dofs.items():
        for side in strength.SIDES:
            assert max(b.level for b in getattr(pattern, side)) < caps[dof][side], (dof, side)
