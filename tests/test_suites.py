"""The shipped suites (`evaluate.SHIPPED_SUITES`, by name or path) and the held-out suite
that judges a controller on trials no search over a shipped suite has seen."""

import fnmatch
import importlib.util
import itertools
import tomllib
from pathlib import Path

import pytest

from biped_drake import arguments, evaluate
from biped_drake.cli import main
from biped_drake.config import ConfigError, Push

ROOT = Path(__file__).resolve().parents[1]
HELD_OUT = ROOT / "scripts" / "heldout_suite.yaml"
spec = importlib.util.spec_from_file_location("four_way_suite", ROOT / "scripts" / "four_way_suite.py")
generator = importlib.util.module_from_spec(spec)
spec.loader.exec_module(generator)

DIRECTIONS = ("forward", "backward", "left", "right")
PHASES = (0.0, 25.0, 50.0, 75.0)
IMPULSES = (10.0, 20.0, 30.0, 45.0, 60.0, 80.0)


def pushes(suite):
    return [t for t in suite.trials if evaluate.push_impulses(t) is not None]


def test_four_way_suite_is_its_generators_output():
    assert evaluate.SHIPPED_SUITES["four_way"].read_text(encoding="utf-8") == generator.suite_text()


def test_four_way_suite_pushes_four_ways_at_four_phases():
    suite = evaluate.load_suite("four_way")
    assert suite.duration == 15.0 and len(suite.trials) == 1 + 4 * 4 * 6 + 8
    assert suite.trials[0].name == "nominal" and not suite.trials[0].disturbances
    tried = []
    for trial in pushes(suite):
        (push,) = trial.disturbances
        assert (push.body, push.duration, push.cycle, push.leg) == ("pelvis", 0.1, 4, "right"), trial.name
        assert push.percent in PHASES, trial.name
        direction, impulse = evaluate.push_impulses(trial)
        assert trial.name == f"push_{direction}_{impulse:g}Ns_at_{push.percent:g}pct"
        tried.append((direction, round(impulse, 9), push.percent))
    assert sorted(tried) == sorted(itertools.product(DIRECTIONS, IMPULSES, PHASES))
    # The rest are the default suite's trials other than its pushes, the same.
    rest = [t for t in suite.trials[1:] if evaluate.push_impulses(t) is None]
    assert rest == [t for t in evaluate.load_suite().trials[1:] if evaluate.push_impulses(t) is None]
    assert len(rest) == 8


def test_four_way_headline_covers_right():
    suite = evaluate.load_suite("four_way")
    # Everything survives but the push to the right of 45 N·s at 75 %.
    results = [{"trial": t.name, "ok": True,
                "row": {"survived": t.name != "push_right_45Ns_at_75pct", "push_applied": True}} for t in suite.trials]
    card = evaluate.scorecard(suite, results, None)
    assert card["largest_impulse_survived_N_s"] == {"forward": 80.0, "backward": 80.0, "left": 80.0, "right": 30.0}
    assert card["largest_impulse_tried_N_s"] == dict.fromkeys(DIRECTIONS, 80.0)
    assert "right 30 N·s" in evaluate.headline_text(card) and "left 80 N·s (all tried)" in evaluate.headline_text(card)


def test_held_out_trials_are_in_no_shipped_suite():
    held_out = evaluate.load_suite(HELD_OUT)
    shipped = [t for name in evaluate.SHIPPED_SUITES for t in evaluate.load_suite(name).trials]
    # The nominal walk, undisturbed on the scenario's ground, is every suite's reference.
    judged = [t for t in held_out.trials if t != evaluate.Trial(name=t.name)]
    assert len(judged) == len(held_out.trials) - 1 and len(judged) >= 40
    shipped_names = {t.name.lower() for t in shipped}
    for trial in judged:
        assert trial.name.lower() not in shipped_names, trial.name
        # The same disturbances and ground, under any name.
        assert not any(trial.disturbances == t.disturbances and trial.ground == t.ground for t in shipped), trial.name
    # Held-out pushes come at phases no shipped suite pushes at.
    shipped_phases = {d.percent for t in shipped for d in t.disturbances if isinstance(d, Push)}
    assert not shipped_phases & {d.percent for t in judged for d in t.disturbances if isinstance(d, Push)}


def test_a_shipped_suite_by_name_or_path(tmp_path, monkeypatch):
    assert evaluate.suite_path() == evaluate.suite_path("default") == evaluate.DEFAULT_SUITE
    assert evaluate.load_suite("four_way") == evaluate.load_suite(evaluate.SHIPPED_SUITES["four_way"])
    assert all(path.is_file() for path in evaluate.SHIPPED_SUITES.values())
    assert all(name in arguments.SUITE_HELP for name in evaluate.SHIPPED_SUITES)
    # A file of that name (no suffix) is still read as a path.
    monkeypatch.chdir(tmp_path)
    Path("four_way").write_text("duration: 3.0\ntrials:\n  - {name: nominal}\n")
    assert evaluate.load_suite("four_way").duration == 3.0
    assert evaluate.load_suite(Path("four_way")).duration == 3.0


@pytest.mark.parametrize("value", ["fourway", "Default", "suite"])
def test_an_unknown_shipped_suite_lists_the_shipped_names(value):
    with pytest.raises(ConfigError, match=f"suite '{value}': no such file, nor a shipped suite; "
                                          "shipped: default, four_way$"):
        evaluate.load_suite(value)


SPACE = 'parameters:\n  - {path: initial_state.forward_speed, lower: 0.2, upper: 1.0}\n'


@pytest.mark.parametrize("command", [
    ["evaluate", "--suite", "fourway"],
    ["optimize", "--preset", "robust", "--suite", "fourway"],
    ["optimize", "--preset", "robust", "--suite", "four_way", "--validate", "fourway"],
])
def test_an_unknown_shipped_suite_is_one_line(tmp_path, capsys, command):
    (tmp_path / "space.yaml").write_text(SPACE)
    space = ["--space", str(tmp_path / "space.yaml")] if command[0] == "optimize" else []
    assert main([*command, *space, "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "suite 'fourway'" in err and "shipped: default, four_way" in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("value, needle", [
    ("./four_way", "suite file not found: four_way"),  # a path: the shipped name is not what it means
    ("four_way/", "suite file not found: four_way"),
    ("", "suite '': the name is empty"),
])
def test_a_path_to_a_missing_file_is_no_shipped_name(tmp_path, capsys, monkeypatch, value, needle):
    monkeypatch.chdir(tmp_path)
    assert main(["evaluate", "--suite", value, "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not (tmp_path / "o").exists()


def test_the_shipped_suites_are_package_data():
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["biped_drake"]
    for path in evaluate.SHIPPED_SUITES.values():
        assert path.parent == ROOT / "biped_drake" and any(fnmatch.fnmatch(path.name, p) for p in patterns)
