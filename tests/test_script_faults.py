"""A catalogue of bad input and faults beside the CLI: scripts/check_walk.py (biped_drake.walk_checks),
scripts/balance_report.py, `python -m biped_drake.gym` and BipedWalkingEnv.step. Each ends in one line
on stderr naming what is wrong, exit status 2 (a walk that fails its checks: 1), no traceback, and
nothing already written lost."""

import dataclasses
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from biped_drake import load_scenario, run, walk_checks
from child_processes import popen_hearing_ctrl_c

ROOT = Path(__file__).resolve().parent.parent
CHECK_WALK = ROOT / "scripts" / "check_walk.py"
BALANCE_REPORT = ROOT / "scripts" / "balance_report.py"


def run_python(*args, timeout=60):
    return subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, timeout=timeout,
                          cwd=ROOT)


def assert_one_clean_line(result, needle):
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("biped-drake: error:"), result.stderr
    assert needle in lines[0], lines[0]
    assert "Traceback" not in result.stderr


def listing(folder: Path):
    """{relative path: bytes} of everything under `folder` (folders as b"")."""
    return {str(p.relative_to(folder)): b"" if p.is_dir() else p.read_bytes() for p in folder.rglob("*")}


# ---------------------------------------------------------------- check_walk


@pytest.fixture(scope="module")
def short_log(tmp_path_factory):
    """The arrays of a 1 s walk's log (no complete gait cycle) and the log.npz holding them."""
    result = run.simulate(dataclasses.replace(load_scenario(), duration=1.0))
    path = tmp_path_factory.mktemp("walk") / "log.npz"
    np.savez_compressed(path, **result.log)
    return result.log, path


def without(*keys):
    return lambda log: {key: value for key, value in log.items() if key not in keys}


def replaced(key, change):
    return lambda log: {**log, key: change(log[key])}


def scaled_quaternion(scale):
    def scale_q(q):
        q = q.copy()
        q[:, :4] *= scale  # pelvis_qw .. pelvis_qz
        return q
    return scale_q


def nan_after_half(q):
    q = q.copy()
    q[len(q) // 2:] = np.nan
    return q


BROKEN_LOGS = {  # the short walk's arrays -> a log's arrays, and the needle of its error
    "no right foot force": (without("right_foot_force"), "the log has no right_foot_force"),
    "no left foot force nor HAT wrench": (without("left_foot_force", "hat_wrench"), "no left_foot_force, hat_wrench"),
    "no times": (without("t"), "the log has no t ("),
    "no positions": (without("q"), "the log has no q ("),
    "no position names": (without("position_names"), "the log has no position_names"),
    "positions of another model": (replaced("position_names", lambda names: names[::-1]), "position_names"),
    "position names as numbers": (replaced("position_names", lambda names: np.arange(len(names))), "position_names"),
    "no samples": (lambda log: {k: v[:0] if k in ("t", "q") else v for k, v in log.items()}, "t must be a non-empty"),
    "times as a table": (replaced("t", lambda t: t[:, None]), "t must be a non-empty series"),
    "times as text": (replaced("t", lambda t: t.astype(str)), "the log's t is not numeric"),
    "wrench of 3 columns": (replaced("hat_wrench", lambda w: w[:, :3]), "hat_wrench has shape"),
    "forces one sample short": (replaced("left_foot_force", lambda f: f[:-1]), "left_foot_force has shape"),
    "positions of one joint too few": (replaced("q", lambda q: q[:, :-1]), "the log's q has shape"),
    "NaN positions": (replaced("q", nan_after_half), "the log's q holds NaN or inf"),
    "a shrunk quaternion": (replaced("q", scaled_quaternion(0.9)), "pelvis quaternion (pelvis_qw .. pelvis_qz) is 0.9"),
    "a zero quaternion": (replaced("q", scaled_quaternion(0.0)), "is 0 to 0 long: a walk's grows from 1"),
    "a quaternion 20 long": (replaced("q", scaled_quaternion(20.0)), "not past 10"),
    "infinite force": (replaced("right_foot_force", lambda f: f + np.inf), "right_foot_force holds NaN or inf"),
    "ground normal of 2 entries": (replaced("ground_normal", lambda n: n[:2]), "ground_normal has shape"),
    "schedule period of 2 entries": (replaced("schedule_period", lambda p: np.array([p, p])),
                                     "schedule_period has shape"),
    "schedule period of 0 s": (replaced("schedule_period", lambda p: np.array(0.0)), "schedule_period must be > 0 s"),
}


def write_npy(path):
    with open(path, "wb") as f:
        np.save(f, np.arange(3.0))


def write_truncated_npz(path):
    np.savez(path, t=np.arange(1000.0))
    path.write_bytes(path.read_bytes()[:-40])  # into the zip's central directory


def write_damaged_npz(path):
    np.savez(path, t=np.arange(1000.0))
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF  # inside t's data: the member's CRC no longer matches
    path.write_bytes(bytes(data))


BAD_FILES = {  # writes the file at the path given (or nothing), and the needle of its error
    "missing file": (lambda path: None, "No such file or directory"),
    "folder": (lambda path: path.mkdir(), "is not a file"),
    "empty file": (lambda path: path.write_bytes(b""), "is not an .npz file"),
    "text file": (lambda path: path.write_text("t,q\n0.0,1.0\n"), "is not an .npz file"),
    "a lone .npy array": (write_npy, "is not an .npz file"),
    "npz with a pickled object array": (lambda path: np.savez(path, t=np.array([{"t": 1}], dtype=object)),
                                        "allow_pickle=False"),
    "truncated npz": (write_truncated_npz, "is not an .npz file"),
    "damaged npz": (write_damaged_npz, "is a damaged .npz file"),
}

BAD_ARGUMENTS = {
    "negative stride count": (["--min-strides", "-5"], "--min-strides must be >= 1, got -5"),
    "zero stride count": (["--min-strides", "0"], "--min-strides must be >= 1"),
    "NaN duration": (["--duration", "nan"], "--duration must be a positive number, got nan"),
    "infinite duration": (["--duration", "inf"], "--duration must be a positive number, got inf"),
    "zero duration": (["--duration", "0"], "--duration must be a positive number"),
    "negative duration": (["--duration", "-1"], "--duration must be a positive number"),
    "zero period": (["--period", "0"], "--period must be a positive number, got 0"),
    "NaN period": (["--period", "nan"], "--period must be a positive number"),
}


def check_walk_in_process(capfd, *args):
    """walk_checks.main as the script runs it, with stdout and stderr read at the file descriptors."""
    returncode = walk_checks.main([str(a) for a in args])
    out, err = capfd.readouterr()
    return subprocess.CompletedProcess(args, returncode, out, err)


@pytest.mark.parametrize("case", sorted(BROKEN_LOGS))
def test_broken_log(case, short_log, tmp_path, capfd):
    make, needle = BROKEN_LOGS[case]
    path = tmp_path / "log.npz"
    np.savez(path, **make(short_log[0]))
    assert_one_clean_line(check_walk_in_process(capfd, path, "--duration", "1"), needle)


def test_a_grown_quaternion_is_checked_as_the_unit_one(short_log, tmp_path, capfd):
    """The discrete step lengthens the quaternion (Drake #14800); the checks normalize it."""
    reports = []
    for scale in (1.0, 1.14):
        path = tmp_path / f"log_{scale}.npz"
        np.savez(path, **replaced("q", scaled_quaternion(scale))(short_log[0]))
        reports.append(check_walk_in_process(capfd, path, "--duration", "1"))
    assert reports[0].stderr == reports[1].stderr == ""
    assert reports[0].stdout.replace("log_1.0", "") == reports[1].stdout.replace("log_1.14", "")


def test_the_cycle_is_checked_against_the_walks_own_schedule(short_log, tmp_path, capfd):
    assert float(short_log[0]["schedule_period"]) == 1.85  # the shipped schedule's
    path = tmp_path / "log.npz"
    np.savez(path, **replaced("schedule_period", lambda p: np.array(1.0))(short_log[0]))
    assert "mean cycle 1 ± 0.05 s" in check_walk_in_process(capfd, path, "--duration", "1").stdout
    assert "mean cycle 1.2 ± 0.05 s" in check_walk_in_process(capfd, path, "--duration", "1", "--period", "1.2").stdout
    np.savez(path, **without("schedule_period")(short_log[0]))  # a log from before it was logged
    assert "mean cycle 1.85 ± 0.05 s" in check_walk_in_process(capfd, path, "--duration", "1").stdout
    assert float(short_log[0]["schedule_played"]) == 1.0


def test_a_walk_on_its_controllers_own_clock_is_held_to_a_steady_cycle(short_log, tmp_path, capfd):
    """schedule_played 0 (a controller that keeps its own clock): the cycle check is the
    CV of its cycle times, whatever its mean; --period still asks a mean cycle."""
    from biped_drake import walk_checks

    path = tmp_path / "log.npz"
    np.savez(path, **replaced("schedule_played", lambda p: np.array(0.0))(short_log[0]))
    report = check_walk_in_process(capfd, path, "--duration", "1").stdout
    assert "its own cycle steady: CV <= 5 %" in report and "mean cycle" not in report
    assert "mean cycle 1.2 ± 0.05 s" in check_walk_in_process(capfd, path, "--duration", "1", "--period", "1.2").stdout
    log = dict(np.load(path))
    gait = walk_checks.whole_gait(log)
    for sd, passed in ((0.04 * 0.7, True), (0.06 * 0.7, False)):
        gait["summary"]["cycle_time_s"] = {"mean": 0.7, "sd": sd, "count": 10}
        (check,) = [c for c in walk_checks.checks(log, 1, 1.0, gait=gait) if c[0].startswith("its own cycle")]
        assert check[1] is passed and check[2] == f"{100 * sd / 0.7:.2f} % of 0.7000 s"


def test_legs_that_pass_through_each_other_fail_their_check(short_log):
    """The walk's contact lets the legs cross; the replay does not: its last sample's joints
    straight but both hips adducted 0.08 rad put the feet 68.8 mm into each other
    (tests/test_model.py works it out by hand)."""
    from biped_drake import walk_checks

    log, _ = short_log
    label = "the legs do not pass through each other: shanks and feet overlap at most 5 mm"
    (before,) = [c for c in walk_checks.checks(log, 1, 1.0) if c[0] == label]
    assert before[1] and before[2] == "deepest overlap 0.0 mm"
    names = list(log["position_names"])
    q = log["q"].copy()
    q[-1, names.index("lumbar_extension_q"):] = 0.0
    q[-1, [names.index(f"{side}_hip_adduction_q") for side in ("right", "left")]] = 0.08
    (after,) = [c for c in walk_checks.checks({**log, "q": q}, 1, 1.0) if c[0] == label]
    assert not after[1] and after[2] == "deepest overlap 68.8 mm"


def test_a_foot_that_spins_on_the_ground_fails_its_check(short_log):
    from biped_drake import walk_checks

    log, _ = short_log
    gait = walk_checks.whole_gait(log)
    label = "a foot on the ground turns at most 20° about the vertical (after 3 s)"
    for turn, passed in ((20.0, True), (20.5, False)):
        gait["summary"]["stance_foot_turn_deg"] = turn
        (check,) = [c for c in walk_checks.checks(log, 1, 1.0, gait=gait) if c[0] == label]
        assert check[1] is passed and check[2] == f"most {turn:.1f}° in a stance"


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_log_file(case, tmp_path, capfd):
    write, needle = BAD_FILES[case]
    path = tmp_path / "log.npz"
    write(path)
    assert_one_clean_line(check_walk_in_process(capfd, path), needle)


@pytest.mark.parametrize("case", sorted(BAD_ARGUMENTS))
def test_bad_check_arguments(case, short_log, capfd):
    args, needle = BAD_ARGUMENTS[case]
    assert_one_clean_line(check_walk_in_process(capfd, short_log[1], *args), needle)


def test_a_log_without_a_complete_cycle_fails_its_checks(short_log):
    result = run_python(CHECK_WALK, short_log[1], "--duration", "1")
    assert result.returncode == 1 and result.stderr == "", result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == 13 and lines[0].startswith("PASS  logged 1 s")
    assert [line for line in lines if "no complete cycle" in line] == [
        "FAIL  mean cycle 1.85 ± 0.05 s: no complete cycle", "FAIL  mean stride >= 0.6 m: no complete cycle",
        "FAIL  stride CV <= 10 %: no complete cycle"]


def test_the_script_and_the_module_say_one_line(short_log, tmp_path):
    path = tmp_path / "log.npz"
    np.savez(path, **BROKEN_LOGS["no right foot force"][0](short_log[0]))
    assert_one_clean_line(run_python(CHECK_WALK, path), "the log has no right_foot_force")
    assert_one_clean_line(run_python("-m", "biped_drake.walk_checks", short_log[1], "--min-strides", "-5"),
                          "--min-strides must be >= 1")


# ---------------------------------------------------------------- balance_report


BAD_BALANCE_DURATIONS = {
    "zero": ("0", "--duration must be a positive number"),
    "NaN": ("nan", "--duration must be a positive number"),
    "past the scenario's limit": ("1e12", "duration must be in"),
}


@pytest.mark.parametrize("case", sorted(BAD_BALANCE_DURATIONS))
def test_a_bad_balance_duration_fails_before_the_walks(case, tmp_path):
    duration, needle = BAD_BALANCE_DURATIONS[case]
    start = time.perf_counter()
    assert_one_clean_line(run_python(BALANCE_REPORT, "--duration", duration, "--out", tmp_path / "out"), needle)
    assert time.perf_counter() - start < 15.0  # two walks would take far longer
    assert listing(tmp_path) == {}


def test_balance_out_naming_a_file_is_refused_and_kept(tmp_path):
    blocker = tmp_path / "report"
    blocker.write_bytes(b"an earlier report \x00\xff")
    before = listing(tmp_path)
    start = time.perf_counter()
    assert_one_clean_line(run_python(BALANCE_REPORT, "--out", blocker), "is a file")  # at the default 100 s
    assert time.perf_counter() - start < 15.0
    assert_one_clean_line(run_python(BALANCE_REPORT, "--duration", "1", "--out", blocker / "inside"), "output folder")
    assert listing(tmp_path) == before


def test_ctrl_c_during_the_balance_walks(tmp_path):
    out = tmp_path / "out"
    with popen_hearing_ctrl_c([sys.executable, str(BALANCE_REPORT), "--duration", "60", "--out", str(out)], cwd=ROOT,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        deadline = time.monotonic() + 30.0
        while not any(tmp_path.iterdir()) and time.monotonic() < deadline:  # the output folder's lock: walking
            time.sleep(0.05)
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        _, stderr = p.communicate(timeout=30)
    assert p.returncode == 130 and "Traceback" not in stderr
    assert len(stderr.strip().splitlines()) == 1 and stderr.startswith("biped-drake: interrupted")
    assert listing(tmp_path) == {}


# ---------------------------------------------------------------- gym


@pytest.mark.parametrize("text, needle", [
    ("gym:\n  action_mode: torque\n", "gym.action_mode must be one of setpoint, raw, got 'torque'"),
    (None, "config file not found"),
])
def test_gym_layout_of_a_bad_config_is_one_line(text, needle, tmp_path):
    pytest.importorskip("gymnasium")
    config = tmp_path / "bad.yaml"
    if text is not None:
        config.write_text(text)
    assert_one_clean_line(run_python("-m", "biped_drake.gym", "--config", config), needle)


@pytest.fixture(scope="module")
def env():
    pytest.importorskip("gymnasium")
    from biped_drake.gym.env import BipedWalkingEnv

    return BipedWalkingEnv()


def with_entry(value, index=5):
    def make(shape):
        action = np.zeros(shape)
        action[index] = value
        return action

    return make


BAD_ACTIONS = {  # the action space's shape -> an action, and the needle of its ValueError
    "three numbers": (lambda shape: [0.0, 0.0, 0.0], "action must have shape (26,), got (3,)"),
    "one entry too many": (lambda shape: np.zeros(shape[0] + 1), "got (27,)"),
    "a row": (lambda shape: np.zeros((1, *shape)), "got (1, 26)"),
    "a number": (lambda shape: 0.0, "got ()"),
    "None": (lambda shape: None, "action must have shape (26,)"),
    "words": (lambda shape: ["zero"] * shape[0], "action must be 26 numbers, got ['zero'"),
    "a dict": (lambda shape: {"knee": 1.0}, "action must be 26 numbers"),
    "NaN": (with_entry(np.nan), "action must be finite, got nan for "),
    "infinity": (with_entry(-np.inf, index=0), "action must be finite, got -inf for "),
}


@pytest.mark.parametrize("case", sorted(BAD_ACTIONS))
def test_a_bad_action_is_refused_before_the_simulator(case, env):
    make, needle = BAD_ACTIONS[case]
    env.reset(seed=0)
    with pytest.raises(ValueError) as error:
        env.step(make(env.action_space.shape))
    assert needle in str(error.value) and "\n" not in str(error.value)
    assert env.simulator.get_context().get_time() == 0.0


def test_finite_actions_beyond_the_bounds_still_step(env):
    env.reset(seed=0)
    beyond = list(2.0 * env.action_space.high + 1.0)  # a list, as today: converted, not clipped here
    assert env.step(beyond)[4]["time"] == pytest.approx(env.time_step)


def test_a_generator_writes_its_own_file_and_no_other(tmp_path):
    from biped_drake.outputs import OutputError, write_generated

    text = "# Written by a generator\nvalue: 1\n"
    path = tmp_path / "made.yaml"
    write_generated(path, text)  # where no file is
    write_generated(path, text.replace("1", "2"))  # over its own
    assert path.read_text() == "# Written by a generator\nvalue: 2\n"
    mine = tmp_path / "mine.yaml"
    mine.write_text("my notes\n")
    for target in (mine, tmp_path):
        with pytest.raises(OutputError, match="is not a file this generator wrote; not overwritten"):
            write_generated(target, text)
    assert mine.read_text() == "my notes\n"
