import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

from biped_drake import anthropometry, model

ROOT = Path(__file__).resolve().parent.parent


def test_segments_and_dofs(plant):
    massive = [plant.get_body(i).name() for i in plant.GetBodyIndices(plant.GetModelInstanceByName("biped"))
               if plant.get_body(i).default_mass() > 0]
    assert sorted(massive) == sorted(model.SEGMENT_NAMES)
    assert plant.num_positions() == 20 and plant.num_velocities() == 19
    assert plant.CalcTotalMass(plant.CreateDefaultContext()) == pytest.approx(anthropometry.BODY_MASS_KG)
    names = plant.GetPositionNames(add_model_instance_prefix=False)
    assert [n[:-2] for n in names[7:]] == list(model.JOINT_NAMES)
    assert len(model.JOINT_NAMES) == 13


def test_winter_mass_fractions_sum_to_one():
    legs = 2 * sum(anthropometry.MASS_FRACTION[s] for s in ("thigh", "shank", "foot"))
    assert legs + anthropometry.MASS_FRACTION["hat"] + anthropometry.MASS_FRACTION["pelvis"] == pytest.approx(1.0)


def test_feet_are_ellipsoids_and_stand_on_the_ground(plant):
    feet = model.foot_ellipsoids()
    for foot, (X_FG, axes) in feet.items():
        assert axes[0] > axes[1] > 0 and axes[2] > 0
        X_WF = plant.GetBodyByName(foot).EvalPoseInWorld(plant.CreateDefaultContext())
        low = model.ellipsoid_lowest_point(X_WF @ X_FG, axes)
        assert low[2] == pytest.approx(0.0, abs=1e-9)  # zero posture stands flat on z = 0


def test_left_mirrors_right(plant):
    context = plant.CreateDefaultContext()
    for joint in ("hip_adduction", "knee"):
        plant.GetJointByName(f"right_{joint}").set_angle(context, 0.3)
        plant.GetJointByName(f"left_{joint}").set_angle(context, 0.3)
    p_r = plant.GetBodyByName("right_foot").EvalPoseInWorld(context).translation()
    p_l = plant.GetBodyByName("left_foot").EvalPoseInWorld(context).translation()
    np.testing.assert_allclose(p_r * [1, -1, 1], p_l, atol=1e-12)
    assert p_r[1] > -anthropometry.HIP_HALF_WIDTH_M  # adduction moved the right foot toward the midline


def test_sign_conventions(plant):
    context = plant.CreateDefaultContext()
    foot0 = plant.GetBodyByName("right_foot").EvalPoseInWorld(context).translation()
    plant.GetJointByName("right_hip_flexion").set_angle(context, 0.3)
    assert plant.GetBodyByName("right_foot").EvalPoseInWorld(context).translation()[0] > foot0[0] + 0.1
    plant.GetJointByName("right_hip_flexion").set_angle(context, 0.0)
    plant.GetJointByName("right_knee").set_angle(context, 0.5)
    assert plant.GetBodyByName("right_foot").EvalPoseInWorld(context).translation()[0] < foot0[0] - 0.1


def test_distal_inertia_of_ankle_by_hand(plant):
    seg = anthropometry.segments()["right_foot"]
    c = np.array(seg.p_com)
    by_hand = seg.inertia_diag[1] + seg.mass_kg * (c[0] ** 2 + c[2] ** 2)
    assert model.distal_inertia(plant, plant.CreateDefaultContext(), "right_ankle") == pytest.approx(by_hand)


def test_committed_sdf_matches_generator(tmp_path):
    out = tmp_path / "biped.sdf"
    subprocess.run([sys.executable, str(ROOT / "scripts" / "generate_model.py"), "--out", str(out)], check=True)
    assert out.read_text() == (ROOT / "models" / "biped.sdf").read_text()


def test_every_package_is_listed_for_the_wheel():
    """setuptools copies a package pyproject.toml does not list only as data, with a warning."""
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(init.parent.relative_to(ROOT).parts) for init in (ROOT / "biped_drake").rglob("__init__.py")}
    assert found <= listed


def test_installed_wheel_finds_the_model(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)],
                   check=True)
    (wheel,) = tmp_path.glob("biped_drake-*.whl")
    target = tmp_path / "site"
    with zipfile.ZipFile(wheel) as z:
        z.extractall(target)
    # Every shipped controller's package and its defaults' YAML are in the wheel too, and are
    # read from it (not from the source tree an editable install maps).
    code = ("import inspect; from biped_drake import control, model; p = model.model_path(); print(p); "
            "assert p.is_file(); print(*(inspect.getfile(control.resolve_factory(name)) for name in control.SHIPPED))")
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env={"PYTHONPATH": str(target)},
                            capture_output=True, text=True, check=True)
    model_file, factories = result.stdout.splitlines()
    assert all(path.startswith(str(target)) for path in [model_file, *factories.split()])


@pytest.mark.parametrize("angle", [0.0, 0.3, np.pi / 2])
def test_ellipsoid_lowest_point_by_hand(angle):
    from pydrake.math import RigidTransform, RotationMatrix

    a, b, c = 0.13, 0.05, 0.035
    X = RigidTransform(RotationMatrix.MakeYRotation(angle), [1.0, 2.0, 0.5])
    p = model.ellipsoid_lowest_point(X, np.array([a, b, c]))
    assert p[2] == pytest.approx(0.5 - np.hypot(a * np.sin(angle), c * np.cos(angle)))
    assert p[1] == pytest.approx(2.0)


def _adducted(plant, angle):
    """Positions of the standing pose with both hips adducted by `angle` (rad)."""
    context = plant.CreateDefaultContext()
    for side in model.SIDES:
        plant.GetJointByName(f"{side}_hip_adduction").set_angle(context, angle)
    return context, plant.GetPositions(context)


@pytest.mark.parametrize("angle", [0.05, 0.08])
def test_leg_overlaps_of_feet_crossing_by_hand(plant, angle):
    """Both hips adducted alike put the feet mirror images across the midline y = 0: they
    overlap by twice how far the right foot's ellipsoid reaches past it, its centre's y plus
    its extent along y, sqrt(sum_k (R_1k a_k)^2) for its rotation R and semi-axes a (while
    the overlap is shallow: deeper, moving them apart vertically is the shorter way)."""
    context, q = _adducted(plant, angle)
    X_FG, axes = model.foot_ellipsoids()["right_foot"]
    X_WG = plant.GetBodyByName("right_foot").EvalPoseInWorld(context) @ X_FG
    reach = X_WG.translation()[1] + np.sqrt(np.sum((X_WG.rotation().matrix()[1] * axes) ** 2))
    assert reach > 0  # the feet do cross at these angles
    depth = model.leg_overlaps(q[None], segments=("foot",))
    assert depth == pytest.approx([2 * reach], rel=1e-3)
    assert model.leg_overlaps(q[None]) >= depth  # the shanks count too


def test_legs_apart_do_not_overlap(plant):
    """Standing, or the feet just short of the midline: no overlap; the thighs, left out by
    default, count only when asked."""
    standing = model.leg_overlaps(np.array([_adducted(plant, 0.0)[1], _adducted(plant, 0.03)[1]]))
    np.testing.assert_array_equal(standing, [0.0, 0.0])
    # The right thigh 0.3 rad forward, both adducted 0.1: the thighs meet, the shanks and feet do not.
    context, _ = _adducted(plant, 0.1)
    plant.GetJointByName("right_hip_flexion").set_angle(context, 0.3)
    thighs = plant.GetPositions(context)[None]
    assert model.leg_overlaps(thighs)[0] == 0.0 and model.leg_overlaps(thighs, segments=("thigh",))[0] > 0.005


def test_foot_headings_turn_with_the_hips_rotation(plant):
    """Legs straight, the hip's rotation axis is vertical: an internal rotation of 0.3 rad
    turns the right foot's toes 0.3 rad toward +y (the midline) and the left's 0.3 toward -y."""
    context = plant.CreateDefaultContext()
    for side in model.SIDES:
        plant.GetJointByName(f"{side}_hip_rotation").set_angle(context, 0.3)
    rotations, _ = model.segment_poses(np.array([plant.GetPositions(plant.CreateDefaultContext()),
                                                 plant.GetPositions(context)]))
    headings = model.foot_headings(rotations)
    np.testing.assert_allclose(headings["right_foot"], [0.0, 0.3], atol=1e-12)
    np.testing.assert_allclose(headings["left_foot"], [0.0, -0.3], atol=1e-12)
