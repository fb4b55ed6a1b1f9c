"""A catalogue of bad inputs and faults, tried as a new user would: each ends in one line
on stderr naming what is wrong, exit status 2, no traceback, and an output folder that
held an earlier run left byte for byte as it was."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from biped_drake import outputs
from biped_drake.cli import main

BAD_CONFIGS = {
    "unclosed brace": ("plant: {time_step: 0.0025\n", "not valid YAML"),
    "tab indent": ("contact:\n\tfriction: 1\n", "not valid YAML"),
    "section as a list": ("contact: [1, 2]\n", "contact: expected a mapping"),
    "text for a number": ('contact:\n  friction: "high"\n', "contact.friction: expected a number"),
    "misspelled key": ("durration: 3\n", "unknown field 'durration'"),
    "misspelled nested key": ("hat_controller:\n  rotation_kpp: 3\n", "hat_controller.rotation_kpp"),
    "word for duration": ("duration: soon\n", "duration"),
    "unknown solver": ("plant:\n  discrete_contact_approximation: sapp\n", "discrete_contact_approximation"),
    "unknown contact model": ("plant:\n  contact_model: magic\n", "plant.contact_model"),
    "negative penetration allowance": ("plant:\n  penetration_allowance: -1\n", "plant.penetration_allowance"),
    "infinite time step": ("plant:\n  time_step: .inf\n", "plant.time_step must be finite"),
    "tiny time step": ("plant:\n  time_step: 1.0e-7\n", "plant.time_step must be in"),
    "huge time step": ("plant:\n  time_step: 1.0\n", "plant.time_step must be in"),
    "infinite block level": ("actuation:\n  dofs:\n    knee:\n      flexor: [{start_percent: 0, end_percent: 50, "
                             "level: .inf}]\n", "actuation.dofs.knee.flexor[0].level must be finite"),
    "negative block level": ("actuation:\n  dofs:\n    knee:\n      flexor: [{start_percent: 0, end_percent: 50, "
                             "level: -3}]\n", "level must be >= 0"),
    "block edge past 100 %": ("actuation:\n  dofs:\n    knee:\n      flexor: [{start_percent: 0, end_percent: 150, "
                              "level: 3}]\n", "block edges"),
    "infinite stiffness constant": ("actuation:\n  dofs:\n    knee: {flexor_c: .inf}\n",
                                    "knee.flexor_c must be finite"),
    "negative stiffness constant": ("actuation:\n  dofs:\n    knee: {flexor_c: -1.0}\n", "stiffness constant"),
    "unknown actuated joint": ("actuation:\n  dofs:\n    elbow: {flexor_c: 1.0}\n", "elbow"),
    "tiny period": ("actuation:\n  period: 1.0e-6\n", "actuation.period must be in"),
    "infinite period": ("actuation:\n  period: .inf\n", "actuation.period must be finite"),
    "left offset of a cycle": ("actuation:\n  left_phase_offset: 1.2\n", "left_phase_offset"),
    "infinite damping ratio": ("actuation:\n  damping_ratio: .inf\n", "damping_ratio must be finite"),
    "infinite contact stiffness": ("contact:\n  point_stiffness: .inf\n", "contact.point_stiffness must be finite"),
    "infinite friction": ("contact:\n  friction: .inf\n", "contact.friction must be finite"),
    "zero friction": ("contact:\n  friction: 0\n", "contact.friction must be > 0"),
    "negative slab": ("contact:\n  hydroelastic_slab_thickness: -0.1\n", "hydroelastic_slab_thickness"),
    "unknown compliant side": ("contact:\n  hydroelastic_compliant_side: both\n", "hydroelastic_compliant_side"),
    "unknown passive joint": ("passive:\n  dofs:\n    elbow: {a1: 1, k1: 1, a2: 1, k2: -1}\n", "elbow"),
    "passive k1 negative": ("passive:\n  dofs:\n    knee: {a1: 1, k1: -1, a2: 1, k2: -1}\n", "k1 > 0"),
    "hysteresis of 150 %": ("passive:\n  hysteresis_fraction: 1.5\n", "hysteresis_fraction"),
    "NaN initial angle": ("initial_state:\n  joint_angles: {right_knee: .nan}\n", "right_knee must be finite"),
    "unknown initial joint": ("initial_state:\n  joint_angles: {right_elbow: 0.1}\n", "right_elbow"),
    "initial angle of 10 rad": ("initial_state:\n  joint_angles: {right_knee: 10}\n", "right_knee must be in"),
    "sample rate above the step rate": ("log:\n  sample_rate: 10000\n", "log.sample_rate must be in"),
    "infinite sample rate": ("log:\n  sample_rate: .inf\n", "log.sample_rate must be finite"),
    "duration of 30000 years": ("duration: 1.0e12\n", "duration must be in"),
    "negative HAT tilt": ("fall:\n  max_hat_tilt: -10\n", "fall.max_hat_tilt"),
    "negative HAT gain": ("hat_controller:\n  rotation_kp: -5\n", "hat_controller.rotation_kp"),
    "two reference angles": ("hat_controller:\n  reference_rpy: [0, 0]\n", "reference_rpy needs 3"),
    "push on an unknown body": ("disturbances:\n  - !Push {body: arm, force: [100, 0, 0], start_time: 1}\n",
                                "unknown body 'arm'"),
    "push with no force": ("disturbances:\n  - !Push {body: pelvis, start_time: 1}\n", "a push needs a force"),
    "push with time and event": ("disturbances:\n  - !Push {force: [1, 0, 0], start_time: 1, cycle: 2}\n",
                                 "either start_time"),
    "negative payload": ("disturbances:\n  - !Payload {body: hat, mass: -5}\n", "mass must be > 0"),
    "slope of 45 deg": ("disturbances:\n  - !Ground {pitch_deg: 45}\n", "pitch_deg must be within"),
    "unknown disturbance": ("disturbances:\n  - !Shove {force: [1, 0, 0]}\n", "needs a tag"),
    "unknown log output": ("log:\n  outputs: [hat_wrench, foot_forces, torque]\n", "torque"),
    "log without what the metrics read": ("log:\n  outputs: [activation, hat_wrench]\n", "foot_forces"),
    "implicit damping below half": ("numerics:\n  implicit_damping_fraction: 0.3\n", "implicit_damping_fraction"),
    "controller params as a list": ("controller:\n  params: [1, 2]\n", "controller.params"),
    "unknown gym action mode": ("gym:\n  action_mode: torque\n", "gym.action_mode must be one of setpoint, raw"),
    "negative control period": ("gym:\n  control_period: -0.02\n", "gym.control_period must be > 0"),
    "word for a reward weight": ("gym:\n  progress_weight: lots\n", "gym.progress_weight: expected a number"),
}

WALK = ["walk", "--duration", "0.3", "--no-replay", "--quiet"]
BAD_ARGUMENTS = {
    "missing config": (WALK + ["--config", "/nonexistent/scenario.yaml"], "config file not found"),
    "config is a folder": (WALK + ["--config", "/tmp"], "config file not found"),
    "zero duration": (["walk", "--duration", "0", "--quiet"], "--duration must be a positive number"),
    "negative duration": (["walk", "--duration", "-2", "--quiet"], "--duration must be a positive number"),
    "NaN duration": (["walk", "--duration", "nan", "--quiet"], "--duration must be a positive number"),
    "empty output name": (WALK + ["--out", ""], "output folder name is empty"),
    "sweep scheduler not a URL": (["sweep", "--scheduler", "notaurl", "--quiet"], "tcp://HOST:PORT"),
    "sweep repeated levels": (["sweep", "--levels", "165,165", "--quiet"], "levels repeat"),
    "sweep empty level": (["sweep", "--levels", "165,,2", "--quiet"], "none empty"),
    "sweep word level": (["sweep", "--levels", "165,abc", "--quiet"], "comma-separated numbers"),
    "sweep infinite level": (["sweep", "--parameter", "contact.point_stiffness", "--levels", "2e5,inf", "--quiet"],
                             "finite"),
    "sweep over duration": (["sweep", "--parameter", "duration", "--levels", "1,3", "--quiet"], "--duration"),
    "sweep unknown parameter": (["sweep", "--parameter", "hat_controller.gain", "--quiet"], "hat_controller.gain"),
    "sweep zero workers": (["sweep", "--workers", "0", "--quiet"], "--workers must be in [1, "),
    "tune population of one": (["tune", "--popsize", "1", "--quiet"], "--popsize must be >= 2"),
    "tune NaN duration": (["tune", "--duration", "nan", "--quiet"], "--duration must be a positive number"),
    "unknown controller module": (WALK + ["--controller", "no_such_module:make"], "cannot import 'no_such_module'"),
    "controller without a function": (WALK + ["--controller", "biped_drake.control:nothing"], "no function"),
    "evaluate missing suite": (["evaluate", "--suite", "/nonexistent/suite.yaml", "--quiet"], "suite file not found"),
    "design missing file": (["design", "--design", "/nonexistent.yaml", "--quiet"], "design file not found"),
    "design zero blocks": (["design", "--blocks", "0", "--quiet"], "--blocks must be >= 1"),
}


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "biped_drake.cli", *args], capture_output=True, text=True, cwd=cwd)


def snapshot(folder: Path):
    """{relative path: bytes} of everything in `folder` and beside it (staging, temporaries)."""
    out = {str(p.relative_to(folder.parent)): p.read_bytes() for p in folder.parent.rglob("*") if p.is_file()}
    out.update({str(p.relative_to(folder.parent)) + "/": b"" for p in folder.parent.rglob("*") if p.is_dir()})
    return out


@pytest.fixture(scope="module")
def earlier_run(tmp_path_factory):
    """A folder holding a complete earlier walk."""
    folder = tmp_path_factory.mktemp("earlier") / "run"
    assert main(["walk", "--duration", "0.3", "--out", str(folder), "--quiet"]) == 0
    return folder


@pytest.fixture
def run_folder(earlier_run, tmp_path):
    import shutil

    folder = tmp_path / "box" / "run"
    shutil.copytree(earlier_run, folder)
    return folder


def assert_one_clean_line(result, needle):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("biped-drake: error:"), result.stderr
    assert needle in lines[0], lines[0]
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize("case", sorted(BAD_CONFIGS))
def test_bad_config(case, run_folder, tmp_path):
    text, needle = BAD_CONFIGS[case]
    config = tmp_path / "bad.yaml"
    config.write_text(text)
    before = snapshot(run_folder)
    assert_one_clean_line(run_cli(*WALK, "--config", str(config), "--out", str(run_folder)), needle)
    assert snapshot(run_folder) == before


@pytest.mark.parametrize("case", sorted(BAD_ARGUMENTS))
def test_bad_arguments(case, run_folder):
    args, needle = BAD_ARGUMENTS[case]
    before = snapshot(run_folder)
    if "--out" not in args:
        args = [*args, "--out", str(run_folder)]
    assert_one_clean_line(run_cli(*args, cwd=run_folder.parent), needle)
    assert snapshot(run_folder) == before


def test_catalogue_is_large_enough():
    assert len(BAD_CONFIGS) + len(BAD_ARGUMENTS) >= 40


def test_output_path_that_is_a_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("keep me")
    assert_one_clean_line(run_cli(*WALK, "--out", str(blocker)), "is a file")
    assert_one_clean_line(run_cli(*WALK, "--out", str(blocker / "o")), "output folder")
    assert blocker.read_text() == "keep me"


def test_design_out_is_an_existing_folder(run_folder):
    before = snapshot(run_folder)
    assert_one_clean_line(run_cli("design", "--out", str(run_folder), "--quiet"), "must name a YAML file")
    assert snapshot(run_folder) == before


def test_closed_stdout_is_one_line(tmp_path):
    with subprocess.Popen([sys.executable, "-m", "biped_drake.cli", *WALK[:-1], "--out", str(tmp_path / "o")],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        p.stdout.close()  # as `| head -c0` does
        stderr = p.stderr.read()
    errors = [line for line in stderr.splitlines() if line.startswith("biped-drake:")]  # beside the progress bar
    assert p.returncode == 2 and "Traceback" not in stderr and len(errors) == 1
    assert (tmp_path / "o" / "log.npz").is_file()  # the outputs were written before the summary


# ---------------------------------------------------------------- faults


def test_interrupt_during_the_write_leaves_the_earlier_run(run_folder, monkeypatch):
    before = snapshot(run_folder)
    real = outputs.write_walk

    def write_then_sigterm(result, staging):
        real(result, staging)  # every file written to staging, then the signal arrives
        os.kill(os.getpid(), signal.SIGTERM)

    monkeypatch.setattr(outputs, "write_walk", write_then_sigterm)
    assert main(["walk", "--duration", "0.2", "--no-replay", "--quiet", "--out", str(run_folder)]) == 130
    assert snapshot(run_folder) == before


def test_sigterm_during_the_simulation(run_folder):
    before = snapshot(run_folder)
    p = subprocess.Popen([sys.executable, "-m", "biped_drake.cli", "walk", "--duration", "60", "--no-replay",
                          "--quiet", "--out", str(run_folder)], stderr=subprocess.PIPE, text=True)
    time.sleep(4.0)
    p.send_signal(signal.SIGTERM)
    _, stderr = p.communicate(timeout=30)
    assert p.returncode == 130 and "Traceback" not in stderr
    assert snapshot(run_folder) == before


def test_a_new_run_replaces_every_file_of_the_old(run_folder):
    assert (run_folder / "replay.html").exists()
    assert main(["walk", "--duration", "0.2", "--no-replay", "--quiet", "--out", str(run_folder)]) == 0
    assert not (run_folder / "replay.html").exists()  # no stale replay beside the new log
    assert not [p for p in run_folder.parent.iterdir() if p.name.startswith(".")]


def test_a_folder_held_by_another_run_is_refused(run_folder):
    before = snapshot(run_folder)
    with outputs.OutputFolder(run_folder):
        result = run_cli(*WALK, "--out", str(run_folder))
        after = {k: v for k, v in snapshot(run_folder).items() if ".lock" not in k}
    assert_one_clean_line(result, "being written by another run")
    assert after == before


def test_a_run_that_cannot_write_keeps_its_outputs(tmp_path, monkeypatch, capsys):
    def refuse(*args, dir=None, **kwargs):
        if dir is not None:
            raise PermissionError(13, "Permission denied")
        return real(*args, **kwargs)

    real = outputs.tempfile.mkdtemp
    monkeypatch.setattr(outputs.tempfile, "mkdtemp", refuse)
    out = tmp_path / "o"
    assert main(["walk", "--duration", "0.2", "--no-replay", "--quiet", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Permission denied" in err and "kept in" in err
    kept = Path(err.split("kept in ")[1])
    assert (kept / "log.npz").is_file() and (kept / "metrics.json").is_file()
    assert not out.exists()


def test_sigterm_to_a_sweep_leaves_no_worker(tmp_path):
    p = subprocess.Popen([sys.executable, "-m", "biped_drake.cli", "sweep", "--levels", "150,180", "--duration", "60",
                          "--workers", "2", "--quiet", "--out", str(tmp_path / "s")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    children = []
    for _ in range(100):  # wait for the pool's workers to start
        time.sleep(0.1)
        children = [int(c) for t in Path(f"/proc/{p.pid}/task").iterdir()
                    for c in (t / "children").read_text().split()]
        if len(children) >= 2:
            break
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    _, stderr = p.communicate(timeout=30)
    assert p.returncode == 130 and "Traceback" not in stderr
    time.sleep(0.5)
    alive = [c for c in children
             if Path(f"/proc/{c}").exists() and "Z" not in Path(f"/proc/{c}/stat").read_text().split()[2]]
    assert children and not alive
    assert not (tmp_path / "s").exists()
