"""The stride controller's parameters: the open-loop sweep's line the law starts from, the
targets and the gains (the package's docstring says what each does), checked for range."""

import dataclasses
import math
import numbers
from typing import List

from biped_drake.config import ConfigError

# The open-loop sweep on the shipped defaults (docs/model.md, "Sweep results"): the stride at the
# designed level and the slope of the stride against the level, 125..205 N·m.
OPEN_LOOP_LEVEL = 165.0  # N·m
OPEN_LOOP_STRIDE = 1.316  # m
STRIDE_PER_LEVEL = 0.0039  # m/(N·m)
WALKABLE_LEVELS = (95.0, 225.0)  # N·m: every level of the sweep in this range walked

# Three targets inside the open-loop range, one change up and one down (s, m).
DEFAULT_TARGETS = ((0.0, 1.20), (35.0, 1.45), (70.0, 1.30))

# Which block is the push: the sweep's parameter actuation.dofs.hip_flexion.extensor[2].
PUSH_DOF = "hip_flexion"
PUSH_BLOCK = 2
PUSH_OUTPUTS = ("right_hip_flexion_extensor", "left_hip_flexion_extensor")  # activation_view names


@dataclasses.dataclass
class StrideParams:
    """The controller's parameters: `controller.params` in a scenario."""

    # [[time s, stride m], ...]: each target holds from its time on
    targets: List[List[float]] = dataclasses.field(default_factory=lambda: [list(t) for t in DEFAULT_TARGETS])
    kp: float = 0.0  # N·m per m of the error the law takes, ê (0: see the package docstring)
    ki: float = 150.0  # N·m per m of summed error (per cycle): slope·ki = 0.59
    level_range: List[float] = dataclasses.field(default_factory=lambda: list(WALKABLE_LEVELS))  # N·m, [lo, hi]
    open_loop_level: float = OPEN_LOOP_LEVEL  # N·m: level_0 of the feed-forward line
    open_loop_stride: float = OPEN_LOOP_STRIDE  # m: stride_0, the stride at level_0
    stride_per_level: float = STRIDE_PER_LEVEL  # m/(N·m): slope
    min_stride: float = 0.5  # m: a shorter one is a piece of a cycle split by a miscounted strike
    min_cycle_time: float = 1.0  # s: likewise
    recovery_level: float = OPEN_LOOP_LEVEL  # N·m: the least level over a slowed split cycle (0: none)
    backward_stride: float = 0.2  # m: a piece back by more is a step backward (`split_level`)


def _number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)


def stride_params(**params) -> StrideParams:
    """StrideParams from `controller.params` (YAML), or a ConfigError that names the param."""
    known = [f.name for f in dataclasses.fields(StrideParams)]
    for name in params:
        if name not in known:
            raise ConfigError(f"controller.params.{name}: not a stride controller param; known: {', '.join(known)}")
    for name in ("kp", "ki", "open_loop_level", "stride_per_level", "open_loop_stride", "min_stride",
                 "min_cycle_time", "recovery_level", "backward_stride"):
        if name in params and not (_number(params[name]) and params[name] >= 0):
            raise ConfigError(f"controller.params.{name} must be a finite number >= 0, got {params[name]!r}")
    for name in ("stride_per_level", "open_loop_stride"):
        if name in params and params[name] == 0:
            raise ConfigError(f"controller.params.{name} must be > 0, got {params[name]!r}")
    targets = params.get("targets", DEFAULT_TARGETS)
    if not (isinstance(targets, (list, tuple)) and targets
            and all(isinstance(p, (list, tuple)) and len(p) == 2 and all(_number(v) for v in p) for p in targets)):
        raise ConfigError(f"controller.params.targets must be [[time s, stride m], ...], got {targets!r}")
    times = [float(t) for t, _ in targets]
    if times[0] < 0 or any(b <= a for a, b in zip(times, times[1:])) or any(s <= 0 for _, s in targets):
        raise ConfigError(f"controller.params.targets needs times >= 0 s, increasing, and strides > 0 m, "
                          f"got {targets!r}")
    level_range = params.get("level_range", WALKABLE_LEVELS)
    if not (isinstance(level_range, (list, tuple)) and len(level_range) == 2 and all(_number(v) for v in level_range)
            and 0 <= level_range[0] < level_range[1]):
        raise ConfigError(f"controller.params.level_range must be [lo, hi] N·m with 0 <= lo < hi, got {level_range!r}")
    return StrideParams(**{
        **params,
        "targets": tuple((float(t), float(s)) for t, s in targets),
        "level_range": (float(level_range[0]), float(level_range[1])),
    })
