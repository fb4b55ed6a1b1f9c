"""scripts/plant_floor.py: the walk's plant driven by its Python systems' forces replayed
is the walk, and the HAT's wrench enters as Jᵀ·F."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from biped_drake import load_scenario
from biped_drake.diagram import build_diagram

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("plant_floor", ROOT / "scripts" / "plant_floor.py")
plant_floor = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plant_floor)


def test_the_replayed_forces_step_the_walk_again():
    """0.5 s of the default walk replayed open loop in one segment: the same steps to
    round-off (its errors grow tenfold every 0.1 s; from 1e-16, under 1e-9 m here)."""
    scenario = load_scenario()
    scenario.duration = 0.5
    per_step, times, x, forces, damping = plant_floor.logged_walk(scenario)
    assert per_step > 0 and len(times) == 101
    _, gap = plant_floor.replay(scenario, times, x, forces, damping, segment=len(times) - 1)
    assert gap < 1e-6
    # Without the HAT's wrench the replay is another walk.
    hat = plant_floor.hat_generalized_forces(build_diagram(scenario), x, np.zeros((len(x), 6)))
    assert not hat.any()


def test_the_hats_wrench_is_a_force_and_a_moment_on_the_floating_base():
    """The floating base's velocities are the pelvis's [ω; v] in world, so Jᵀ·F puts a
    force F at the centre of mass on its translations as F, and on its rotations as
    (p_Cm − p_pelvis) × F; a moment M goes to its rotations as M."""
    walk = build_diagram(load_scenario())
    x = walk.initial_state[None, :]
    plant = walk.plant
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, x[0])
    arm = plant.CalcCenterOfMassPositionInWorld(context) - plant.GetBodyByName("pelvis").EvalPoseInWorld(
        context).translation()
    force = np.array([3.0, -10.0, 2.0])
    tau = plant_floor.hat_generalized_forces(walk, x, np.concatenate([np.zeros(3), force])[None, :])[0]
    np.testing.assert_allclose(tau[3:6], force, atol=1e-9)
    np.testing.assert_allclose(tau[:3], np.cross(arm, force), atol=1e-9)
    moment = np.array([1.0, 2.0, -3.0])
    tau = plant_floor.hat_generalized_forces(walk, x, np.concatenate([moment, np.zeros(3)])[None, :])[0]
    np.testing.assert_allclose(tau[:3], moment, atol=1e-9)
    np.testing.assert_allclose(tau[3:6], 0.0, atol=1e-9)
    # The HAT's joints between the pelvis and the HAT take the moment too: the lumbar's three.
    assert np.abs(tau[6:9]).max() > 0.1


@pytest.mark.parametrize("flags, message", [
    (["--duration", "0"], "--duration must be > 0, got 0"),
    (["--repeats", "0"], "--repeats must be >= 1, got 0"),
    (["--duration", "1", "--segment", "2"], "--segment must be > 0 and <= --duration, got 2"),
])
def test_bad_arguments_are_one_line_errors(flags, message):
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "plant_floor.py"), *flags], capture_output=True,
                         text=True)
    assert run.returncode == 2
    assert run.stderr.strip() == f"plant_floor.py: error: {message}"
