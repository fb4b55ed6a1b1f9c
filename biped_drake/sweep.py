"""Sensitivity sweeps (Skelly & Chizeck 2001, Figures 6 and 7).

One walk per level of one numeric scenario field, named by its dotted path (list items
by index: `actuation.dofs.hip_flexion.extensor[2].level`, the terminal-stance
hip-extensor block, is the default — the paper's asterisk). Every level starts from the
same initial state. Runs go to `batch.run_jobs` on any executor (`batch.open_executor`).
"""

import csv
import io

import numpy as np

from biped_drake.batch import run_jobs
from biped_drake.config import (ConfigError, Scenario, dump_scenario, load_scenario_text, numeric_kind,
                                with_field)

DEFAULT_PARAMETER = "actuation.dofs.hip_flexion.extensor[2].level"
DEFAULT_LEVELS = (125.0, 145.0, 165.0, 185.0, 205.0)
# How a figure names a swept field; any other is named by its dotted path.
PARAMETER_LABELS = {DEFAULT_PARAMETER: "hip-extensor activation (N·m)"}
TRANSIENT_CYCLES = 3  # the first cycles of each walk, left out of every statistic
CSV_FIELDS = ("level", "side", "stride_length_m", "step_length_m", "cycle_time_s")


def run_level(job):
    """Worker: (scenario YAML, level, replay) -> result dict (batch.guarded adds "ok")."""
    from biped_drake import run

    scenario_yaml, level, replay = job
    result = run.simulate(load_scenario_text(scenario_yaml), replay=replay, skip_cycles=TRANSIENT_CYCLES)
    g = result.metrics["gait"]
    rows = []
    for side in ("right", "left"):
        strides = g["stride_length_m"] if side == "right" else g["left_stride_length_m"]
        cycles = g["cycle_time_s"] if side == "right" else g["left_cycle_time_s"]
        steps = g[f"{side}_step_length_m"]
        # Step k is taken at the strike that ends stride k-1: pair steps with the stride they end.
        for k, (length, cycle) in enumerate(zip(strides, cycles)):
            step = steps[k + 1] if k + 1 < len(steps) else float("nan")
            rows.append({"level": level, "side": side, "stride_length_m": length, "step_length_m": step,
                         "cycle_time_s": cycle})
    m = result.metrics
    return {"level": level, "fell": m["fell"], "fall_time_s": m["fall_time_s"], "rows": rows,
            "hat_effort_rms": g["summary"]["hat_effort_rms"], "replay_html": result.replay_html}


def check_levels(scenario: Scenario, parameter, levels):
    """Raises ConfigError before any run for a bad path, value or level list."""
    if parameter == "duration":
        raise ConfigError("parameter 'duration' is set by --duration, not swept")
    if len(set(levels)) != len(levels):
        raise ConfigError(f"levels repeat: {', '.join(f'{x:g}' for x in levels)}")
    if len({f"{x:g}" for x in levels}) != len(levels):  # each names its replay's folder, level_<L:g>
        raise ConfigError(f"levels {', '.join(f'{x!r}' for x in levels)} print alike as level_<L> folders: "
                          "space them further apart")
    if numeric_kind(scenario, parameter) is None:
        raise ConfigError(f"parameter {parameter!r} is not a numeric field")
    for level in levels:
        with_field(scenario, parameter, level)


def sweep(scenario: Scenario, executor, *, parameter=DEFAULT_PARAMETER, levels=DEFAULT_LEVELS, replays=False,
          progress=None):
    """Runs one walk per level on `executor`; returns the results in level order, each
    with its "level" (a level that crashed has "ok": False and its "error")."""
    check_levels(scenario, parameter, levels)
    levels = sorted(float(x) for x in levels)
    jobs = [(dump_scenario(with_field(scenario, parameter, level)), level, replays) for level in levels]
    def report(i, result):  # each result as the sweep returns it, with its level
        progress(i, {"level": levels[i], **result})

    results = run_jobs(executor, run_level, jobs, progress=report if progress else None)
    return [{"level": level, **r} for level, r in zip(levels, results)]


def _stats(values):
    values = np.asarray([v for v in values if np.isfinite(v)], dtype=float)
    if not len(values):
        return {"mean": None, "sd": None, "count": 0}
    return {"mean": float(values.mean()), "sd": float(values.std()), "count": int(len(values))}


def summarize(results, parameter, duration):
    """The sweep.json content: per level statistics, the slope and the asymmetry."""
    levels = []
    for r in results:
        entry = {"level": r["level"], "ok": r["ok"]}
        if not r["ok"]:
            entry["error"] = r["error"]
        else:
            rows = r["rows"]
            right = [x for x in rows if x["side"] == "right"]
            left = [x for x in rows if x["side"] == "left"]
            strides = _stats([x["stride_length_m"] for x in rows])
            r_steps = _stats([x["step_length_m"] for x in right])
            l_steps = _stats([x["step_length_m"] for x in left])
            asym = (r_steps["mean"] - l_steps["mean"]) if r_steps["count"] and l_steps["count"] else None
            entry.update({"fell": r["fell"], "fall_time_s": r["fall_time_s"], "stride_length_m": strides,
                          "right_step_length_m": r_steps, "left_step_length_m": l_steps,
                          "step_asymmetry_right_minus_left_m": asym,
                          "cycle_time_s": _stats([x["cycle_time_s"] for x in rows]),
                          "hat_effort_rms": r["hat_effort_rms"]})
        levels.append(entry)
    walked = [e for e in levels if e["ok"] and not e["fell"] and e["stride_length_m"]["count"]]
    slope = None
    if len(walked) >= 2:
        x = [e["level"] for e in walked]
        y = [e["stride_length_m"]["mean"] for e in walked]
        slope = float(np.polyfit(x, y, 1)[0])
    means = [e["stride_length_m"]["mean"] for e in walked]
    return {
        "parameter": parameter,
        "duration_s": duration,
        "transient_cycles_skipped": TRANSIENT_CYCLES,
        "levels": levels,
        "all_walked": len(walked) == len(levels),
        "stride_slope_m_per_unit": slope,
        "stride_increases_strictly": bool(len(means) >= 2 and np.all(np.diff(means) > 0)),
    }


def sweep_csv(results):
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=CSV_FIELDS, lineterminator="\n")
    writer.writeheader()
    for r in results:
        for row in r.get("rows", []):
            writer.writerow({k: (f"{row[k]:.9g}" if isinstance(row[k], float) else row[k]) for k in CSV_FIELDS})
    return buffer.getvalue()
