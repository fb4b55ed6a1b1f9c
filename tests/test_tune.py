"""`biped-drake tune`: a search of `optimize`'s over the design (`design.` paths of a space),
each candidate's pattern designed anew; its best.yaml walks, and a resume must share its
design."""

import csv
import json

import numpy as np
import pytest

from biped_drake import design, optimize, search_space, tune
from biped_drake.cli import main
from biped_drake.config import ConfigError, load_scenario

TUNE = ["tune", "--generations", "1", "--popsize", "2", "--workers", "2", "--duration", "2.0", "--quiet", "--seed",
        "3"]


def space_file(tmp_path, text):
    path = tmp_path / "space.yaml"
    path.write_text("parameters:\n" + text)
    return path


def test_a_design_path_resolves_and_designs_the_pattern(tmp_path, scenario):
    path = space_file(tmp_path, "  - {path: design.swing_bump.knee_deg, lower: 0, upper: 40, step: 5}\n"
                                "  - {path: design.stiffness.knee.stance, lower: 50, upper: 5000, log: true}\n"
                                "  - {path: initial_state.forward_speed, lower: 0.2, upper: 1.0}\n")
    space = search_space.load_space(path, scenario)
    assert [d.start for d in space.parameters] == [15.0, 500.0, 0.5]  # design.yaml's, and the scenario's
    # The start designs the shipped pattern (the defaults are the design of design.yaml) ...
    start = search_space.candidate_scenario(scenario, space, [d.start for d in space.parameters])
    assert start.actuation == scenario.actuation and start.initial_state == scenario.initial_state
    # ... and a candidate's design is that design with its values: the knee's pattern alone changes.
    values = search_space.values_of([1.0, 1.0, 1.0], space)
    cfg = design.load_design_config()
    cfg.swing_bump.knee_deg, cfg.stiffness["knee"].stance = values[0], values[1]
    expected, _ = design.design_scenario(scenario, cfg, design.load_kinematics())
    got = search_space.candidate_scenario(scenario, space, values)
    assert got.actuation == expected.actuation and got.actuation.dofs["knee"] != scenario.actuation.dofs["knee"]
    assert got.actuation.dofs["ankle"] == scenario.actuation.dofs["ankle"]
    assert got.initial_state.forward_speed == pytest.approx(0.7)  # 0.5 + one step of (1.0 - 0.2) / 4
    # A design YAML over design.yaml is the start.
    (tmp_path / "design.yaml").write_text("swing_bump: {knee_deg: 20.0}\n")
    assert search_space.load_space(path, scenario, tmp_path / "design.yaml").parameters[0].start == 20.0


@pytest.mark.parametrize("line, message", [
    ("{path: design.swing_bump.kne, lower: 0, upper: 1}", "no field 'design.swing_bump.kne'"),
    ("{path: design.stiffness.elbow.stance, lower: 1, upper: 9}", "no field 'design.stiffness.elbow'"),
    ("{path: design.hip_push, lower: 0, upper: 1}", "not a numeric field"),
    ("{path: design.hip_offset_deg, lower: 5, upper: 9}", "start -2.0 is outside [5.0, 9.0]"),
    ("{path: design.stiffness.knee.swing, lower: -10, upper: 9, start: -1}",
     "parameter 'design.stiffness.knee.swing': stiffness.knee: stiffness must be >= 0"),
])
def test_a_bad_design_path_is_one_line(tmp_path, scenario, line, message):
    with pytest.raises(ConfigError) as e:
        search_space.load_space(space_file(tmp_path, f"  - {line}\n"), scenario)
    assert message in str(e.value) and "\n" not in str(e.value)


def test_a_designed_space_refuses_what_the_design_overwrites_and_a_design_unused(tmp_path, scenario):
    both = space_file(tmp_path, "  - {path: design.hip_offset_deg, lower: -9, upper: 9}\n"
                                "  - {path: 'actuation.dofs.knee.flexor[0].level', lower: 0, upper: 200}\n")
    with pytest.raises(ConfigError, match="the design overwrites actuation.dofs.knee.flexor"):
        search_space.load_space(both, scenario)
    plain = space_file(tmp_path, "  - {path: initial_state.forward_speed, lower: 0.2, upper: 1.0}\n")
    (tmp_path / "d.yaml").write_text("hip_offset_deg: 1.0\n")
    with pytest.raises(ConfigError, match="has no design. parameter"):
        search_space.load_space(plain, scenario, tmp_path / "d.yaml")


def test_the_tune_space_is_the_design_and_the_speed_never_the_hand(scenario):
    space = tune.space(scenario, extras=True)
    paths = [d.path for d in space.parameters]
    assert paths[:5] == ["design.hip_offset_deg", "design.swing_bump.hip_deg", "design.swing_bump.knee_deg",
                         "design.swing_bump.ankle_deg", "design.stance_end_percent"]
    cfg = design.load_design_config()
    stiffness = [f"design.stiffness.{dof}.{phase}" for dof in cfg.stiffness for phase in ("stance", "swing")]
    assert paths[5:-1] == stiffness and all(d.log and d.step == 0.25 for d in space.parameters[5:-1])
    assert paths[-1] == "initial_state.forward_speed" and not any("hat_controller" in p for p in paths)
    assert [d.path for d in tune.space(scenario).parameters] == paths[:-1]


def test_resume_identity_holds_the_design(tmp_path, scenario):
    (tmp_path / "d.yaml").write_text("hip_offset_deg: 1.0\n")
    goal, suite = object(), tune.suite(2.0)
    inputs = [optimize.search_inputs(scenario, tune.space(scenario, d), goal, suite, seed=1, popsize=2, sigma=0.3)
              for d in (None, tmp_path / "d.yaml")]
    assert inputs[0] != inputs[1] and "hip_offset_deg=1.0" in inputs[1]


@pytest.fixture(scope="module")
def tuned(tmp_path_factory):
    out = tmp_path_factory.mktemp("tune") / "a"
    assert main([*TUNE, "--out", str(out)]) == 0
    return out


def test_a_tune_writes_a_designed_best_that_walks(tuned, scenario, tmp_path):
    rows = list(csv.DictReader(open(tuned / "history.csv")))
    assert len(rows) == 2 and list(rows[0])[:4] == ["generation", "candidate", "score", "design.hip_offset_deg"]
    checkpoint = json.loads((tuned / "checkpoint.json").read_text())
    best = checkpoint["best"]
    assert best["score"] == min(float(r["score"]) for r in rows)
    assert np.any(np.abs(checkpoint["history"][best["candidate"]]["x"]) > 0)
    best_yaml = load_scenario(tuned / "best.yaml")
    # The pattern is the design of the best's values, not the shipped one.
    space = tune.space(scenario)
    assert best_yaml.actuation == search_space.candidate_scenario(scenario, space, best["values"]).actuation
    assert best_yaml.actuation != scenario.actuation and best_yaml.initial_state != scenario.initial_state
    assert main(["walk", "--config", str(tuned / "best.yaml"), "--duration", "0.2", "--no-replay", "--quiet",
                 "--out", str(tmp_path / "w")]) == 0


def test_a_tune_resumes_only_with_its_design(tuned, tmp_path, capsys):
    design_file = tmp_path / "d.yaml"
    design_file.write_text("hip_offset_deg: 1.0\n")
    assert main([*TUNE, "--resume", "--design", str(design_file), "--out", str(tuned)]) == 2
    assert "holds a search of another" in capsys.readouterr().err
    before = (tuned / "history.csv").read_text()
    assert main([*TUNE, "--resume", "--out", str(tuned)]) == 0  # its own design: done, nothing to run
    assert (tuned / "history.csv").read_text() == before
