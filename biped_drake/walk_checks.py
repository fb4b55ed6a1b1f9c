"""Checks a walk's log against the walking criteria, from log.npz and the SDF alone.

    python -m biped_drake.walk_checks out/walk/log.npz [--min-strides 53] [--duration 100]
    python scripts/check_walk.py out/walk/log.npz        (the same)

Replays q through models/biped.sdf's collision geometry: no fall, only the feet more
than 5 mm into the ground, no shank or foot more than 5 mm into the other leg's (unless
`contact.legs_collide`, the walk's contact lets them pass), no foot turning more than 20° about the vertical in a
stance after 3 s (a foot that spins in place), a foot within 5 mm of the ground at every instant after 3 s (heights
along the logged ground normal, so a sloped walk is judged on its slope), the stride
count, cycle time, stride length and its variation, forward progress, lateral drift,
and a HAT that never propels on average. A check on the cycles of a log without a
complete cycle fails. Exits 0 if every check passes, 1 if any fails, and 2, with one
line on stderr, if the arguments or the log are unusable.
"""

import argparse
import functools
import math
import os
import sys
import zipfile
import zlib

import numpy as np

from biped_drake import anthropometry, gait_metrics, model
from biped_drake.cli import closed_stdout

# The time series that `gait_metrics.analyze` and the checks read, with the shape of one
# sample; q's sample is the model's positions, named by position_names.
SAMPLE_SHAPES = {"t": (), "right_foot_force": (3,), "left_foot_force": (3,), "hat_wrench": (6,)}
REQUIRED_KEYS = (*SAMPLE_SHAPES, "q", "position_names")
NO_CYCLE = "no complete cycle"
# The replay's bounds on what the walk's contact lets happen: a shank or foot this far (m)
# into the other leg's, a foot turning this far (deg) about the vertical in one stance.
LEG_OVERLAP_M = 0.005
STANCE_FOOT_TURN_DEG = 20.0


class LogError(ValueError):
    """A log that cannot be checked; the message says what is wrong with it."""


@functools.cache
def model_position_names():
    """The SDF's position names in the plant's order: the columns of a log's q."""
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(0.0)
    model.add_biped(plant)
    plant.Finalize()
    return plant.GetPositionNames(add_model_instance_prefix=False)


# ---------------------------------------------------------------- walking with little help

# The bars of a 100 s walk that leans little on the HAT controller and walks like a person
# (docs/shipped_controllers.md, "The balance controller"): (label, its value in a walk's
# gait summary, lowest, highest; None: no bound on that side).
WALKING_BARS = (
    ("HAT sagittal moment RMS <= 20 N·m", lambda s: s["hat_effort_rms"]["moment_y"]["mean"], None, 20.0),
    ("HAT frontal moment RMS <= 10 N·m", lambda s: s["hat_effort_rms"]["moment_x"]["mean"], None, 10.0),
    ("HAT forward force RMS <= 2 % BW", lambda s: s["hat_force_rms_percent_body_weight"]["x"], None, 2.0),
    ("HAT lateral force RMS <= 2 % BW", lambda s: s["hat_force_rms_percent_body_weight"]["y"], None, 2.0),
    ("|mean HAT Fx| <= 5 N", lambda s: s["hat_force_x_mean_N"], -5.0, 5.0),
    ("pelvic tilt mean 8-12 deg", lambda s: s["pelvic_tilt_mean_deg"]["mean"], 8.0, 12.0),
    ("pelvic tilt excursion <= 7 deg", lambda s: s["pelvic_tilt_excursion_deg"]["mean"], None, 7.0),
    ("RMS to normal hip <= 6 deg", lambda s: s["rms_to_normal_deg"]["hip"], None, 6.0),
    ("RMS to normal knee <= 8 deg", lambda s: s["rms_to_normal_deg"]["knee"], None, 8.0),
    ("RMS to normal ankle <= 5 deg", lambda s: s["rms_to_normal_deg"]["ankle"], None, 5.0),
)


def bar_fraction(value, low, high):
    """How far `value` goes toward a bar's edge, 1 at the edge (<= 1 meets the bar):
    value / high for a bar with no lower bound, |value - middle| / half its width for a
    band [low, high]."""
    if low is None:
        return value / high
    return abs(value - 0.5 * (low + high)) / (0.5 * (high - low))


def load_log(path):
    """The arrays of the log.npz at `path`, read without unpickling anything."""
    if os.path.exists(path) and not os.path.isfile(path):  # a folder, a device, a pipe
        raise LogError(f"{path} is not a file")
    try:
        with open(path, "rb") as f:
            if not zipfile.is_zipfile(f):
                raise LogError(f"{path} is not an .npz file")
            f.seek(0)
            with np.load(f, allow_pickle=False) as npz:
                log = {}
                for key in npz.files:
                    try:
                        log[key] = npz[key]
                    except ValueError as e:  # an object array, or a member that is no .npy
                        raise LogError(f"cannot read {key!r} of {path}: {e}") from None
                return log
    except OSError as e:
        raise LogError(f"cannot read {path}: {e.strerror or e}") from None
    except (zipfile.BadZipFile, zlib.error, EOFError) as e:
        raise LogError(f"{path} is a damaged .npz file: {e}") from None
    except MemoryError:
        raise LogError(f"{path} holds an array larger than this machine's memory") from None


def validate_log(log):
    """Raises LogError naming the first key of `log` that the checks cannot use."""
    missing = [key for key in REQUIRED_KEYS if key not in log]
    if missing:
        raise LogError(f"the log has no {', '.join(missing)} (needed by the checks)")
    names = log["position_names"]
    if names.ndim != 1 or [str(name) for name in names] != model_position_names():
        raise LogError("the log's position_names are not the positions of models/biped.sdf")
    t = log["t"]
    if t.ndim != 1 or len(t) == 0:
        raise LogError(f"the log's t must be a non-empty series of times, got shape {t.shape}")
    shapes = {key: (len(t), *sample) for key, sample in SAMPLE_SHAPES.items()}
    shapes["q"] = (len(t), len(names))
    if "ground_normal" in log:
        shapes["ground_normal"] = (3,)
    for key in ("schedule_period", "schedule_played"):
        if key in log:
            shapes[key] = ()
    for key, shape in shapes.items():
        if log[key].dtype.kind not in "iuf":
            raise LogError(f"the log's {key} is not numeric (dtype {log[key].dtype})")
        if log[key].shape != shape:
            raise LogError(f"the log's {key} has shape {log[key].shape}, expected {shape}")
        if not np.isfinite(log[key]).all():  # the replay's SetPositions refuses them
            raise LogError(f"the log's {key} holds NaN or inf")
    if "schedule_period" in log and not log["schedule_period"] > 0:
        raise LogError(f"the log's schedule_period must be > 0 s, got {log['schedule_period']}")
    norms = np.linalg.norm(log["q"][:, _quaternion_columns(names)].astype(float), axis=1)
    # The discrete step does not renormalize the quaternion (Drake issue #14800: every use
    # normalizes it first, and `checks` does too): each step's q + h·N(q)·v, with q·N(q)·v
    # = 0, makes it longer, by 14 % over 100 s of a brisk walk and faster as it grows (an
    # hour's walk may pass 2). A shorter one, or one far longer, was not written by a walk;
    # a longer one is still an orientation.
    if not np.all((norms > 1.0 - 1e-6) & (norms < QUATERNION_MOST_NORM)):
        raise LogError(f"the log's pelvis quaternion (pelvis_qw .. pelvis_qz) is {norms.min():.9g} to "
                       f"{norms.max():.9g} long: a walk's grows from 1, never shorter and not past "
                       f"{QUATERNION_MOST_NORM:g}")


QUATERNION_MOST_NORM = 10.0


def _quaternion_columns(names):
    return [i for i, name in enumerate(names) if str(name).startswith("pelvis_q")]


def _unit_quaternion(log):
    """`log` with its pelvis quaternion scaled to unit length, in double precision, as the
    replay through the model needs it."""
    q = np.array(log["q"], dtype=float)
    columns = _quaternion_columns(log["position_names"])
    q[:, columns] /= np.linalg.norm(q[:, columns], axis=1, keepdims=True)
    return {**log, "q": q}


def _cycle_check(name, value, passes, detail):
    """A check on a per-cycle value, which a log without a complete cycle lacks (None)."""
    if value is None:
        return name, False, NO_CYCLE
    return name, bool(passes(value)), detail(value)


def whole_gait(log):
    """The gait metrics of every cycle of a log that `validate_log` accepts, none skipped:
    what the checks judge."""
    return gait_metrics.analyze(_unit_quaternion(log), anthropometry.BODY_MASS_KG * 9.81, skip_cycles=0)


MIN_STRIDES = 53  # complete strides asked of 100 s: the paper's 54 cycles, the first one a start
PAPER_PERIOD_S = 1.85  # the cycle of a log from before the log kept its schedule's
CYCLE_TOLERANCE_S = 0.05
# A walk on a controller's own clock has no cycle to keep, only its own to hold steady: at
# most this CV of its cycle times (the schedule's ±0.05 s is 2.7 % of 1.85 s; the
# SIMBICON walk's own cycle varies by 1.5 %).
OWN_CYCLE_CV = 0.05


def plays_schedule(log):
    """Whether the walk kept its schedule's cycle (`schedule_played`; a log from before it
    was logged did)."""
    return bool(log["schedule_played"]) if "schedule_played" in log else True


def schedule_period(log):
    """The cycle (s) the walk's schedule played: the log's `schedule_period`, or the paper's
    1.85 s for a log from before it was logged."""
    return float(log["schedule_period"]) if "schedule_period" in log else PAPER_PERIOD_S


def failed_checks(log, duration):
    """The names of the checks a walk's log of `duration` s fails ("; "-joined, "none"), its
    strides asked pro rata to MIN_STRIDES in 100 s, its cycle its schedule's (or steady, on its own clock)."""
    min_strides = max(1, math.floor(MIN_STRIDES * duration / 100.0))
    return "; ".join(name for name, ok, _ in checks(log, min_strides, duration) if not ok) or "none"


def checks(log, min_strides, duration, gait=None, period=None):
    """[(check, passed, detail)] of a log that `validate_log` accepts; `gait`: its
    `whole_gait`, if already known; `period`: the mean cycle (s) the walk must keep, by
    default its schedule's (`schedule_period`); a walk on its controller's own clock
    (`plays_schedule`) is held to a steady cycle instead, unless `period` is given."""
    own_clock = period is None and not plays_schedule(log)
    period = schedule_period(log) if period is None else period
    g = whole_gait(log) if gait is None else gait
    s = g["summary"]
    cycles = s["cycle_time_s"]
    if own_clock:
        cycle = _cycle_check(f"its own cycle steady: CV <= {100 * OWN_CYCLE_CV:g} %",
                             cycles["sd"] / cycles["mean"] if cycles["count"] else None,
                             lambda v: v <= OWN_CYCLE_CV, lambda v: f"{100 * v:.2f} % of {cycles['mean']:.4f} s")
    else:
        cycle = _cycle_check(f"mean cycle {period:g} ± {CYCLE_TOLERANCE_S:g} s", cycles["mean"],
                             lambda v: abs(v - period) <= CYCLE_TOLERANCE_S, lambda v: f"{v:.4f} s")
    t = log["t"]
    names = list(log["position_names"])
    pelvis = log["q"][:, [names.index(f"pelvis_{axis}") for axis in "xyz"]]
    z = pelvis @ np.asarray(log.get("ground_normal", (0.0, 0.0, 1.0)))  # above the ground plane
    return [
        (f"logged {duration:g} s", t[-1] >= duration - 1e-9, f"{t[-1]:.2f} s logged"),
        ("no fall: pelvis above 60 % of its start", z.min() >= 0.6 * z[0], f"lowest {100 * z.min() / z[0]:.0f} %"),
        ("only the feet more than 5 mm into the ground", s["lowest_non_foot_point_m"] > -0.005,
         f"lowest other segment point {1000 * s['lowest_non_foot_point_m']:.1f} mm"),
        (f"the legs do not pass through each other: shanks and feet overlap at most {1000 * LEG_OVERLAP_M:g} mm",
         s["leg_overlap_m"] <= LEG_OVERLAP_M, f"deepest overlap {1000 * s['leg_overlap_m']:.1f} mm"),
        (f"a foot on the ground turns at most {STANCE_FOOT_TURN_DEG:g}° about the vertical (after 3 s)",
         s["stance_foot_turn_deg"] <= STANCE_FOOT_TURN_DEG, f"most {s['stance_foot_turn_deg']:.1f}° in a stance"),
        ("no flight phase after 3 s", s["flight_fraction_after_3s"] == 0.0,
         f"{100 * s['flight_fraction_after_3s']:.2f} % of samples with both feet above 5 mm"),
        (f"at least {min_strides} complete strides", g["strides"] >= min_strides, f"{g['strides']} strides"),
        cycle,
        _cycle_check("mean stride >= 0.6 m", s["stride_length_m"]["mean"], lambda v: v >= 0.6,
                     lambda v: f"{v:.3f} m"),
        _cycle_check("stride CV <= 10 %", s["stride_cv"], lambda v: v <= 0.10, lambda v: f"{100 * v:.2f} %"),
        ("forward progress >= 30 m", s["forward_progress_m"] >= 30.0, f"{s['forward_progress_m']:.1f} m"),
        ("lateral drift <= 0.5 m", s["lateral_drift_m"] <= 0.5, f"{s['lateral_drift_m']:.3f} m"),
        ("mean HAT x force <= 0", s["hat_force_x_mean_N"] <= 0.0, f"{s['hat_force_x_mean_N']:.2f} N"),
    ]


def add_arguments(parser):
    """Declares the check's arguments on `parser` (its own, or `biped-drake check`'s)."""
    parser.add_argument("log", help="log.npz of a walk")
    parser.add_argument("--min-strides", type=int, default=MIN_STRIDES,
                        help="complete strides the walk must take (>= 1)")
    parser.add_argument("--duration", type=float, default=100.0, help="s the log must cover")
    parser.add_argument("--period", type=float,
                        help="s, the mean cycle the walk must keep (default: its schedule's, 1.85 s for an older "
                             "log; a walk on its controller's own clock: a steady cycle)")


def _validate_arguments(args):
    if args.min_strides < 1:
        raise LogError(f"--min-strides must be >= 1, got {args.min_strides}")
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise LogError(f"--duration must be a positive number, got {args.duration}")
    if args.period is not None and not (math.isfinite(args.period) and args.period > 0):
        raise LogError(f"--period must be a positive number, got {args.period}")


def run(args) -> int:
    """Prints each check of `args.log`; returns 0 if all pass, 1 if any fails, and 2 after
    one line on stderr if the arguments or the log are unusable."""
    try:
        _validate_arguments(args)
        log = load_log(args.log)
        validate_log(log)
    except LogError as e:
        print(f"biped-drake: error: {e}", file=sys.stderr)
        return 2
    results = checks(log, args.min_strides, args.duration, period=args.period)
    for name, ok, detail in results:
        print(f"{'PASS' if ok else 'FAIL'}  {name}: {detail}")
    return 0 if all(ok for _, ok, _ in results) else 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(parser)
    args = parser.parse_args(argv)
    try:
        return run(args)
    except BrokenPipeError:
        return closed_stdout("every check")
    except KeyboardInterrupt:
        print("biped-drake: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
