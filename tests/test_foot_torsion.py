"""scripts/foot_torsion.py: the yaw moment a foot holds on the ground, against Coulomb's law."""

import dataclasses
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

from biped_drake import load_scenario

ROOT = Path(__file__).resolve().parent.parent
spec = importlib.util.spec_from_file_location("foot_torsion", ROOT / "scripts" / "foot_torsion.py")
foot_torsion = importlib.util.module_from_spec(spec)
spec.loader.exec_module(foot_torsion)

LOAD = 750.0  # N
# The farthest a point of the foot's ellipsoid lies from the ankle's vertical axis: its
# centre is 0.05 m forward of the ankle, its long semi-axis 0.133 m.
REACH = 0.05 + 0.133


@pytest.fixture(scope="module")
def contact():
    return load_scenario().contact


def test_the_grip_is_coulombs_proportional_to_friction_and_within_its_reach(contact):
    held = foot_torsion.yaw_capacity(contact, 0.08, 0.0, LOAD)
    half = foot_torsion.yaw_capacity(dataclasses.replace(contact, friction=contact.friction / 2), 0.08, 0.0, LOAD)
    assert 0.0 < held < contact.friction * LOAD * REACH
    assert half == pytest.approx(held / 2, rel=0.1)


def test_with_no_friction_the_foot_spins_at_the_first_moment(contact):
    assert foot_torsion.yaw_capacity(dataclasses.replace(contact, friction=0.0), 0.08, 0.0, LOAD) <= 1.0


def test_a_finer_mesh_holds_more(contact):
    coarse, fine = (foot_torsion.yaw_capacity(contact, mesh, 0.0, LOAD) for mesh in (0.08, 0.04))
    assert fine > 1.2 * coarse


@pytest.mark.parametrize("args, needle", [(["--loads", "0"], "--loads must be positive, got 0"),
                                          (["--resolutions", "-0.1"], "--resolutions must be positive, got -0.1"),
                                          (["--config", "missing.yaml"], "missing.yaml")])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, args, needle):
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, str(ROOT / "scripts" / "foot_torsion.py"), *args, "--out", str(out)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.strip().splitlines() == [result.stderr.strip()] and needle in result.stderr
    assert not out.exists()
