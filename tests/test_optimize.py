"""`biped-drake optimize`: the objective against hand values, and searches that give the
same history on any executor and after a resume."""

import csv
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from biped_drake import objective, search_space
from biped_drake.cli import main
from biped_drake.config import load_scenario

SPACE = """parameters:
  - {path: "actuation.dofs.hip_flexion.extensor[2].level", lower: 120, upper: 210, step: 20}
  - {path: initial_state.forward_speed, lower: 0.2, upper: 1.0}
"""
SUITE = """duration: 0.2
trials:
  - {name: nominal}
  - {name: shove, disturbances: [!Push {force: [0, 100, 0], start_time: 0.1}]}
"""


def test_terms_aggregate_by_hand():
    mean = objective.Term(metric="x", weight=2.0)
    assert objective.aggregate([1.0, 2.0, 6.0], mean) == pytest.approx(2.0 * 3.0)
    worst = objective.Term(metric="x", weight=-1.0, aggregate="worst")  # the largest contribution: -1·1
    assert objective.aggregate([1.0, 2.0, 6.0], worst) == pytest.approx(-1.0)
    median = objective.Term(metric="x", aggregate="quantile", quantile=0.5, target=2.0)
    assert objective.aggregate([1.0, 2.0, 6.0], median) == pytest.approx(1.0)  # |x - 2| = 1, 0, 4
    missing = objective.Term(metric="x", missing=9.0)
    assert objective.aggregate([None, 1.0], missing) == pytest.approx(5.0)


def test_a_score_sums_its_terms_and_penalties():
    goal = objective.Objective(
        terms=[objective.Term(metric="survived", weight=-10.0), objective.Term(metric="time_walked_s", weight=-1.0)],
        constraints=[objective.Constraint(metric="hat_moment_y_rms", max=20.0, penalty=100.0)])
    rows = [{"trial": "a", "ok": True, "survived": True, "time_to_fall_s": None, "hat_moment_y_rms": 10.0},
            {"trial": "b", "ok": True, "survived": False, "time_to_fall_s": 2.0, "hat_moment_y_rms": 30.0}]
    value, parts = objective.score(rows, goal, duration=5.0)
    # survived mean 0.5, walked (5 + 2) / 2, one trial over its 20 N·m.
    assert value == pytest.approx(-10 * 0.5 - 3.5 + 100.0)
    assert parts == {"survived:mean": -5.0, "time_walked_s:mean": -3.5, "constraint:hat_moment_y_rms": 100.0}
    assert objective.score([{"trial": "a", "ok": False, "error": "x"}], goal, 5.0)[0] == objective.CRASH_SCORE


def test_the_space_maps_both_ways(tmp_path):
    path = tmp_path / "space.yaml"
    path.write_text("parameters:\n  - {path: hat_controller.rotation_kp, lower: 10, upper: 1000, log: true}\n"
                    "  - {path: contact.friction, lower: 0.5, upper: 1.5, step: 0.25}\n")
    space = search_space.load_space(path, load_scenario())
    assert [d.start for d in space.parameters] == [1000.0, 0.9]  # the scenario's
    assert space.parameters[0].step == pytest.approx(np.log(100) / 4)
    np.testing.assert_allclose(search_space.values_of([-4.0, 1.0], space), [10.0, 1.15])
    np.testing.assert_allclose(search_space.values_of([1.0, 9.0], space), [1000.0, 1.5])  # held within bounds
    lo, hi = search_space.x_bounds(space)
    np.testing.assert_allclose([lo, hi], [[-4.0, -1.6], [0.0, 2.4]])


def history(folder):
    return [{k: v for k, v in row.items() if k != "wall_s"} for row in csv.DictReader(open(folder / "history.csv"))]


@pytest.fixture(scope="module")
def searches(tmp_path_factory):
    folder = tmp_path_factory.mktemp("optimize")
    (folder / "space.yaml").write_text(SPACE)
    (folder / "suite.yaml").write_text(SUITE)
    args = ["optimize", "--space", str(folder / "space.yaml"), "--suite", str(folder / "suite.yaml"), "--preset",
            "robust", "--popsize", "2", "--quiet", "--seed", "3"]
    assert main([*args, "--generations", "2", "--workers", "2", "--out", str(folder / "straight")]) == 0
    assert main([*args, "--generations", "1", "--workers", "1", "--out", str(folder / "resumed")]) == 0
    assert main([*args, "--generations", "2", "--workers", "1", "--resume", "--out", str(folder / "resumed")]) == 0
    return folder, args


def test_a_resumed_search_is_the_uninterrupted_one(searches):
    folder, _ = searches
    straight = history(folder / "straight")
    assert len(straight) == 4 and straight == history(folder / "resumed")
    assert (folder / "straight" / "best.yaml").read_text() == (folder / "resumed" / "best.yaml").read_text()


def test_a_finished_search_links_the_best_s_replay(searches):
    folder, _ = searches
    page = (folder / "straight" / "index.html").read_text()
    assert "href='best_replay.html'" in page and "validation/index.html" not in page
    assert "meshcat" in (folder / "straight" / "best_replay.html").read_text().lower()


def test_an_interrupted_search_says_what_it_kept_and_resumes(searches, tmp_path):
    folder, args = searches
    out = tmp_path / "cut"
    p = subprocess.Popen([sys.executable, "-m", "biped_drake.cli", *args, "--generations", "50", "--workers", "1",
                          "--out", str(out)], stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (out / "history.csv").exists() and time.monotonic() < deadline:  # a generation committed
        time.sleep(0.1)
    p.send_signal(signal.SIGTERM)
    _, stderr = p.communicate(timeout=30)
    assert p.returncode == 130
    line, = stderr.strip().splitlines()
    kept = len(history(out)) // 2  # two candidates a generation
    assert line == f"biped-drake: interrupted; {out} holds the search's first {kept} generations whole " \
                   "(--resume continues it)"
    assert main([*args, "--generations", str(max(kept, 2)), "--workers", "1", "--resume", "--out", str(out)]) == 0
    assert history(out)[:4] == history(folder / "straight")


def test_the_best_is_the_lowest_score_and_walks(searches, tmp_path):
    folder, _ = searches
    rows = history(folder / "straight")
    best = min(rows, key=lambda r: float(r["score"]))
    scenario = load_scenario(folder / "straight" / "best.yaml")
    assert scenario.initial_state.forward_speed == pytest.approx(float(best["initial_state.forward_speed"]))
    assert main(["walk", "--config", str(folder / "straight" / "best.yaml"), "--duration", "0.2", "--no-replay",
                 "--quiet", "--out", str(tmp_path / "w")]) == 0


def test_a_dask_cluster_gives_the_same_history(searches):
    distributed = pytest.importorskip("distributed")
    folder, args = searches
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1") as cluster:
        assert main([*args, "--generations", "2", "--scheduler", cluster.scheduler_address,
                     "--out", str(folder / "dask")]) == 0
    assert history(folder / "dask") == history(folder / "straight")


def test_a_resume_of_another_search_is_refused(searches, capsys):
    folder, args = searches
    assert main([*args, "--generations", "3", "--seed", "4", "--resume", "--out", str(folder / "straight")]) == 2
    assert "holds a search of another" in capsys.readouterr().err


def test_the_pages_space_and_objective_load(tmp_path):
    """docs/optimize.md's two YAML blocks: a space of the balance controller's, an objective."""
    import re
    from pathlib import Path

    from biped_drake.config import load_scenario_text

    page = (Path(__file__).resolve().parent.parent / "docs" / "optimize.md").read_text()
    space_text, objective_text = re.findall(r"```yaml\n(.*?)```", page, re.S)
    (tmp_path / "space.yaml").write_text(space_text)
    (tmp_path / "objective.yaml").write_text(objective_text)
    space = search_space.load_space(tmp_path / "space.yaml", load_scenario_text("controller: {factory: balance}\n"))
    assert [d.path for d in space.parameters][0] == "controller.params.pitch_kp" and space.parameters[0].log
    goal = objective.load_objective(tmp_path / "objective.yaml")
    assert [t.metric for t in goal.terms] == ["survived", "hat_moment_y_rms", "speed_m_per_s"]
    for name in objective.preset_names():  # every preset loads, and counts the hand's effort
        assert any(t.metric.startswith("hat_") for t in objective.load_objective(preset=name).terms)


def test_validation_scores_the_start_and_the_best_on_the_held_out_suite(searches, capsys):
    """--validate: the start's and the best's scorecards on a held-out suite are those
    `evaluate` gives their scenarios, side by side on one page, and printed."""
    import json

    folder, args = searches
    held_out = folder / "held_out.yaml"
    held_out.write_text("duration: 0.3\ntrials:\n  - {name: nominal}\n"
                        "  - {name: backward, disturbances: [!Push {force: [-100, 0, 0], start_time: 0.1}]}\n")
    out = folder / "validated"
    assert main([a for a in args if a != "--quiet"] + ["--generations", "1", "--workers", "1", "--validate",
                                                        str(held_out), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "held out" in printed and ", start: 2/2 trials survived" in printed and ", best: 2/2" in printed
    for name, config in (("start", None), ("best", out / "best.yaml")):
        card = json.loads((out / "validation" / name / "scorecard.json").read_text())
        assert [row["trial"] for row in card["trials"]] == ["nominal", "backward"]
        plain = folder / f"plain_{name}"
        assert main(["evaluate", "--suite", str(held_out), "--quiet", "--workers", "1", "--out", str(plain)]
                    + (["--config", str(config)] if config else [])) == 0
        expected = json.loads((plain / "scorecard.json").read_text())
        assert card["trials"] == expected["trials"], name
    page = (out / "validation" / "index.html").read_text()
    assert "start" in page and "best" in page and (out / "best.yaml").is_file()
