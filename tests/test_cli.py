import json
import os
import re
import subprocess
import sys

import numpy as np
import pytest

from biped_drake.cli import main


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "biped_drake.cli", *args], capture_output=True, text=True)


def test_walk_writes_all_four_files_and_config_reproduces(tmp_path):
    out = tmp_path / "run"
    assert main(["walk", "--duration", "0.5", "--out", str(out), "--quiet"]) == 0
    for name in ("log.npz", "metrics.json", "config.yaml", "replay.html"):
        assert (out / name).stat().st_size > 0
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["simulated_s"] == pytest.approx(0.5)
    for key in ("wall_s", "realtime_factor", "fell", "fall_time_s"):
        assert key in metrics
    html = (out / "replay.html").read_text()
    assert "<html" in html.lower()
    # Self-contained: no script, style sheet or image is fetched from anywhere.
    assert not re.search(r"<(script|link|img)[^>]+(src|href)=[\"']?https?:", html)
    again = tmp_path / "again"
    assert main(["walk", "--config", str(out / "config.yaml"), "--out", str(again), "--quiet", "--no-replay"]) == 0
    a, b = np.load(out / "log.npz"), np.load(again / "log.npz")
    for key in a.files:
        np.testing.assert_array_equal(a[key], b[key])
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary left


def test_walk_with_a_named_controller_records_it(tmp_path):
    """--controller module:function drives the walk, config.yaml records it, and the
    recorded config reproduces the run."""
    (tmp_path / "myctl.py").write_text(
        "from pydrake.systems.framework import LeafSystem\n"
        "from biped_drake.control import controller_factory\n"
        "from biped_drake.diagram import actuated_joints\n\n"
        "@controller_factory\n"
        "class Doubled(LeafSystem):\n"
        "    def __init__(self, walker):\n"
        "        super().__init__()\n"
        "        n = 2 * walker.n\n"
        "        self._ff = self.DeclareVectorInputPort('feedforward_activation', n)\n"
        "        self.DeclareVectorOutputPort('activation', n,\n"
        "                                     lambda c, o: o.SetFromVector(2.0 * self._ff.Eval(c)))\n")
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    args = [sys.executable, "-m", "biped_drake.cli", "walk", "--duration", "0.3", "--no-replay", "--quiet"]
    first, again = tmp_path / "first", tmp_path / "again"
    done = subprocess.run([*args, "--controller", "myctl:Doubled", "--out", str(first)], capture_output=True,
                          text=True, env=env)
    assert done.returncode == 0, done.stderr
    assert "factory: myctl:Doubled" in (first / "config.yaml").read_text()
    done = subprocess.run([*args, "--config", str(first / "config.yaml"), "--out", str(again)], env=env)
    assert done.returncode == 0
    a, b = np.load(first / "log.npz"), np.load(again / "log.npz")
    np.testing.assert_array_equal(a["activation"], b["activation"])
    plain = tmp_path / "plain"
    assert main(["walk", "--duration", "0.3", "--no-replay", "--quiet", "--out", str(plain)]) == 0
    np.testing.assert_allclose(a["activation"], 2.0 * np.load(plain / "log.npz")["activation"])


def test_a_quiet_walk_prints_nothing(tmp_path):
    """No stray output: Drake's half-space warning for deformable contact had a cause
    (SceneGraph's default resolution hint on the ground), now removed."""
    done = run_cli("walk", "--duration", "0.2", "--no-replay", "--quiet", "--out", str(tmp_path / "o"))
    assert done.returncode == 0 and done.stderr == "" and done.stdout == ""


def test_the_dataclass_defaults_are_the_shipped_scenario():
    from biped_drake.config import Scenario, dump_scenario, load_scenario, validate

    validate(Scenario())
    assert dump_scenario(Scenario()) == dump_scenario(load_scenario())


def test_set_overrides_any_field_after_the_config(tmp_path):
    config = tmp_path / "c.yaml"
    config.write_text("hat_controller: {rotation_kp: 700}\nduration: 5\n")
    out = tmp_path / "o"
    assert main(["walk", "--config", str(config), "--set", "hat_controller.rotation_kp=500", "--set", "duration=0.2",
                 "--set", "actuation.dofs.knee.flexor[0].level=12.5", "--no-replay", "--quiet", "--out", str(out)]) == 0
    from biped_drake.config import load_scenario

    recorded = load_scenario(out / "config.yaml")
    assert recorded.hat_controller.rotation_kp == 500.0 and recorded.duration == 0.2
    assert recorded.actuation.dofs["knee"].flexor[0].level == 12.5


def test_every_subcommand_has_its_function():
    """A subcommand the parser knows but `commands.COMMANDS` does not would end in a KeyError."""
    import argparse

    from biped_drake import arguments, commands

    (sub,) = [a for a in arguments.parser()._actions if isinstance(a, argparse._SubParsersAction)]
    assert set(sub.choices) == set(commands.COMMANDS)
