"""Sensitivity sweeps (Skelly & Chizeck 2001, Figures 6 and 7).

One walk per level of one numeric scenario field, named by its dotted path (list items
by index: `actuation.dofs.hip_flexion.extensor[2].level`, the terminal-stance
hip-extensor block, is the default — the paper's asterisk). Every level starts from the
same initial state. Runs go to any `concurrent.futures` executor: a local process pool,
or a Dask distributed cluster's `Client.get_executor()`; nothing else differs.
"""

import copy
import csv
import io
import re
import traceback

import numpy as np

from biped_drake.config import ConfigError, Scenario, dump_scenario, load_scenario_text, validate

DEFAULT_PARAMETER = "actuation.dofs.hip_flexion.extensor[2].level"
DEFAULT_LEVELS = (125.0, 145.0, 165.0, 185.0, 205.0)
TRANSIENT_CYCLES = 3  # the first cycles of each walk, left out of every statistic
CSV_FIELDS = ("level", "side", "stride_length_m", "step_length_m", "cycle_time_s")
_PART = re.compile(r"^([A-Za-z_]\w*)(?:\[(\d+)\])?$")


def _walk_path(scenario, path):
    """(container, key) of the field at `path`, or ConfigError naming the bad part."""
    obj, parts = scenario, path.split(".")
    for depth, part in enumerate(parts):
        match = _PART.match(part)
        if not match:
            raise ConfigError(f"parameter {path!r}: cannot parse {part!r}")
        name, index = match.group(1), match.group(2)
        last = depth == len(parts) - 1
        where = ".".join(parts[: depth + 1])
        if isinstance(obj, dict):
            if name not in obj:
                raise ConfigError(f"parameter {path!r}: no field {where!r}")
            container, key = obj, name
        elif not name.startswith("_") and hasattr(obj, name) and not callable(getattr(obj, name)):
            container, key = obj, name  # a dataclass field, or a bound Drake config's attribute
        else:
            raise ConfigError(f"parameter {path!r}: no field {where!r}")
        if index is not None:
            seq = container[key] if isinstance(container, dict) else getattr(container, key)
            if not isinstance(seq, list) or int(index) >= len(seq):
                raise ConfigError(f"parameter {path!r}: {where!r} has no such item")
            container, key = seq, int(index)
        if last:
            return container, key
        obj = container[key] if isinstance(container, (dict, list)) else getattr(container, key)


def get_parameter(scenario, path):
    container, key = _walk_path(scenario, path)
    return container[key] if isinstance(container, (dict, list)) else getattr(container, key)


def with_parameter(scenario: Scenario, path: str, value: float) -> Scenario:
    """A copy of `scenario` with the numeric field at `path` set to `value`."""
    current = get_parameter(scenario, path)
    if isinstance(current, bool) or not isinstance(current, (int, float)):
        raise ConfigError(f"parameter {path!r} is not a numeric field")
    out = copy.deepcopy(scenario)
    container, key = _walk_path(out, path)
    if isinstance(container, (dict, list)):
        container[key] = type(current)(value)
    else:
        setattr(container, key, type(current)(value))
    validate(out)
    return out


def run_level(job):
    """Worker: (scenario YAML, level, replay) -> result dict. Never raises."""
    scenario_yaml, level, replay = job
    try:
        from biped_drake import run

        scenario = load_scenario_text(scenario_yaml)
        result = run.simulate(scenario, replay=replay, skip_cycles=TRANSIENT_CYCLES)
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
        return {"level": level, "ok": True, "fell": m["fell"], "fall_time_s": m["fall_time_s"], "rows": rows,
                "hat_effort_rms": g["summary"]["hat_effort_rms"], "replay_html": result.replay_html}
    except Exception as e:  # a crashed worker is reported, never loses the other levels
        return {"level": level, "ok": False, "error": f"{type(e).__name__}: {e}",
                "traceback": traceback.format_exc(limit=3)}


def sweep(scenario: Scenario, executor, *, parameter=DEFAULT_PARAMETER, levels=DEFAULT_LEVELS, replays=False,
          progress=None):
    """Runs one walk per level on `executor`; returns the results sorted by level."""
    from concurrent.futures import as_completed

    jobs = [(dump_scenario(with_parameter(scenario, parameter, level)), float(level), replays) for level in levels]
    futures = [executor.submit(run_level, job) for job in jobs]
    results = []
    for future in as_completed(futures):
        try:
            results.append(future.result())
        except Exception as e:  # the worker process itself died
            level = jobs[futures.index(future)][1]
            results.append({"level": level, "ok": False, "error": f"worker crashed: {type(e).__name__}: {e}"})
        if progress:
            progress(results[-1])
    return sorted(results, key=lambda r: r["level"])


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
