"""The space of `biped-drake optimize` (`optimize.py`): what a search may change.

Parameters named by dotted path (`controller.params.kp`, a block level,
`initial_state.forward_speed`, ...), each with bounds, an optional log scale, a start
(default: the scenario's value) and a step. CMA-ES searches x in normalised coordinates: a
parameter is start + x·step, or start·exp(x·step) on a log scale, and x is bounded where
the parameter is. A path `design.…` addresses the design (`design.DesignConfig`:
biped_drake/design.yaml, or a design YAML over it); a space with any such parameter designs
each candidate's pattern anew (`design.design_scenario`), so `best.yaml` holds the designed
pattern (`biped-drake tune` is such a search: tune_space.yaml and the `tune` preset).
"""

import copy
import dataclasses as dc
import math
from typing import ClassVar, List, Optional

import numpy as np

from biped_drake import design
from biped_drake.config import (ConfigError, get_field, numeric_kind, overlay_yaml, read_text, set_field,
                                with_field)
from biped_drake.config import validate as validate_scenario


@dc.dataclass
class Dimension:
    path: str = ""  # dotted path into the scenario
    lower: float = math.nan
    upper: float = math.nan
    start: Optional[float] = None  # default: the scenario's value
    log: bool = False  # search log(value): for gains that span decades
    step: Optional[float] = None  # the change one unit of x makes (log: of ln value); default (upper - lower) / 4


DESIGN = "design."  # the prefix of a path into the design, not the scenario
DESIGNED = ("actuation.dofs", "initial_state.joint_angles")  # what designing overwrites


@dc.dataclass
class Space:
    parameters: List[Dimension] = dc.field(default_factory=list)
    # Set by check_space when a parameter is a `design.` path, never read from YAML: the
    # design those paths address, and the target kinematics it is designed to.
    design: ClassVar[object] = None  # design.DesignConfig
    kinematics: ClassVar[object] = None


def is_design(path):
    return path.startswith(DESIGN)


def load_space(path, scenario, design_path=None) -> Space:
    """The space YAML at `path`, every parameter checked against `scenario` (a `design.`
    path against the design YAML at `design_path` over design.yaml, or design.yaml)."""
    return check_space(overlay_yaml(read_text(path, "space file"), Space, Space(), str(path)), scenario, str(path),
                       design_path)


def with_design_field(cfg, path, value):
    """A copy of the design config `cfg` with the field at `path` (no `design.` prefix)
    set to `value`, checked as design.load_design_config checks a design YAML."""
    out = copy.deepcopy(cfg)
    set_field(out, path, round(value) if numeric_kind(cfg, path) is int else float(value))
    design.check_design_config(out, f"parameter {DESIGN + path!r}: ")
    return out


def check_space(space: Space, scenario, where_space, design_path=None) -> Space:
    """`space` with every parameter checked against `scenario` (and the design), its starts
    and steps filled in; the design loaded onto it if a parameter is a `design.` path."""
    path = where_space
    if not space.parameters:
        raise ConfigError(f"{path}: the space has no parameters")
    designing = any(is_design(d.path) for d in space.parameters)
    if design_path is not None and not designing:
        raise ConfigError(f"--design {design_path}: the space {path} has no {DESIGN} parameter to use it")
    if designing:
        space.design, space.kinematics = design.load_design_config(design_path), design.load_kinematics()
    seen = set()
    for i, d in enumerate(space.parameters):
        where = f"{path}: parameters[{i}] ({d.path or 'no path'})"
        if not d.path or d.path in seen:
            raise ConfigError(f"{where}: every parameter needs a path of its own")
        seen.add(d.path)
        target, field = (space.design, d.path[len(DESIGN):]) if is_design(d.path) else (scenario, d.path)
        if designing and any(field == p or field.startswith(p + ".") for p in DESIGNED) and target is scenario:
            raise ConfigError(f"{where}: the design overwrites {field}: search the {DESIGN} targets instead")
        try:
            kind = numeric_kind(target, field)  # an unknown path is a one-line error here
        except ConfigError as e:
            if target is scenario:
                raise
            first = field.split(".")[0]  # every path the message quotes starts with it: name them as the space does
            raise ConfigError(str(e).replace(f"'{first}", f"'{DESIGN}{first}")) from None
        if kind is None:
            raise ConfigError(f"{where}: not a numeric field")
        current = get_field(target, field)
        if not (math.isfinite(d.lower) and math.isfinite(d.upper) and d.lower < d.upper):
            raise ConfigError(f"{where}: needs finite bounds lower < upper, got [{d.lower}, {d.upper}]")
        if d.log and d.lower <= 0:
            raise ConfigError(f"{where}: a log scale needs lower > 0, got {d.lower}")
        if d.start is None:
            if current is None:  # an unset Optional field: no value to start from
                raise ConfigError(f"{where}: the scenario leaves it unset: give a start")
            d.start = float(current)
        if not d.lower <= d.start <= d.upper:
            raise ConfigError(f"{where}: start {d.start} is outside [{d.lower}, {d.upper}]")
        if d.log and d.start <= 0:
            raise ConfigError(f"{where}: a log scale needs start > 0, got {d.start}")
        if d.step is None:
            d.step = (math.log(d.upper / d.lower) if d.log else d.upper - d.lower) / 4.0
        if not (math.isfinite(d.step) and d.step > 0):
            raise ConfigError(f"{where}: step must be > 0, got {d.step}")
        if target is scenario:  # the start itself must make a valid scenario (or design)
            with_field(scenario, d.path, d.start)
        else:
            with_design_field(space.design, field, d.start)
    return space


def x_bounds(space: Space):
    """(lower, upper) of x, per parameter, in the search's normalised coordinates."""
    lo, hi = [], []
    for d in space.parameters:
        f = (lambda v: math.log(v / d.start) / d.step) if d.log else (lambda v: (v - d.start) / d.step)
        lo.append(f(d.lower))
        hi.append(f(d.upper))
    return np.array(lo), np.array(hi)


def values_of(x, space: Space):
    """The parameters' values at normalised point x, within their bounds."""
    out = []
    for xi, d in zip(x, space.parameters):
        value = d.start * math.exp(xi * d.step) if d.log else d.start + xi * d.step
        out.append(min(max(value, d.lower), d.upper))
    return out


def candidate_scenario(scenario, space: Space, values):
    """The complete scenario of the parameters' `values`: with a design in the space, its
    pattern and initial posture designed from the candidate's design."""
    out, cfg = scenario, space.design
    for d, value in zip(space.parameters, values):
        if is_design(d.path):
            cfg = with_design_field(cfg, d.path[len(DESIGN):], value)
        else:
            out = with_field(out, d.path, round(value) if numeric_kind(out, d.path) is int else value)
    if cfg is None:
        return out
    out, _ = design.design_scenario(out, cfg, space.kinematics)
    validate_scenario(out)
    return out
