"""scripts/contact_mesh.py: the legs' hydroelastic meshes against their ellipsoids, and a
foot's yaw grip against Coulomb's law."""

import dataclasses
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

from biped_drake import load_scenario, model

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("contact_mesh", ROOT / "scripts" / "contact_mesh.py")
contact_mesh = importlib.util.module_from_spec(spec)
spec.loader.exec_module(contact_mesh)

FOOT_WEIGHT = 1.0875 * 9.81  # N, the model's foot
LOAD = 750.0  # N on top of it
ANKLE_TO_CENTRE = 0.05  # m: the foot ellipsoid's centre lies this far forward of the ankle
REACH = ANKLE_TO_CENTRE + 0.133  # m: the farthest a point of the foot lies from the ankle's axis


@pytest.fixture(scope="module")
def scenario():
    return load_scenario()


def with_friction(scenario, friction):
    return dataclasses.replace(scenario, contact=dataclasses.replace(scenario.contact, friction=friction))


def test_a_flat_foots_grip_is_coulombs(scenario):
    """Σ p·A·r ≥ |Σ p·A·r⃗| = N·(the centre of pressure's distance from the axis, the foot's
    centre flat) and ≤ N·REACH; the foot turns once the moment passes μ·Σ p·A·r (SAP's
    regularised friction lets it creep a little later)."""
    mu, weight = scenario.contact.friction, LOAD + FOOT_WEIGHT
    coulomb, holds = contact_mesh.yaw_grip(scenario, 0.08, 0.0, LOAD)
    assert 0.99 * mu * weight * ANKLE_TO_CENTRE < coulomb < mu * weight * REACH
    assert coulomb <= holds < 1.25 * coulomb


def test_the_grip_is_proportional_to_friction_and_none_without_it(scenario):
    coulomb, holds = contact_mesh.yaw_grip(scenario, 0.08, 0.0, LOAD)
    half_coulomb, half_holds = contact_mesh.yaw_grip(with_friction(scenario, scenario.contact.friction / 2), 0.08,
                                                     0.0, LOAD)
    assert half_coulomb == pytest.approx(coulomb / 2, rel=0.02) and half_holds == pytest.approx(holds / 2, rel=0.1)
    assert contact_mesh.yaw_grip(with_friction(scenario, 0.0), 0.08, 0.0, LOAD)[1] <= 1.0


def test_the_mesh_size_moves_the_surface_not_the_grip(scenario):
    """A face's centroid lies inside the ellipsoid by about a chord's sagitta, h²/(8R): a
    quarter of it at half the mesh size. The grip stays what Coulomb gives."""
    axes = model.collision_ellipsoids()["right_shank"][1]
    depths = [contact_mesh.inside_depth(axes, h, scenario.contact.hydroelastic_modulus) for h in (0.08, 0.04, 0.02)]
    assert 0 < depths[2] < depths[1] < depths[0] < min(axes)
    assert 2.5 < depths[1] / depths[2] < 5
    coarse, fine = (contact_mesh.yaw_grip(scenario, h, 0.0, LOAD)[0] for h in (0.08, 0.04))
    assert fine == pytest.approx(coarse, rel=0.02)


@pytest.mark.parametrize("args, needle", [(["--loads", "0"], "--loads must be positive, got 0"),
                                          (["--resolutions", "-0.1"], "--resolutions must be positive, got -0.1"),
                                          (["--pitches", "90"], "--pitches must be within ±60°, got 90"),
                                          (["--config", "missing.yaml"], "missing.yaml")])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, args, needle):
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, str(ROOT / "scripts" / "contact_mesh.py"), *args, "--out", str(out)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.strip().splitlines() == [result.stderr.strip()] and needle in result.stderr
    assert not out.exists()
