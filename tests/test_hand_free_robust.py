"""scripts/hand_free/robust.yaml and its search (docs/hand_free.md, "A robust walker")."""

import dataclasses
from pathlib import Path

import pytest

from biped_drake import evaluate, objective, run, search_space
from biped_drake.config import dump_scenario, load_scenario, with_field
from biped_drake.controllers.simbicon.params import gait_at, load_params

ROOT = Path(__file__).resolve().parent.parent
HAND_FREE = ROOT / "scripts" / "hand_free"
SEARCH = HAND_FREE / "robust_search"


@pytest.fixture(scope="module")
def start():
    return load_scenario(SEARCH / "start.yaml")


@pytest.fixture(scope="module")
def space(start):
    return search_space.load_space(SEARCH / "space.yaml", start)  # checks the start is inside it


def test_the_start_is_the_speeds_walker_at_09_as_one_gait_on_4_cm_meshes(start):
    speeds = load_scenario(HAND_FREE / "speeds.yaml")
    at_09 = dataclasses.replace(gait_at(load_params(speeds.controller.params), 0.9), gaits=[], speed_target=0.9)
    ours, theirs = dataclasses.asdict(load_params(start.controller.params)), dataclasses.asdict(at_09)
    assert ours.keys() == theirs.keys()
    assert all(ours[k] == pytest.approx(theirs[k], rel=1e-8) if isinstance(ours[k], float) else ours[k] == theirs[k]
               for k in ours), {k: (ours[k], theirs[k]) for k in ours if ours[k] != theirs[k]}
    assert start.contact.hydroelastic_resolution_hint == 0.04
    assert dump_scenario(dataclasses.replace(start, contact=speeds.contact, controller=speeds.controller)) == \
        dump_scenario(speeds)


def test_the_walker_is_the_start_but_for_the_searched_params(start, space):
    walker = load_scenario(HAND_FREE / "robust.yaml")
    searched = [d.path for d in space.parameters]
    moved = start
    for path in searched:
        moved = with_field(moved, path, walker.controller.params[path.rsplit(".", 1)[1]])
    assert dump_scenario(moved) == dump_scenario(walker)
    for d in space.parameters:  # inside the space's bounds
        assert d.lower <= walker.controller.params[d.path.rsplit(".", 1)[1]] <= d.upper, d.path


def test_the_search_never_saw_a_trial_of_the_shipped_suites():
    def changes(suite):
        return {(repr(t.disturbances), repr(t.ground)) for t in suite.trials if t.name != "nominal"}

    searched = changes(evaluate.load_suite(SEARCH / "suite.yaml"))
    assert len(searched) == 6 and objective.load_objective(SEARCH / "objective.yaml").terms
    for shipped in (evaluate.load_suite(), evaluate.load_suite(ROOT / "scripts" / "heldout_suite.yaml")):
        assert not changes(shipped) & searched


def test_it_walks_its_start_with_no_hand():
    scenario = dataclasses.replace(load_scenario(HAND_FREE / "robust.yaml"), duration=3.0)
    result = run.simulate(scenario)
    assert not result.metrics["fell"] and not result.log["hat_wrench"].any()
