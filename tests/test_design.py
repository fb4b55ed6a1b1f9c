import numpy as np
import pytest

from biped_drake import design
from biped_drake.passive import PassiveParams


def test_round_trip_block_to_setpoint_and_back(scenario):
    cfg = design.load_design_config()
    designed = design.design_pattern(cfg, scenario.passive, design.load_kinematics())
    for dof, d in designed.items():
        joint = dof if dof.startswith("lumbar") else f"right_{dof}"
        pp = PassiveParams.from_config(scenario.passive, joint_names=(joint,))
        m_f = np.array([b.level for b in d.pattern.flexor])
        m_e = np.array([b.level for b in d.pattern.extensor])
        theta, k = design.block_setpoints(m_f, m_e, d.pattern.flexor_c, d.pattern.extensor_c, pp)
        np.testing.assert_allclose(theta, d.theta_ref, atol=1e-7)
        np.testing.assert_allclose(k, d.stiffness, rtol=1e-9)
        m_f2, m_e2 = design.block_moments(theta, k, d.pattern.flexor_c, pp)
        np.testing.assert_allclose(np.c_[m_f2, m_e2], np.c_[m_f, m_e], rtol=1e-9)


def test_hip_extensor_terminal_stance_block_is_165(scenario):
    hip = scenario.actuation.dofs["hip_flexion"]
    block = next(b for b in hip.extensor if b.start_percent <= 40 < b.end_percent)
    assert block.level == pytest.approx(165.0, abs=1e-3)
    assert max(b.level for b in hip.extensor) == pytest.approx(165.0, abs=1e-3)


def test_shipped_default_is_the_documented_design(scenario):
    designed, _ = design.design_scenario(scenario, design.load_design_config(), design.load_kinematics())
    assert designed.actuation == scenario.actuation
    assert designed.initial_state == scenario.initial_state


def test_design_cli_writes_a_walkable_scenario(tmp_path):
    from biped_drake.cli import main
    from biped_drake.config import load_scenario

    out = tmp_path / "d.yaml"
    assert main(["design", "--blocks", "8", "--out", str(out), "--quiet"]) == 0
    s = load_scenario(out)
    assert len(s.actuation.dofs["knee"].flexor) == 8
    assert (tmp_path / "d_setpoints.csv").read_text().startswith("dof,block")


def test_tune_two_generations_is_seeded_and_reproducible(tmp_path):
    from biped_drake.cli import main

    args = ["tune", "--generations", "2", "--popsize", "2", "--workers", "2", "--duration", "0.3", "--quiet"]
    assert main([*args, "--seed", "3", "--out", str(tmp_path / "a")]) == 0
    assert main([*args, "--seed", "3", "--out", str(tmp_path / "b")]) == 0
    history = (tmp_path / "a" / "history.csv").read_text()
    assert history == (tmp_path / "b" / "history.csv").read_text()
    assert len(history.strip().splitlines()) == 1 + 2 * 2
    assert history.startswith("generation,candidate,score,walked_s")
    assert (tmp_path / "a" / "best.yaml").read_text() == (tmp_path / "b" / "best.yaml").read_text()
