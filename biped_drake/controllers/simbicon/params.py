"""The SIMBICON controller's params (`controller.params`): their defaults (simbicon.yaml),
their checks, and the gaits by speed (`gait_at`)."""

import dataclasses
import math
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import yaml

from biped_drake.config import ConfigError, defaults_in, overlay_yaml

SIDES = ("right", "left")
STANCE_HIP_YAW = ("trunk", "leg", "vertical")  # simbicon.yaml says what each does
DEFAULTS_PATH = Path(__file__).with_name("simbicon.yaml")
_default = defaults_in(DEFAULTS_PATH)


@dataclasses.dataclass
class Gait:
    """One row of `gaits`: the params that differ at one speed of the loop's goal."""

    speed: float = math.nan  # m/s; required
    params: Dict[str, float] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass
class SimbiconParams:
    """`controller.params`; defaults, units and reasons in simbicon.yaml."""

    first_stance: str = _default("first_stance")
    step_time_min: float = _default("step_time_min")
    step_time_max: float = _default("step_time_max")
    early_time: float = _default("early_time")
    swing_hip_early: float = _default("swing_hip_early")
    swing_hip_late: float = _default("swing_hip_late")
    cd: float = _default("cd")
    cv: float = _default("cv")
    speed_reference: float = _default("speed_reference")
    speed_target: Optional[float] = _default("speed_target")
    speed_ki: float = _default("speed_ki")
    speed_error_max: Optional[float] = _default("speed_error_max")
    speed_ramp: float = _default("speed_ramp")
    line_gain: float = _default("line_gain")
    line_yaw_max: float = _default("line_yaw_max")
    lateral_cd: float = _default("lateral_cd")
    lateral_cv: float = _default("lateral_cv")
    step_width: float = _default("step_width")
    lateral_cv_push: float = _default("lateral_cv_push")
    lateral_push_band: float = _default("lateral_push_band")
    foot_clearance: Optional[float] = _default("foot_clearance")
    trunk_counter_rotation: float = _default("trunk_counter_rotation")
    swing_knee_early: float = _default("swing_knee_early")
    swing_knee_late: float = _default("swing_knee_late")
    swing_ankle: float = _default("swing_ankle")
    stance_knee: float = _default("stance_knee")
    stance_ankle: float = _default("stance_ankle")
    torso_lean: float = _default("torso_lean")
    torso_kp: float = _default("torso_kp")
    torso_kd: float = _default("torso_kd")
    stance_hip_yaw: str = _default("stance_hip_yaw")
    lumbar_kp: float = _default("lumbar_kp")
    lumbar_kd: float = _default("lumbar_kd")
    hip_kp: float = _default("hip_kp")
    hip_kd: float = _default("hip_kd")
    hip_rotation_kp: float = _default("hip_rotation_kp")
    hip_rotation_kd: float = _default("hip_rotation_kd")
    knee_kp: float = _default("knee_kp")
    knee_kd: float = _default("knee_kd")
    ankle_kp: float = _default("ankle_kp")
    ankle_kd: float = _default("ankle_kd")
    swing_ankle_kd: float = _default("swing_ankle_kd")
    stiffness: float = _default("stiffness")
    gaits: List[Gait] = _default("gaits")


_POSITIVE = ("step_time_min", "step_time_max", "stiffness", "speed_ramp")
_NON_NEGATIVE = ("speed_ki", "line_gain", "line_yaw_max", "early_time", "lateral_cv_push", "lateral_push_band",
                 "torso_kp", "torso_kd", "lumbar_kp", "lumbar_kd", "hip_kp", "hip_kd", "hip_rotation_kp",
                 "hip_rotation_kd", "knee_kp", "knee_kd", "ankle_kp", "ankle_kd", "swing_ankle_kd")


def load_params(params) -> SimbiconParams:
    """`controller.params` as SimbiconParams: a misspelled key, a wrong type or a value
    out of range is a ConfigError naming the param."""
    where = "controller.params"
    if not isinstance(params, dict):
        raise ConfigError(f"{where}: expected a mapping, got {type(params).__name__}")
    p = overlay_yaml(yaml.safe_dump(dict(params)), SimbiconParams, SimbiconParams(), where)
    for field in dataclasses.fields(p):
        value = getattr(p, field.name)
        if isinstance(value, float) and not math.isfinite(value):
            raise ConfigError(f"{where}.{field.name} must be finite, got {value}")
    _check_ranges(p, f"{where}.")
    if p.speed_target is not None and p.speed_reference != 0.0:
        raise ConfigError(f"{where}: set speed_target (the loop moves the reference) or speed_reference, not both")
    _check_gaits(p, where)
    if p.stance_hip_yaw not in STANCE_HIP_YAW:
        raise ConfigError(f"{where}.stance_hip_yaw must be one of {', '.join(STANCE_HIP_YAW)}, "
                          f"got {p.stance_hip_yaw!r}")
    if p.first_stance not in SIDES:
        raise ConfigError(f"{where}.first_stance must be 'right' or 'left', got {p.first_stance!r}")
    return p


# Params a gait may change: the numbers of the step, the targets and the gains (the speed
# loop's too), not the speed loop's goal, which chooses the gait, nor a param that may be
# null (foot_clearance, speed_error_max).
GAIT_PARAMS = tuple(f.name for f in dataclasses.fields(SimbiconParams)
                    if f.type is float and f.name not in ("speed_reference", "speed_ramp"))


def _check_ranges(p, prefix, suffix=""):
    for name in _POSITIVE:
        if not getattr(p, name) > 0:
            raise ConfigError(f"{prefix}{name} must be > 0, got {getattr(p, name)}{suffix}")
    for name in _NON_NEGATIVE:
        if getattr(p, name) < 0:
            raise ConfigError(f"{prefix}{name} must be >= 0, got {getattr(p, name)}{suffix}")
    if p.step_time_max < p.step_time_min:
        raise ConfigError(f"{prefix}step_time_max ({p.step_time_max}) must be >= step_time_min "
                          f"({p.step_time_min}){suffix}")
    if p.speed_error_max is not None and not p.speed_error_max > 0:
        raise ConfigError(f"{prefix}speed_error_max must be > 0 m/s (or null: off), got {p.speed_error_max}{suffix}")
    if p.foot_clearance is not None and not p.foot_clearance >= 0:
        raise ConfigError(f"{prefix}foot_clearance must be >= 0 m (or null: off), got {p.foot_clearance}{suffix}")
    if not p.line_yaw_max < math.pi / 2:
        raise ConfigError(f"{prefix}line_yaw_max must be < {math.pi / 2:.4f} rad (further, the walk heads away from "
                          f"its line), got {p.line_yaw_max}{suffix}")


def _check_gaits(p, where):
    if not p.gaits:
        return
    if p.speed_target is None:
        raise ConfigError(f"{where}.gaits: a gait is chosen by the speed loop's goal; set speed_target")
    speeds = [g.speed for g in p.gaits]
    for i, speed in enumerate(speeds):
        if math.isnan(speed):
            raise ConfigError(f"{where}.gaits[{i}].speed: every gait needs its speed (m/s)")
    if not all(math.isfinite(v) for v in speeds) or any(b <= a for a, b in zip(speeds, speeds[1:])):
        raise ConfigError(f"{where}.gaits: the speeds must be finite and increasing, got {speeds}")
    for i, gait in enumerate(p.gaits):
        for name, value in gait.params.items():
            if name not in GAIT_PARAMS:
                raise ConfigError(f"{where}.gaits[{i}].params.{name}: not a param a gait may change; "
                                  f"one of {', '.join(GAIT_PARAMS)}")
            if not math.isfinite(value):
                raise ConfigError(f"{where}.gaits[{i}].params.{name} must be finite, got {value}")
    for speed in speeds:  # between two gaits each param is between theirs
        _check_ranges(gait_at(p, speed), f"{where}.gaits: ", f" at {speed} m/s")


def gait_at(p, speed):
    """The params at `speed` (m/s): each param a gait names interpolated linearly between
    the gaits' speeds and held beyond the first and the last; a gait that does not name it
    takes its value in `p`."""
    if not p.gaits:
        return p
    speeds = [g.speed for g in p.gaits]
    names = {name for g in p.gaits for name in g.params}
    return dataclasses.replace(p, **{name: float(np.interp(speed, speeds, [g.params.get(name, getattr(p, name))
                                                                          for g in p.gaits]))
                                     for name in names})
