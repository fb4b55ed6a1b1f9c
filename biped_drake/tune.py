"""Refining a designed pattern with CMA-ES (the `cma` package).

The search runs over the design's targets — set-point offsets, stiffness scales, the
stance/swing edge — and optionally the initial speed and the HAT gains, never over raw
block amplitudes (those are a needle in a haystack: the set-point lives in a tiny net
moment on top of large co-contraction). Each candidate is designed, then walked; a fall
ends its evaluation early. The score rewards time walked and stride regularity, and
penalises flight, a forward-pushing HAT and HAT effort.
"""

import copy
import csv
import io

import numpy as np

from biped_drake import design
from biped_drake.batch import every_job_crashed, run_jobs
from biped_drake.config import dump_scenario, get_field, load_scenario_text, set_field

# Search coordinates: (name, unit step). A coordinate x maps to a change of x·step.
TARGET_COORDINATES = [
    ("hip_offset_deg", 3.0),
    ("swing_bump.hip_deg", 3.0),
    ("swing_bump.knee_deg", 5.0),
    ("swing_bump.ankle_deg", 3.0),
    ("stance_end_percent", 3.0),
]
STIFFNESS_STEP = 0.25  # log-scale of each stance and swing stiffness
EXTRA_COORDINATES = [("initial_state.forward_speed", 0.1), ("hat_controller.rotation_kp", 200.0),
                     ("hat_controller.forward_kv", 30.0)]


def coordinate_names(cfg: design.DesignConfig, extras: bool):
    names = [n for n, _ in TARGET_COORDINATES]
    names += [f"stiffness.{dof}.{phase}" for dof in cfg.stiffness for phase in ("stance", "swing")]
    return names + ([n for n, _ in EXTRA_COORDINATES] if extras else [])


def apply(x, base_cfg, base_scenario_yaml, extras):
    """(design config, scenario) of search point x."""
    cfg = copy.deepcopy(base_cfg)
    scenario = load_scenario_text(base_scenario_yaml)
    steps = dict(TARGET_COORDINATES)
    for name, xi in zip(coordinate_names(cfg, extras), x):
        if name in steps:
            set_field(cfg, name, get_field(cfg, name) + xi * steps[name])
        elif name.startswith("stiffness."):
            _, dof, phase = name.split(".")
            pair = cfg.stiffness[dof]
            setattr(pair, phase, getattr(pair, phase) * float(np.exp(STIFFNESS_STEP * xi)))
        else:
            step = dict(EXTRA_COORDINATES)[name]
            set_field(scenario, name, max(0.0, get_field(scenario, name) + xi * step))
    scenario, _ = design.design_scenario(scenario, cfg, design.load_kinematics())
    return cfg, scenario


def score(metrics, duration):
    """Higher is better: seconds walked, minus penalties (see the module docstring)."""
    g = metrics["gait"]["summary"]
    walked = metrics["fall_time_s"] if metrics["fell"] else metrics["simulated_s"]
    cv = g["stride_cv"] if g["stride_cv"] is not None else 1.0
    hat_push = max(0.0, g["hat_force_x_mean_N"])
    effort = (g["hat_force_rms_percent_body_weight"]["x"] or 0.0) + (g["hat_force_rms_percent_body_weight"]["y"] or 0.0)
    return walked - duration * (cv + 10.0 * g["flight_fraction_after_3s"]) - 0.5 * hat_push - 0.05 * effort


def evaluate(job):
    """Worker: (x, base design config, base scenario YAML, duration, extras) -> row dict."""
    from biped_drake import run

    x, base_cfg, base_yaml, duration, extras = job
    _, scenario = apply(x, base_cfg, base_yaml, extras)
    scenario.duration = duration
    metrics = run.simulate(scenario).metrics
    walked = metrics["fall_time_s"] if metrics["fell"] else metrics["simulated_s"]
    return {"score": score(metrics, duration), "walked_s": walked, "fell": metrics["fell"],
            "strides": metrics["gait"]["strides"]}


def tune(base_scenario, base_cfg, *, executor, generations, seed, duration=10.0, sigma=0.3, popsize=None,
         extras=False, progress=print):
    """Runs CMA-ES, each generation's candidates on `executor` (batch.open_executor);
    returns (best scenario, history rows). A candidate that crashes scores -inf."""
    import cma

    base_yaml = dump_scenario(base_scenario)
    names = coordinate_names(base_cfg, extras)
    options = {"seed": seed, "verbose": -9, "maxiter": generations}
    if popsize:
        options["popsize"] = popsize
    es = cma.CMAEvolutionStrategy(np.zeros(len(names)), sigma, options)
    history, best = [], (-np.inf, np.zeros(len(names)))
    crashed = {"score": -np.inf, "walked_s": 0.0, "fell": True, "strides": 0}
    for generation in range(generations):
        xs = es.ask()
        jobs = [(tuple(x), base_cfg, base_yaml, duration, extras) for x in xs]
        results = run_jobs(executor, evaluate, jobs)
        if generation == 0:
            every_job_crashed(results)  # a first generation of crashes has nothing to search from
        rows = [{k: r[k] for k in crashed} if r["ok"] else crashed for r in results]
        # CMA-ES needs finite values: a crash ranks below every walk.
        es.tell(xs, [-r["score"] if np.isfinite(r["score"]) else 1e9 for r in rows])
        for i, (x, r) in enumerate(zip(xs, rows)):
            history.append({"generation": generation, "candidate": i, **r, **dict(zip(names, map(float, x)))})
            if r["score"] > best[0]:
                best = (r["score"], np.array(x))
        best_walked = max(h["walked_s"] for h in history if h["generation"] == generation)
        progress(f"generation {generation + 1}/{generations}: best score {best[0]:.3f}, "
                 f"best walked {best_walked:.2f} s")
    _, scenario = apply(best[1], base_cfg, base_yaml, extras)
    return scenario, history


def history_csv(history):
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(history[0]))
    writer.writeheader()
    writer.writerows(history)
    return buffer.getvalue()
