"""The balance controller's parameters: typed, with their defaults (and the measurements
behind them) in balance.yaml, and checked for range."""

import dataclasses as dc
import math
from pathlib import Path
from typing import Optional

import yaml

from biped_drake.config import ConfigError, defaults_in, overlay_yaml

DEFAULTS_PATH = Path(__file__).with_name("balance.yaml")
_default = defaults_in(DEFAULTS_PATH)  # a field whose default is in balance.yaml, the one place defaults live


@dc.dataclass
class BalanceParams:
    """The controller's parameters (`controller.params`); defaults, units and the reasons
    for their values in balance.yaml."""

    base_pattern: str = _default("base_pattern")  # "design" | "feedforward"
    design: dict = _default("design")  # DesignConfig fields over design.yaml
    hip_amplitude: float = _default("hip_amplitude")  # 1
    update_period: float = _default("update_period")  # s
    pitch_kp: float = _default("pitch_kp")  # N·m/rad
    pitch_kd: float = _default("pitch_kd")  # N·m·s/rad
    pitch_ki: float = _default("pitch_ki")  # N·m/(rad·s)
    pitch_p_limit: float = _default("pitch_p_limit")  # N·m
    roll_kp: float = _default("roll_kp")  # N·m/rad
    roll_kd: float = _default("roll_kd")  # N·m·s/rad
    roll_ki: float = _default("roll_ki")  # N·m/(rad·s)
    yaw_kp: float = _default("yaw_kp")  # N·m/rad
    yaw_kd: float = _default("yaw_kd")  # N·m·s/rad
    integral_limit: float = _default("integral_limit")  # N·m
    max_shift: float = _default("max_shift")  # rad
    swing_compensation: float = _default("swing_compensation")  # 0..1
    gravity_roll: float = _default("gravity_roll")  # 0..1
    gravity_pitch: float = _default("gravity_pitch")  # 0..1
    follow_flexion: float = _default("follow_flexion")  # 0..1
    follow_adduction: float = _default("follow_adduction")  # 0..1
    follow_rotation: float = _default("follow_rotation")  # 0..1
    ramp_in_percent: float = _default("ramp_in_percent")  # %
    stance_end_percent: float = _default("stance_end_percent")  # %
    ramp_out_percent: float = _default("ramp_out_percent")  # %
    push_off: float = _default("push_off")  # rad
    push_kv: float = _default("push_kv")  # rad per m/s
    push_max: float = _default("push_max")  # rad
    push_start_percent: float = _default("push_start_percent")  # %
    push_end_percent: float = _default("push_end_percent")  # %
    speed_target: float = _default("speed_target")  # m/s
    speed_from_com: bool = _default("speed_from_com")
    speed_ki: float = _default("speed_ki")  # 1/s
    speed_integral_limit: float = _default("speed_integral_limit")  # m/s
    sagittal_kv: float = _default("sagittal_kv")  # rad per m/s
    step_kv: float = _default("step_kv")  # rad per m/s
    step_deadband: float = _default("step_deadband")  # m/s
    lateral_weight: float = _default("lateral_weight")  # 0..1
    lateral_offset: float = _default("lateral_offset")  # m
    lateral_gain: float = _default("lateral_gain")  # 1
    leg_length: float = _default("leg_length")  # m
    max_adduction: float = _default("max_adduction")  # rad
    foot_clearance: Optional[float] = _default("foot_clearance")  # m, or None: off
    brake_kv: float = _default("brake_kv")  # rad per m/s
    brake_deadband: float = _default("brake_deadband")  # m/s
    brake_max: float = _default("brake_max")  # rad
    brake_after_strikes: int = _default("brake_after_strikes")  # heel strikes, both legs
    brake_slow_kv: float = _default("brake_slow_kv")  # rad per m/s


NON_NEGATIVE = ("update_period", "pitch_kp", "pitch_kd", "pitch_ki", "roll_kp", "roll_kd", "roll_ki", "yaw_kp",
                "yaw_kd", "pitch_p_limit", "integral_limit", "max_shift", "ramp_in_percent", "stance_end_percent",
                "ramp_out_percent", "push_off", "push_kv", "push_max", "push_start_percent", "push_end_percent",
                "speed_target", "speed_ki", "speed_integral_limit", "sagittal_kv", "step_kv", "step_deadband",
                "lateral_offset", "lateral_gain", "max_adduction", "brake_kv", "brake_slow_kv", "brake_deadband",
                "brake_max", "brake_after_strikes")
FRACTIONS = ("swing_compensation", "gravity_roll", "gravity_pitch", "follow_flexion",
             "follow_adduction", "follow_rotation", "lateral_weight")
POSITIVE = ("update_period", "hip_amplitude", "leg_length", "stance_end_percent")


def _merged(base, over):
    """`base` with `over` on top, mapping into mapping (a dict of dicts merged at depth)."""
    out = dict(base)
    for key, value in over.items():
        out[key] = _merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def load_params(params) -> BalanceParams:
    """`controller.params` as BalanceParams: a misspelled key, a wrong type or a value out
    of range is a ConfigError naming the param."""
    where = "controller.params"
    if not isinstance(params, dict):
        raise ConfigError(f"{where}: expected a mapping, got {type(params).__name__}")
    params = dict(params)
    design_overrides = params.pop("design", None)
    out = overlay_yaml(yaml.safe_dump(params), BalanceParams, BalanceParams(), where) if params else BalanceParams()
    if design_overrides is not None:
        if not isinstance(design_overrides, dict):
            raise ConfigError(f"{where}.design: expected a mapping of design.yaml fields")
        out.design = _merged(BalanceParams().design, design_overrides)
    for field in dc.fields(BalanceParams):
        value = getattr(out, field.name)
        if isinstance(value, float) and not math.isfinite(value):
            raise ConfigError(f"{where}.{field.name} must be finite, got {value}")
    for name in NON_NEGATIVE:
        if getattr(out, name) < 0:
            raise ConfigError(f"{where}.{name} must be >= 0, got {getattr(out, name)}")
    for name in POSITIVE:
        if not getattr(out, name) > 0:
            raise ConfigError(f"{where}.{name} must be > 0, got {getattr(out, name)}")
    for name in FRACTIONS:
        if not 0.0 <= getattr(out, name) <= 1.0:
            raise ConfigError(f"{where}.{name} must be in [0, 1], got {getattr(out, name)}")
    if out.foot_clearance is not None and not out.foot_clearance >= 0:
        raise ConfigError(f"{where}.foot_clearance must be >= 0 m (or null: off), got {out.foot_clearance}")
    if out.base_pattern not in ("design", "feedforward"):
        raise ConfigError(f"{where}.base_pattern must be 'design' or 'feedforward', got {out.base_pattern!r}")
    if out.ramp_out_percent > out.stance_end_percent:
        raise ConfigError(f"{where}.ramp_out_percent must be <= stance_end_percent, got {out.ramp_out_percent}")
    return out
