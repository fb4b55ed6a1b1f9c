"""An objective for `biped-drake optimize`: weighted terms over a suite's scorecard rows
(`scorecard_metrics.METRICS`, and `time_walked_s`), each aggregated over the trials by
mean, worst or a quantile, optionally as the distance to a target, plus constraints that
add a penalty when missed. Lower is better: a negative weight rewards its metric. An
objective is YAML, or a preset of `optimize_presets.yaml`.
"""

import dataclasses as dc
import functools
from pathlib import Path
from typing import List, Optional

import numpy as np
import yaml

from biped_drake import scorecard_metrics
from biped_drake.config import ConfigError, overlay_yaml, read_text

PRESETS_PATH = Path(__file__).with_name("optimize_presets.yaml")
CRASH_SCORE = 1e6  # a candidate with a trial that crashed: below every walk
AGGREGATES = ("mean", "worst", "quantile")
EXTRA_METRICS = ("time_walked_s",)  # beside the scorecard's: how long each trial walked


@dc.dataclass
class Term:
    metric: str = ""  # a scorecard column or time_walked_s
    weight: float = 1.0  # negative rewards the metric
    aggregate: str = "mean"  # over the trials: mean, worst (the largest weighted value) or quantile
    quantile: float = 0.5  # with aggregate quantile
    target: Optional[float] = None  # the term is |value - target| instead of the value
    missing: float = 10.0  # a trial without the value (no stride, no work): taken as this


@dc.dataclass
class Constraint:
    metric: str = ""
    trial: str = ""  # one trial by name; "" is every trial
    max: Optional[float] = None
    min: Optional[float] = None
    penalty: float = 100.0  # added to the score for each trial that misses it


@dc.dataclass
class Objective:
    terms: List[Term] = dc.field(default_factory=list)
    constraints: List[Constraint] = dc.field(default_factory=list)


def known_metrics():
    return (*scorecard_metrics.NAMES, *EXTRA_METRICS)


def check_objective(objective: Objective, where):
    if not objective.terms:
        raise ConfigError(f"{where}: the objective has no terms")
    known = known_metrics()
    for i, term in enumerate(objective.terms):
        if term.metric not in known:
            raise ConfigError(f"{where}: terms[{i}].metric {term.metric!r} is no scorecard column; known: "
                              f"{', '.join(known)}")
        if term.aggregate not in AGGREGATES:
            raise ConfigError(f"{where}: terms[{i}].aggregate must be one of {', '.join(AGGREGATES)}, "
                              f"got {term.aggregate!r}")
        if not 0 <= term.quantile <= 1:
            raise ConfigError(f"{where}: terms[{i}].quantile must be in [0, 1], got {term.quantile}")
    for i, c in enumerate(objective.constraints):
        if c.metric not in known:
            raise ConfigError(f"{where}: constraints[{i}].metric {c.metric!r} is no scorecard column")
        if c.max is None and c.min is None:
            raise ConfigError(f"{where}: constraints[{i}] needs a max or a min")
    return objective


@functools.cache
def _presets_tree():
    with open(PRESETS_PATH) as f:
        return yaml.safe_load(f)


def preset_names():
    return tuple(_presets_tree())


def load_objective(path=None, preset=None) -> Objective:
    """The objective YAML at `path`, or the shipped preset named `preset`."""
    if path is not None:
        return check_objective(overlay_yaml(read_text(path, "objective file"), Objective, Objective(), str(path)),
                               str(path))
    if preset not in _presets_tree():
        raise ConfigError(f"--preset {preset!r}: known presets are {', '.join(preset_names())}")
    text = yaml.safe_dump(_presets_tree()[preset])
    return check_objective(overlay_yaml(text, Objective, Objective(), f"preset {preset}"), f"preset {preset}")


def trial_values(row, duration):
    """A scorecard row with the extra metrics (time_walked_s) beside its columns."""
    walked = duration if row["survived"] else (row["time_to_fall_s"] or 0.0)
    return {**row, "time_walked_s": walked}


def aggregate(values, term: Term):
    """The term over the trials' values: weight · (mean | worst | quantile) of each value, or
    of its distance to the target; a missing value is `term.missing`."""
    v = np.array([term.missing if x is None else float(x) for x in values])
    if term.target is not None:
        v = np.abs(v - term.target)
    if term.aggregate == "mean":
        return term.weight * float(v.mean())
    if term.aggregate == "worst":  # the largest contribution to the score
        return float(np.max(term.weight * v))
    return term.weight * float(np.quantile(v, term.quantile))


def score(rows, objective: Objective, duration):
    """(score, {term and constraint: value}) of a candidate's trial rows (scorecard rows,
    each with "trial"); CRASH_SCORE if a trial crashed."""
    if any(not r.get("ok", True) for r in rows):
        return CRASH_SCORE, {}
    values = [trial_values(r, duration) for r in rows]
    parts = {}
    for term in objective.terms:
        parts[f"{term.metric}:{term.aggregate}"] = aggregate([v[term.metric] for v in values], term)
    for c in objective.constraints:
        missed = 0
        for v in values:
            if c.trial and v["trial"] != c.trial:
                continue
            x = v[c.metric]
            if x is None or (c.max is not None and x > c.max) or (c.min is not None and x < c.min):
                missed += 1
        parts[f"constraint:{c.metric}"] = c.penalty * missed
    return float(sum(parts.values())), parts
