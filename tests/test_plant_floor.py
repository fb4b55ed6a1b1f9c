"""scripts/plant_floor.py: the walk's plant driven by its Python systems' forces replayed
is the walk, and the HAT's wrench enters as Jᵀ·F."""

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.tree import MultibodyForces

from biped_drake import load_scenario

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("plant_floor", ROOT / "scripts" / "plant_floor.py")
plant_floor = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plant_floor)


@pytest.fixture(scope="module")
def logged():
    """0.5 s of the default walk: (scenario, the WalkingDiagram, the HAT's wrench per sample
    as generalized forces, and times, x, forces and damping as logged_forces gives them)."""
    scenario = load_scenario()
    scenario.duration = 0.5
    per_step, walk, context = plant_floor.timed_walk(scenario, log=True)
    assert per_step > 0
    hat_generalized = plant_floor.hat_generalized_forces(walk, walk.state_logger.FindLog(context).data().T,
                                                         walk.loggers["hat_wrench"].FindLog(context).data().T)
    return (scenario, walk, hat_generalized, *plant_floor.logged_forces(walk, context, scenario))


def test_the_replayed_forces_step_the_walk_again(logged):
    """Replayed open loop, in one segment or in segments each from the walk's state, the
    same steps to round-off (measured: 1e-12 m); the walk's errors grow tenfold every 0.1 s."""
    scenario, _, hat_generalized, times, x, forces, damping = logged
    assert len(times) == 101
    for segment in (100, 20):
        _, gap = plant_floor.replay(scenario, times, x, forces, damping, segment)
        assert gap < 1e-9
    # The empty Python systems add zeros: the same steps.
    _, gap = plant_floor.replay(scenario, times, x, forces, damping, 20, empty=plant_floor.WALK_PYTHON_CALLBACKS)
    assert gap < 1e-9
    # Without the HAT's wrench it is another walk (measured: 0.33 m apart after 0.5 s).
    _, gap = plant_floor.replay(scenario, times, x, forces - hat_generalized, damping, 100)
    assert gap > 1e-3


def test_the_hats_wrench_is_a_force_and_a_moment_on_the_floating_base(logged):
    """The floating base's velocities are the pelvis's [ω; v] in world, so Jᵀ·F puts a
    force F at the centre of mass on its translations as F, and on its rotations as
    (p_Cm − p_pelvis) × F; a moment M goes to its rotations as M, and to the lumbar's
    joints, which lie between the pelvis and the HAT, as its parts along their axes."""
    _, walk, _, _, x, _, _ = logged
    plant = walk.plant
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, x[0])
    arm = plant.CalcCenterOfMassPositionInWorld(context) - plant.GetBodyByName("pelvis").EvalPoseInWorld(
        context).translation()
    force = np.array([3.0, -10.0, 2.0])
    tau = plant_floor.hat_generalized_forces(walk, x[:1], np.concatenate([np.zeros(3), force])[None, :])[0]
    np.testing.assert_allclose(tau[3:6], force, atol=1e-9)
    np.testing.assert_allclose(tau[:3], np.cross(arm, force), atol=1e-9)
    moment = np.array([1.0, 2.0, -3.0])
    tau = plant_floor.hat_generalized_forces(walk, x[:1], np.concatenate([moment, np.zeros(3)])[None, :])[0]
    np.testing.assert_allclose(tau[:3], moment, atol=1e-9)
    np.testing.assert_allclose(tau[3:6], 0.0, atol=1e-9)
    assert np.abs(tau[6:9]).max() > 0.1


def test_the_hats_wrench_is_the_generalized_force_drake_applies(logged):
    """At a sample of the walk with the HAT tilted (where a frame error would show), Jᵀ·F
    is what the plant makes of the same force on the HAT at the centre of mass."""
    _, walk, _, _, x, _, _ = logged
    plant = walk.plant
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, x[60])
    X_WH = plant.GetBodyByName("hat").EvalPoseInWorld(context)
    # Tilted 0.6°, with the centre of mass about 5 mm from the HAT's origin: the point in
    # the wrong frame would move the moments by about 1e-3 N·m, far past the tolerance.
    assert np.degrees(np.arccos((np.trace(X_WH.rotation().matrix()) - 1) / 2)) > 0.5
    wrench = np.array([4.0, -7.0, 2.5, 30.0, -12.0, 5.0])
    forces = MultibodyForces(plant)
    p_HoCm_W = plant.CalcCenterOfMassPositionInWorld(context) - X_WH.translation()
    plant.GetBodyByName("hat").AddInForce(context, p_HoCm_W, SpatialForce(wrench[:3], wrench[3:]),
                                          plant.world_frame(), forces)
    np.testing.assert_allclose(plant_floor.hat_generalized_forces(walk, x[60:61], wrench[None, :])[0],
                               plant.CalcGeneralizedForces(context, forces), atol=1e-9)


SEGMENT = "--segment must be between the plant's step, 0.005 s, and --duration, got"


@pytest.mark.parametrize("flags, message", [
    (["--duration", "0.003"], "--duration must be at least the plant's step, 0.005 s, got 0.003"),
    (["--repeats", "0"], "--repeats must be >= 1, got 0"),
    (["--duration", "1", "--segment", "2"], f"{SEGMENT} 2"),
    (["--segment", "0.002"], f"{SEGMENT} 0.002"),
])
def test_bad_arguments_are_one_line_errors(flags, message):
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "plant_floor.py"), *flags], capture_output=True,
                         text=True)
    assert run.returncode == 2
    assert run.stderr.strip() == f"plant_floor.py: error: {message}"


def test_the_empty_python_systems_are_evaluated_at_every_step(logged):
    """Each empty system is in the forces' Adder, so the plant's step evaluates it: a count
    of its calls over a replay is the replay's steps."""
    scenario, _, _, times, x, forces, damping = logged
    calls = []
    original = plant_floor.EmptyPythonSystem._calc
    plant_floor.EmptyPythonSystem._calc = lambda self, context, output: (calls.append(id(self)),
                                                                         original(self, context, output))
    try:
        plant_floor.replay(scenario, times, x, forces, damping, 100, empty=2)
    finally:
        plant_floor.EmptyPythonSystem._calc = original
    assert len(set(calls)) == 2 and len(calls) >= 2 * (len(times) - 1)
