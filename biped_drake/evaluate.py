"""A controller's scorecard: the scenario walked through a suite of disturbance trials.

A suite (`suite.yaml` ships the default) is a duration and a list of trials, each a name
and the disturbances it adds to the scenario. The trials run as a batch (`batch.py`: a
process pool or a Dask cluster, the same results); a trial that crashes is reported and
never loses the others. Per trial: survived, time to fall, distance, speed, stride mean
and CV, step asymmetry, HAT effort, positive actuator work per metre and cost of
transport, RMS difference from normal gait, and after a push the cycles until a stride is
back within ±3 % of the walk's own before it. The headline is the largest push impulse
survived in each direction, at every phase tried.
"""

import csv
import dataclasses as dc
import io
import math
import re
from pathlib import Path
from typing import List, Union

import numpy as np

from biped_drake.batch import run_jobs
from biped_drake.outputs import MANIFEST
from biped_drake.config import (ConfigError, Ground, Payload, Push, dump_scenario, load_scenario_text, overlay_yaml,
                                read_text, validate)

DEFAULT_SUITE = Path(__file__).with_name("suite.yaml")
GRAVITY = 9.81  # m/s²


@dc.dataclass
class Trial:
    name: str = ""
    disturbances: List[Union[Push, Payload, Ground]] = dc.field(default_factory=list)  # added to the scenario's


@dc.dataclass
class Suite:
    duration: float = 20.0  # s per trial
    trials: List[Trial] = dc.field(default_factory=list)


def load_suite(path=None) -> Suite:
    """The suite YAML at `path` (default: the shipped suite.yaml), checked like a scenario."""
    path = Path(path or DEFAULT_SUITE)
    suite = overlay_yaml(read_text(path, "suite file"), Suite, Suite(), str(path))
    if not suite.trials:
        raise ConfigError(f"{path}: the suite has no trials")
    names = [t.name for t in suite.trials]
    if not all(names) or len({n.lower() for n in names}) != len(names):
        raise ConfigError(f"{path}: every trial needs a name of its own")
    for name in names:
        check_trial_name(name, path)
    if not (math.isfinite(suite.duration) and suite.duration > 0):
        raise ConfigError(f"{path}: duration must be a positive number, got {suite.duration}")
    return suite


# A trial's name names the folder of its replay inside the output folder.
TRIAL_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]{0,99}$")
SCORECARD_FILES = ("scorecard.json", "scorecard.csv", "push_recovery.png", "index.html", MANIFEST)


def check_trial_name(name, where):
    """ConfigError unless `name` can name a folder beside the scorecard's files."""
    if not TRIAL_NAME.match(name) or ".." in name:
        raise ConfigError(f"{where}: trial name {name!r}: use 1-100 letters, digits, '.', '_', '+' or '-', starting "
                          "with a letter or digit, no '..' (it names the folder of the trial's replay)")
    if name.lower() in SCORECARD_FILES:
        raise ConfigError(f"{where}: trial name {name!r} is the name of a scorecard file")


def trial_scenario(scenario, trial: Trial, duration):
    """`scenario` with the trial's disturbances added, for `duration` s, validated."""
    out = dc.replace(scenario, duration=duration, disturbances=[*scenario.disturbances, *trial.disturbances])
    try:
        validate(out)
    except ConfigError as e:
        raise ConfigError(f"trial {trial.name!r}: {e}") from None
    return out


def positive_work(log):
    """Positive mechanical work of the actuators (J): ∫ Σ max(τ·ω, 0) dt over the log."""
    power = np.maximum(log["actuator_moment"] * log["v"], 0.0).sum(axis=1)
    return float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(log["t"])))


RECOVERY_BAND = 0.03  # a stride within ±3 % of the walk's own before the push has recovered
RECOVERY_REFERENCE_CYCLES = 2  # the walk's own stride: the mean of the last cycles before the push


def recovery_cycles(log, gait, band=RECOVERY_BAND):
    """Complete cycles after a push's start until a stride within ±band of the mean stride
    of the last RECOVERY_REFERENCE_CYCLES cycles that ended before it (the last ones: a
    controller may still be settling earlier). None: no push, no stride before it, or
    none back."""
    if "push_force" not in log or not np.any(log["push_force"]):
        return None
    t = log["t"]
    start = t[np.argmax(np.any(log["push_force"] != 0, axis=1))]
    ends = np.array([t[b] for _, b in gait["cycles"]])
    strides = np.asarray(gait["stride_length_m"])
    before, after = strides[ends < start], strides[ends >= start]
    if not len(before):
        return None
    back = np.flatnonzero(np.abs(after / before[-RECOVERY_REFERENCE_CYCLES:].mean() - 1.0) <= band)
    return int(back[0]) + 1 if len(back) else None


def trial_row(name, metrics, log, mass_kg):
    """One scorecard row from a run's metrics and log."""
    g = metrics["gait"]
    s = g["summary"]
    distance = s["forward_progress_m"]
    # A lean log (log.outputs without actuator_moment) has no work to report.
    work = positive_work(log) if "actuator_moment" in log else None
    moving = work is not None and distance > 0.1
    right, left = s["right_step_length_m"]["mean"], s["left_step_length_m"]["mean"]
    effort = s["hat_effort_rms"]
    return {
        "trial": name,
        "survived": not metrics["fell"],
        "time_to_fall_s": metrics["fall_time_s"],
        "distance_m": distance,
        "speed_m_per_s": s["speed_m_per_s"],
        "stride_mean_m": s["stride_length_m"]["mean"],
        "stride_cv": s["stride_cv"],
        "step_asymmetry_m": right - left if right is not None and left is not None else None,
        "push_recovery_cycles": recovery_cycles(log, g),
        # None without a push; False if a push never acted in full (it waited for a gait
        # event the walk never reached, or the trial ended first): no push survived.
        "push_applied": all(p["applied"] for p in metrics["pushes"]) if metrics["pushes"] else None,
        **{f"hat_{axis}_rms": effort[axis]["mean"] for axis in ("moment_x", "moment_y", "moment_z", "force_x",
                                                                 "force_y")},
        "hat_force_x_percent_bw": s["hat_force_rms_percent_body_weight"]["x"],
        "hat_force_y_percent_bw": s["hat_force_rms_percent_body_weight"]["y"],
        "positive_work_J_per_m": work / distance if moving else None,
        "cost_of_transport": work / (mass_kg * GRAVITY * distance) if moving else None,
        **{f"rms_to_normal_{k}_deg": v for k, v in s.get("rms_to_normal_deg", {}).items()},
    }


def run_trial(job):
    """Worker: (trial name, scenario YAML, replay) -> {"row": ..., "replay_html": ...}."""
    from biped_drake import run

    name, scenario_yaml, replay = job
    result = run.simulate(load_scenario_text(scenario_yaml), replay=replay)
    row = trial_row(name, result.metrics, result.log, result.metrics["total_mass_kg"])
    return {"row": row, "replay_html": result.replay_html}


def evaluate(scenario, suite: Suite, executor, *, replays=False, progress=None):
    """Runs every trial of `suite` on `executor`; returns the results in suite order, each
    {"trial", "ok", "row" | "error", "replay_html"}."""
    jobs = [(t.name, dump_scenario(trial_scenario(scenario, t, suite.duration)), replays) for t in suite.trials]
    results = run_jobs(executor, run_trial, jobs, progress=progress)
    return [{"trial": t.name, **r} for t, r in zip(suite.trials, results)]


def push_impulses(trial: Trial):
    """(direction, impulse N·s) of a trial's single push, or None: "forward" (+x),
    "backward" (-x), "left" (+y), "right" (-y), by its largest horizontal component."""
    pushes = [d for d in trial.disturbances if isinstance(d, Push)]
    if len(pushes) != 1:
        return None
    fx, fy, _ = pushes[0].force
    direction = ("forward" if fx > 0 else "backward") if abs(fx) >= abs(fy) else ("left" if fy > 0 else "right")
    return direction, float(math.hypot(fx, fy) * pushes[0].duration)


def _applied(result):
    """A trial's push acted (a crashed trial counts: it is a failure, not a push skipped)."""
    return not result["ok"] or result["row"]["push_applied"] is not False


def not_applied(suite: Suite, results):
    """Names of the push trials whose push never acted in full: left out of the headline."""
    return [t.name for t, r in zip(suite.trials, results) if push_impulses(t) is not None and not _applied(r)]


def headline(suite: Suite, results):
    """{direction: largest impulse (N·s) survived at every phase tried, or 0}: every push
    trial of that direction and impulse survived, and every smaller one too (pushes on
    any body: a suite that pushes two bodies pools them). Only pushes that acted count."""
    survived = {}
    for trial, r in zip(suite.trials, results):
        push = push_impulses(trial)
        if push is not None and _applied(r):
            survived.setdefault(push[0], {}).setdefault(push[1], []).append(bool(r["ok"] and r["row"]["survived"]))
    out = {}
    for direction, by_impulse in survived.items():
        best = 0.0
        for impulse in sorted(by_impulse):
            if not all(by_impulse[impulse]):
                break
            best = impulse
        out[direction] = best
    return out


def impulses_tried(suite: Suite, results):
    """{direction: the largest push impulse (N·s) the suite tried that acted}: a headline
    equal to it is a lower bound, the suite's reach."""
    out = {}
    for trial, r in zip(suite.trials, results):
        push = push_impulses(trial)
        if push is not None and _applied(r):
            out[push[0]] = max(out.get(push[0], 0.0), push[1])
    return out


def headline_text(card, separator=", "):
    """The headline in words: "forward 30 N·s", "(all tried)" where the suite goes no
    higher, and how many pushes never acted."""
    tried = card["largest_impulse_tried_N_s"]
    parts = [f"{d} {v:g} N·s" + (" (all tried)" if v > 0 and v >= tried[d] else "")
             for d, v in card["largest_impulse_survived_N_s"].items()]
    if card["pushes_not_applied"]:
        parts.append(f"{len(card['pushes_not_applied'])} pushes not applied (left out)")
    return separator.join(parts) or "no push applied"


CSV_FIELDS = ("trial", "ok", "survived", "time_to_fall_s", "distance_m", "speed_m_per_s", "stride_mean_m", "stride_cv",
              "step_asymmetry_m", "push_applied", "push_recovery_cycles", "hat_moment_x_rms", "hat_moment_y_rms",
              "hat_moment_z_rms", "hat_force_x_rms", "hat_force_y_rms", "hat_force_x_percent_bw",
              "hat_force_y_percent_bw", "positive_work_J_per_m", "cost_of_transport", "rms_to_normal_hip_deg",
              "rms_to_normal_knee_deg", "rms_to_normal_ankle_deg", "error")


def scorecard(suite: Suite, results, controller):
    """The scorecard.json content."""
    rows = [{"trial": r["trial"], "ok": r["ok"], **(r["row"] if r["ok"] else {"error": r["error"]})} for r in results]
    return {"controller": controller or "open-loop schedule", "duration_s": suite.duration,
            "largest_impulse_survived_N_s": headline(suite, results),
            "largest_impulse_tried_N_s": impulses_tried(suite, results),
            "pushes_not_applied": not_applied(suite, results),
            "survived": sum(bool(row.get("survived")) for row in rows), "trials": rows}


def scorecard_csv(card):
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for row in card["trials"]:
        writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    return buffer.getvalue()


def index_html(card, suite: Suite, replays):
    """A self-contained page: the headline, the push-recovery figure, the table, replays."""
    import html

    head = "".join(f"<li>{html.escape(line)}</li>" for line in headline_text(card, "\n").splitlines())
    cols = ("trial", "survived", "push_applied", "time_to_fall_s", "distance_m", "stride_mean_m", "stride_cv",
            "hat_moment_y_rms", "hat_force_y_percent_bw", "cost_of_transport")

    def cell(row, key):
        v = row.get(key)
        text = f"{v:.4g}" if isinstance(v, float) else ("" if v is None else str(v))
        if key == "trial" and replays:
            return f'<td><a href="{html.escape(row["trial"])}/replay.html">{html.escape(text)}</a></td>'
        return f"<td>{html.escape(text if row['ok'] or key == 'trial' else row.get('error', ''))}</td>"

    table = "".join("<tr>" + "".join(cell(row, k) for k in cols) + "</tr>" for row in card["trials"])
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>biped-drake scorecard</title></head><body>"
            f"<h1>Scorecard: {html.escape(card['controller'])}</h1><p>{len(suite.trials)} trials of "
            f"{suite.duration:g} s; {card['survived']} survived.</p><h2>Largest push impulse survived</h2><ul>{head}"
            f"</ul><img src='push_recovery.png' alt='survival against impulse'><h2>Trials</h2><table border='1'>"
            f"<tr>{''.join(f'<th>{c}</th>' for c in cols)}</tr>{table}</table></body></html>")


def write_scorecard(card, suite, results, folder: Path):
    """scorecard.csv, scorecard.json, push_recovery.png, index.html and the trials' replays."""
    import json

    from biped_drake import figures

    folder = Path(folder)
    (folder / "scorecard.json").write_text(json.dumps(card, indent=2))
    (folder / "scorecard.csv").write_text(scorecard_csv(card))
    points = []
    for trial, r in zip(suite.trials, results):
        push = push_impulses(trial)
        if push is not None and _applied(r):
            (p,) = [d for d in trial.disturbances if isinstance(d, Push)]
            timing = f"{p.start_time:g} s" if p.start_time is not None else f"{p.leg} cycle {p.cycle}, {p.percent:g} %"
            points.append(((*push, timing), bool(r["ok"] and r["row"]["survived"])))
    with open(folder / "push_recovery.png", "wb") as f:
        figures.push_recovery_figure(points, f)
    replays = any(r.get("replay_html") for r in results)
    for r in results:
        if r.get("replay_html"):
            (folder / r["trial"]).mkdir()
            (folder / r["trial"] / "replay.html").write_text(r["replay_html"])
    (folder / "index.html").write_text(index_html(card, suite, replays))
