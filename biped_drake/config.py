"""The typed scenario: dataclasses loaded with Drake's `yaml_load_typed`.

Every default lives in `biped_drake/defaults.yaml`, and only there: each field's default
is read from that file (`_default`), so `Scenario()` is the shipped scenario, and
`load_scenario(path)` overlays a user's file on it. Units are SI and stated per field.

Loading checks the YAML against the schema first, so a misspelled key, a wrong type or a
parser error is one line naming the file, the line and the field; `validate` then
bounds every value that makes no physical or numerical sense.
"""

import copy
import dataclasses as dc
import functools
import math
import re
import typing
from pathlib import Path
from typing import Dict, List, Optional, Union

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig

from biped_drake import model

DEFAULTS_PATH = Path(__file__).with_name("defaults.yaml")


class ConfigError(ValueError):
    """A scenario that cannot be run; the message names the offending field."""


@functools.cache
def _defaults_tree():
    with open(DEFAULTS_PATH) as f:
        return yaml.safe_load(f)


def _default_tree(path):
    """A copy of the value at dotted `path` in defaults.yaml."""
    value = _defaults_tree()
    for part in path.split("."):
        value = value[part]
    return copy.deepcopy(value)


def _default(path):
    """A dataclass field whose default is the value at dotted `path` in defaults.yaml."""
    return dc.field(default_factory=lambda: _default_tree(path))


@functools.cache
def _typed_section(name, schema):
    return yaml_load_typed(filename=str(DEFAULTS_PATH), child_name=name, schema=schema)


def _section(name, schema):
    """A Scenario field whose default is the typed section `name` of defaults.yaml."""
    return dc.field(default_factory=lambda: copy.deepcopy(_typed_section(name, schema)))


@dc.dataclass
class ContactConfig:
    friction: float = _default("contact.friction")  # Coulomb coefficient (static = dynamic), 1
    point_stiffness: float = _default("contact.point_stiffness")  # N/m, point contact
    hunt_crossley_dissipation: float = _default("contact.hunt_crossley_dissipation")  # s/m
    hydroelastic_modulus: float = _default("contact.hydroelastic_modulus")  # Pa
    hydroelastic_resolution_hint: float = _default("contact.hydroelastic_resolution_hint")  # m
    hydroelastic_slab_thickness: float = _default("contact.hydroelastic_slab_thickness")  # m, compliant ground
    # "segments": compliant segments on a rigid ground; "ground": rigid segments on a
    # compliant ground. Only used when plant.contact_model is hydroelastic.
    hydroelastic_compliant_side: str = _default("contact.hydroelastic_compliant_side")


@dc.dataclass
class PassiveDof:
    # Equation 1 of Skelly & Chizeck 2001 for the mean curve (moment in N·m, angles in rad):
    # M(θ) = a1·exp(-k1(θ - theta1)) - a2·exp(-k2(θ - theta2)). A table entry: every
    # coefficient must be given (the zeros below fail validation).
    a1: float = 0.0  # N·m
    k1: float = 0.0  # 1/rad (> 0: the term resists extension)
    theta1: float = 0.0  # rad
    a2: float = 0.0  # N·m
    k2: float = 0.0  # 1/rad (< 0: the term resists flexion)
    theta2: float = 0.0  # rad
    source: str = ""


@dc.dataclass
class PassiveConfig:
    # Hysteresis: the branch for motion from extension to flexion scales the
    # flexion-resisting term by (1 + h) and the other by (1 - h); the opposite branch
    # the reverse. Their mean is the published curve.
    hysteresis_fraction: float = _default("passive.hysteresis_fraction")  # 1
    velocity_band: float = _default("passive.velocity_band")  # rad/s; below it the branches blend
    moment_cap: float = _default("passive.moment_cap")  # N·m; beyond it the joint limit acts
    dofs: Dict[str, PassiveDof] = dc.field(default_factory=dict)  # generic DOF -> coefficients


@dc.dataclass
class Block:
    start_percent: float = 0.0  # % of the gait cycle, in the leg's own phase
    end_percent: float = 0.0  # % (a block with end < start wraps through 100 %)
    level: float = 0.0  # N·m, >= 0


@dc.dataclass
class ActuatorPattern:
    flexor_c: float = 0.0  # 1/rad, K_f = c_f·M_f
    extensor_c: float = 0.0  # 1/rad, K_e = c_e·M_e
    flexor: List[Block] = dc.field(default_factory=list)
    extensor: List[Block] = dc.field(default_factory=list)


@dc.dataclass
class ActuationConfig:
    period: float = _default("actuation.period")  # s, gait cycle
    left_phase_offset: float = _default("actuation.left_phase_offset")  # cycles the left leg lags
    damping_ratio: float = _default("actuation.damping_ratio")  # ζ, B = 2ζ√(K·J0)
    # Keyed by generic DOF: a leg DOF ("knee") drives both legs, the left one shifted
    # by left_phase_offset; a lumbar DOF drives itself in the right leg's phase.
    dofs: Dict[str, ActuatorPattern] = dc.field(default_factory=dict)
    # N·m by generic DOF: the most either actuator of the joint gives; a larger commanded
    # moment is cut to it (and reported). A DOF not named is uncapped.
    max_moment: Dict[str, float] = _default("actuation.max_moment")


@dc.dataclass
class HatControllerConfig:
    rotation_kp: float = _default("hat_controller.rotation_kp")  # N·m/rad
    rotation_kd: float = _default("hat_controller.rotation_kd")  # N·m·s/rad
    lateral_kp: float = _default("hat_controller.lateral_kp")  # N/m, along world y, to the start
    lateral_kd: float = _default("hat_controller.lateral_kd")  # N·s/m
    forward_kv: float = _default("hat_controller.forward_kv")  # N·s/m, F_x = -kv (v_x - v_ref)
    forward_v_ref: float = _default("hat_controller.forward_v_ref")  # m/s
    reference_rpy: List[float] = _default("hat_controller.reference_rpy")  # rad, HAT in world


@dc.dataclass
class InitialState:
    joint_angles: Dict[str, float] = _default("initial_state.joint_angles")  # rad, by joint name
    joint_velocities: Dict[str, float] = _default("initial_state.joint_velocities")  # rad/s
    forward_speed: float = _default("initial_state.forward_speed")  # m/s, every segment, along x
    # The pelvis height is chosen so that the lowest foot point is this far into the ground.
    foot_penetration: float = _default("initial_state.foot_penetration")  # m


@dc.dataclass
class FallConfig:
    pelvis_height_fraction: float = _default("fall.pelvis_height_fraction")  # of its start height
    max_hat_tilt: float = _default("fall.max_hat_tilt")  # deg from vertical


# The system outputs a run can log beside the state (diagram.LOGGED_OUTPUTS), and those the
# gait metrics read.
LOG_OUTPUTS = ("activation", "passive_moment", "actuator_moment", "hat_wrench", "foot_forces")
LOG_OUTPUTS_NEEDED = ("hat_wrench", "foot_forces")


@dc.dataclass
class LogConfig:
    sample_rate: float = _default("log.sample_rate")  # Hz, at most the plant's step rate
    replay_rate: float = _default("log.replay_rate")  # frames/s of the Meshcat recording
    # The system outputs logged beside the state (diagram.LOGGED_OUTPUTS): a subset of
    # LOG_OUTPUTS that holds LOG_OUTPUTS_NEEDED. Without the three moments a run grows by
    # 0.26 MB per simulated second instead of 0.46 (evaluate's work needs actuator_moment).
    outputs: List[str] = _default("log.outputs")


@dc.dataclass
class NumericsConfig:
    # A joint damping D inside the plant, cancelled by +D·ω in the applied moments, so
    # that SAP or lagged integrate the explicit damping implicitly (implicit_damping.py).
    implicit_damping: bool = _default("numerics.implicit_damping")
    # D as a fraction of the worst explicit damping (implicit_damping.py): the step is stable
    # for explicit damping up to 2D, and the smaller D the less inertia h·D it adds.
    implicit_damping_fraction: float = _default("numerics.implicit_damping_fraction")  # 1


@dc.dataclass
class Push:
    """A force on a body for a while, started at a time or at a gait event."""

    body: str = "pelvis"  # segment name
    force: List[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # N, world, at the body origin
    duration: float = 0.1  # s
    start_time: Optional[float] = None  # s; or, instead, a gait event:
    cycle: Optional[int] = None  # the leg's heel strike that starts its cycle, counted from 1
    percent: float = 0.0  # % of that cycle, by the leg's gait phase
    leg: str = "right"


@dc.dataclass
class Payload:
    """A point mass carried by a body (a backpack on the HAT, say)."""

    body: str = "hat"  # segment name
    mass: float = 0.0  # kg
    offset: List[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, body frame


@dc.dataclass
class Ground:
    """The ground's slope and friction (replaces the flat ground of `contact`)."""

    pitch_deg: float = 0.0  # uphill +: the ground rises along +x
    roll_deg: float = 0.0  # cross slope +: the ground rises toward -y
    friction: Optional[float] = None  # Coulomb coefficient; None keeps contact.friction


@dc.dataclass
class SensorNoise:
    """Normal noise on the controller's `state` input, the same for the same seed."""

    position: float = 0.0  # SD of each q entry but the pelvis quaternion: rad for joints, m for the pelvis
    velocity: float = 0.0  # SD of each v entry: rad/s, m/s
    seed: int = 0


@dc.dataclass
class ControllerSpec:
    # "" drives the body with the open-loop schedule alone. Otherwise "package.module:function"
    # or a shipped controller's short name (control.SHIPPED): called as
    # function(walker, **params), it returns the LeafSystem that drives the actuators.
    factory: str = _default("controller.factory")
    # Keyword arguments of the factory, any YAML (checked by the factory itself).
    params: dict = _default("controller.params")
    # s: > 0 holds the controller's activation for this long (a zero-order hold), so it is
    # computed at that rate, not at every plant step; a whole number of plant steps.
    update_period: float = _default("controller.update_period")
    # s: the controller sees the state this late (a neural delay, 5-20 ms in reflex
    # models); a whole number of plant steps.
    sensor_delay: float = _default("controller.sensor_delay")
    sensor_noise: SensorNoise = dc.field(
        default_factory=lambda: SensorNoise(**_default_tree("controller.sensor_noise")))


@dc.dataclass
class GymConfig:
    """The Gymnasium environment's settings (biped_drake.gym); a walk ignores them."""

    control_period: float = _default("gym.control_period")  # s, a whole number of plant steps
    action_mode: str = _default("gym.action_mode")  # "setpoint" | "raw" (GYM_ACTION_MODES)
    relative: bool = _default("gym.relative")  # actions are offsets from the open-loop pattern
    max_moment: float = _default("gym.max_moment")  # N·m, each actuator's range is [0, max_moment]
    target_speed: float = _default("gym.target_speed")  # m/s, forward
    progress_weight: float = _default("gym.progress_weight")  # 1/s
    hat_effort_weight: float = _default("gym.hat_effort_weight")  # 1/s
    actuator_work_weight: float = _default("gym.actuator_work_weight")  # 1/J
    initial_angle_noise: float = _default("gym.initial_angle_noise")  # rad, SD per joint at reset
    initial_rate_noise: float = _default("gym.initial_rate_noise")  # rad/s, SD per joint at reset


@dc.dataclass
class Scenario:
    duration: float = _default("duration")  # s
    plant: MultibodyPlantConfig = _section("plant", MultibodyPlantConfig)
    contact: ContactConfig = _section("contact", ContactConfig)
    passive: PassiveConfig = _section("passive", PassiveConfig)
    actuation: ActuationConfig = _section("actuation", ActuationConfig)
    hat_controller: HatControllerConfig = _section("hat_controller", HatControllerConfig)
    initial_state: InitialState = _section("initial_state", InitialState)
    fall: FallConfig = _section("fall", FallConfig)
    log: LogConfig = _section("log", LogConfig)
    numerics: NumericsConfig = _section("numerics", NumericsConfig)
    controller: ControllerSpec = dc.field(default_factory=ControllerSpec)
    gym: GymConfig = _section("gym", GymConfig)
    disturbances: List[Union[Push, Payload, Ground]] = dc.field(default_factory=list)  # YAML tags !Push ...


# Bounds that the README states (section "The scenario YAML").
TIME_STEP_RANGE = (1e-4, 0.01)  # s: below, a walk takes hours; above, contact is unresolved
MAX_DURATION = 3600.0  # s: the log grows by about 0.45 MB per simulated second
MIN_STEPS_PER_PERIOD = 20  # a gait cycle of fewer plant steps cannot hold its blocks
MAX_PERIOD = 10.0  # s
DISCRETE_APPROXIMATIONS = ("sap", "lagged", "similar", "tamsi")
MAX_SLOPE_DEG = 30.0
CONTACT_MODELS = ("point", "hydroelastic", "hydroelastic_with_fallback")
GYM_ACTION_MODES = ("setpoint", "raw")


# ---------------------------------------------------------------- loading


def _fields(schema):
    """{field name: type} of a dataclass or a bound Drake config (its `__fields__`)."""
    if dc.is_dataclass(schema):
        hints = typing.get_type_hints(schema)
        return {f.name: hints[f.name] for f in dc.fields(schema)}
    return {f.name: f.type for f in schema.__fields__}


def _is_schema(schema):
    return dc.is_dataclass(schema) or hasattr(schema, "__fields__")


_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")


def _scalar_error(node, schema):
    """None if the scalar node reads as `schema`, else what was expected."""
    if not isinstance(node, yaml.ScalarNode):
        return {float: "a number", int: "an integer", bool: "true or false", str: "a string"}[schema]
    if schema is str:
        return None
    if schema is bool:
        return None if node.tag == "tag:yaml.org,2002:bool" else "true or false"
    if node.tag in _NUMBER_TAGS and (schema is float or node.tag.endswith("int")):
        return None
    try:
        (float if schema is float else int)(node.value)
        return None
    except ValueError:
        return "a number" if schema is float else "an integer"


_CORE_TAGS = {f"tag:yaml.org,2002:{kind}" for kind in ("str", "int", "float", "bool", "null", "map", "seq")}


def _check_plain(node, where, path):
    """Free YAML (controller.params) holds plain data: no tag outside YAML's core schema
    (`!!python/object`, say) anywhere in it."""
    if node.tag not in _CORE_TAGS:
        raise ConfigError(f"{where}:{node.start_mark.line + 1}: {path}: unsupported YAML tag {node.tag!r} "
                          "(plain numbers, strings, lists and mappings only)")
    if isinstance(node, yaml.MappingNode):
        _check_unique_keys(node, where, path)
        for key_node, value_node in node.value:
            _check_plain(key_node, where, path)
            _check_plain(value_node, where, f"{path}.{key_node.value}")
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _check_plain(item, where, f"{path}[{i}]")


def _check_unique_keys(node, where, path):
    """YAML lets a later key silently replace an earlier one: a key given twice is a typo."""
    seen = set()
    for key_node, _ in node.value:
        if key_node.value in seen:
            name = f"{path}.{key_node.value}" if path else key_node.value
            raise ConfigError(f"{where}:{key_node.start_mark.line + 1}: {name!r} is given twice")
        seen.add(key_node.value)


def _refuse_aliases(node, where, seen=None):
    """A node reached twice is an alias (`*name`): refused, as a scenario has no need of
    them and nested ones can expand to billions of items."""
    seen = set() if seen is None else seen
    if id(node) in seen:
        raise ConfigError(f"{where}:{node.start_mark.line + 1}: YAML aliases (*name) are not supported; "
                          "write the value out")
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        for key_node, value_node in node.value:
            _refuse_aliases(key_node, where, seen)
            _refuse_aliases(value_node, where, seen)
    elif isinstance(node, yaml.SequenceNode):
        for item in node.value:
            _refuse_aliases(item, where, seen)


def check_yaml(node, schema, where, path="", tag=None):
    """Raises ConfigError `FILE:LINE: field: what is wrong` at the first node of the
    composed YAML `node` that `schema` cannot take. `tag`: the `!Type` tag that chose
    `schema` among a list's item types; any other tag outside YAML's core schema fails."""
    def fail(message, at=node):
        raise ConfigError(f"{where}:{at.start_mark.line + 1}: {path or 'the file'}: {message}")

    origin, args = typing.get_origin(schema), typing.get_args(schema)
    if node.tag not in _CORE_TAGS and node.tag != tag and origin is not Union:
        fail(f"unsupported YAML tag {node.tag!r}")
    if origin is Union:
        options = [a for a in args if a is not type(None)]
        if type(None) in args and node.tag == "tag:yaml.org,2002:null":
            return
        if len(options) == 1:
            return check_yaml(node, options[0], where, path)
        for option in options:
            if node.tag == f"!{option.__name__}":
                return check_yaml(node, option, where, path, tag=node.tag)
        # Drake would read an untagged item as the first type: a typo'd tag or a
        # forgotten one must not become a push.
        fail(f"needs a tag, one of {', '.join('!' + o.__name__ for o in options)}")
    if schema is dict:  # free YAML (controller.params)
        if not isinstance(node, yaml.MappingNode):
            fail("expected a mapping")
        _check_plain(node, where, path)
        return
    if _is_schema(schema) or origin is dict:
        if not isinstance(node, yaml.MappingNode):
            fail("expected a mapping of fields")
        fields = _fields(schema) if _is_schema(schema) else None
        _check_unique_keys(node, where, path)
        for key_node, value_node in node.value:
            key = key_node.value
            sub = f"{path}.{key}" if path else key
            if fields is not None and key not in fields:
                raise ConfigError(f"{where}:{key_node.start_mark.line + 1}: unknown field {sub!r}")
            check_yaml(value_node, fields[key] if fields is not None else args[1], where, sub)
        return
    if origin is list:
        if not isinstance(node, yaml.SequenceNode):
            fail("expected a list")
        for i, item in enumerate(node.value):
            check_yaml(item, args[0], where, f"{path}[{i}]")
        return
    expected = _scalar_error(node, schema)
    if expected:
        shown = node.value if isinstance(node, yaml.ScalarNode) else type(node).__name__.replace("Node", "").lower()
        fail(f"expected {expected}, got {shown!r}", node)


def _compose(text, where):
    try:
        return yaml.compose(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        raise ConfigError(f"{where}{line}: not valid YAML: {getattr(e, 'problem', None) or e}") from None


def _pop_raw_params(node):
    """Removes `controller.params` (typed by its factory, not by the scenario's schema) from
    the composed scenario `node`; returns (its node, it as plain Python), or (None, None)."""
    for key, section in node.value if isinstance(node, yaml.MappingNode) else ():
        if key.value == "controller" and isinstance(section, yaml.MappingNode):
            for i, (sub, params) in enumerate(section.value):
                if sub.value == "params":
                    del section.value[i]
                    return params, yaml.SafeLoader("").construct_document(params)
    return None, None


def typed_params(schema, params, where="controller.params", node=None, file=None):
    """`params` (a mapping) checked against the dataclass `schema` and completed with its
    defaults, as plain data; `node`, the YAML it came from in `file`, for errors that name
    the line. Fields typed `dict` stay free YAML, as they were given."""
    if node is not None:
        check_yaml(node, schema, file, where)
    # Free YAML, and lists of lists, which Drake's typed YAML does not read: checked above
    # where the YAML is at hand, then taken as they are.
    free = {name for name, kind in _fields(schema).items()
            if kind is dict or (typing.get_origin(kind) is list and typing.get_origin(typing.get_args(kind)[0]))}
    typed = {k: v for k, v in params.items() if k not in free}
    try:
        out = overlay_yaml(yaml.safe_dump(typed), schema, schema(), where) if typed else schema()
    except ConfigError as e:  # the line of a dump is no help
        raise ConfigError(re.sub(rf"^{re.escape(where)}:\d+: ", f"{where}: ", str(e))) from None
    plain = dc.asdict(out)
    plain.update({k: copy.deepcopy(v) for k, v in params.items() if k in free})
    return plain


def complete_params(scenario, node=None, where=None):
    """`scenario` with its `controller.params` typed and completed by the factory's params
    dataclass (`control.controller_factory(params=...)`), if it declares one."""
    spec = scenario.controller
    if not spec.factory:
        return scenario
    from biped_drake.control import params_schema

    schema = params_schema(spec.factory)
    if schema is None:
        return scenario
    params = typed_params(schema, spec.params, node=node, file=where)
    return dc.replace(scenario, controller=dc.replace(spec, params=params))


def overlay_yaml(text, schema, defaults, where):
    """`defaults` (a `schema` instance) with the YAML `text` on top, checked first."""
    node = _compose(text, where)
    if node is None:
        return copy.deepcopy(defaults)
    _refuse_aliases(node, where)
    check_yaml(node, schema, where)
    params_node, params = _pop_raw_params(node) if schema is Scenario else (None, None)
    try:
        out = yaml_load_typed(schema=schema, data=yaml.serialize(node), defaults=defaults,
                              allow_schema_with_no_yaml=True)
    except (RuntimeError, ValueError, TypeError, AssertionError) as e:
        lines = [line.strip() for line in str(e).splitlines() if line.strip()]
        raise ConfigError(f"{where}: {lines[0] if lines else type(e).__name__}") from None
    if params is not None:
        out.controller.params = params
    if schema is Scenario:
        out = complete_params(out, params_node, where)
    return out


def read_text(path, what="config file"):
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{what} not found: {path}")
    try:
        return path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"cannot read {what} {path}: {getattr(e, 'strerror', None) or e}") from None


def load_scenario(path=None) -> Scenario:
    """The shipped defaults, overlaid with the YAML file at `path` if given."""
    if path is None:
        scenario = Scenario()
    else:
        scenario = overlay_yaml(read_text(path), Scenario, Scenario(), str(path))
    validate(scenario)
    return scenario


def load_scenario_text(text: str) -> Scenario:
    """As `load_scenario`, from YAML text (a dumped scenario, say)."""
    scenario = overlay_yaml(text, Scenario, Scenario(), "scenario text")
    validate(scenario)
    return scenario


# Scenario's schema with controller.params left out: Drake's YAML cannot type free YAML.
_TYPED_CONTROLLER = dc.make_dataclass("ControllerSpec", [
    (name, kind, dc.field(default=None)) for name, kind in typing.get_type_hints(ControllerSpec).items()
    if name != "params"])
_DUMP_SCHEMA = dc.make_dataclass("Scenario", [
    (name, _TYPED_CONTROLLER if name == "controller" else kind)
    for name, kind in typing.get_type_hints(Scenario).items()
])


def _tag_first_variant(text, section, tag):
    """Drake dumps an item of a list of variants untagged when it is of the first type;
    the loader asks every item for its tag, so the top-level `section` list's untagged
    items get `tag`."""
    lines, inside = text.split("\n"), False
    for i, line in enumerate(lines):
        if line and not line.startswith((" ", "-")):
            inside = line == f"{section}:"
        elif inside and line.startswith("- ") and not line.startswith("- !"):
            lines[i] = f"- {tag}\n  {line[2:]}"
    return "\n".join(lines)


def dump_scenario(scenario: Scenario) -> str:
    """YAML that `load_scenario_text` turns back into `scenario`."""
    text = _tag_first_variant(yaml_dump_typed(scenario, schema=_DUMP_SCHEMA), "disturbances", "!Push")
    params = yaml.safe_dump(scenario.controller.params, default_flow_style=True, width=10**6).strip()
    head, sep, tail = text.partition("\ncontroller:\n")
    factory_line, _, rest = tail.partition("\n")
    return f"{head}{sep}{factory_line}\n  params: {params}\n{rest}"


# ---------------------------------------------------------------- validation


def _require(condition, message):
    if not condition:
        raise ConfigError(message)


def _check_finite(value, path):
    """Every number anywhere in the scenario must be finite (no inf, no NaN)."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return
    if isinstance(value, (int, float)):
        _require(math.isfinite(value), f"{path} must be finite, got {value}")
    elif isinstance(value, dict):
        for key, item in value.items():
            _check_finite(item, f"{path}.{key}")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            _check_finite(item, f"{path}[{i}]")
    elif _is_schema(type(value)):
        for name in _fields(type(value)):
            _check_finite(getattr(value, name), f"{path}.{name}" if path else name)


def _positive(obj, path, *names):
    for name in names:
        value = getattr(obj, name)
        _require(value > 0, f"{path}.{name} must be > 0, got {value}")


def _non_negative(obj, path, *names):
    for name in names:
        value = getattr(obj, name)
        _require(value >= 0, f"{path}.{name} must be >= 0, got {value}")


def validate(s: Scenario):
    """Raises ConfigError naming the first field that makes no physical or numerical sense."""
    _check_finite(s, "")
    _require(0 < s.duration <= MAX_DURATION, f"duration must be in (0, {MAX_DURATION:g}] s, got {s.duration}")

    p = s.plant
    lo, hi = TIME_STEP_RANGE
    _require(lo <= p.time_step <= hi, f"plant.time_step must be in [{lo:g}, {hi:g}] s, got {p.time_step}")
    _require(p.contact_model in CONTACT_MODELS,
             f"plant.contact_model must be one of {', '.join(CONTACT_MODELS)}, got {p.contact_model!r}")
    _require(p.discrete_contact_approximation in DISCRETE_APPROXIMATIONS,
             f"plant.discrete_contact_approximation must be one of {', '.join(DISCRETE_APPROXIMATIONS)}, "
             f"got {p.discrete_contact_approximation!r}")
    _positive(p, "plant", "penetration_allowance", "stiction_tolerance")
    _non_negative(p, "plant", "sap_near_rigid_threshold")
    _require(
        not (s.numerics.implicit_damping and p.discrete_contact_approximation == "tamsi"),
        "numerics.implicit_damping needs plant.discrete_contact_approximation sap, lagged or similar "
        "(TAMSI integrates joint damping explicitly)",
    )
    _require(
        s.numerics.implicit_damping_fraction >= 0.5,
        "numerics.implicit_damping_fraction must be >= 0.5 (below, the worst explicit damping is unstable)",
    )

    c = s.contact
    _require(c.hydroelastic_compliant_side in ("segments", "ground"),
             "contact.hydroelastic_compliant_side must be 'segments' or 'ground', "
             f"got {c.hydroelastic_compliant_side!r}")
    _positive(c, "contact", "friction", "point_stiffness", "hydroelastic_modulus", "hydroelastic_resolution_hint",
              "hydroelastic_slab_thickness")
    _non_negative(c, "contact", "hunt_crossley_dissipation")

    pas = s.passive
    missing = sorted(set(model.GENERIC_DOFS) - set(pas.dofs))
    _require(not missing, f"passive.dofs lacks {missing[0] if missing else ''}")
    for name, dof in pas.dofs.items():
        _require(name in model.GENERIC_DOFS,
                 f"passive.dofs: unknown joint name {name!r}; known: {', '.join(model.GENERIC_DOFS)}")
        _require(dof.a1 > 0 and dof.a2 > 0, f"passive.dofs.{name}: a1 and a2 must be > 0")
        _require(dof.k1 > 0 > dof.k2, f"passive.dofs.{name}: need k1 > 0 and k2 < 0")
    _require(0 <= pas.hysteresis_fraction < 1,
             f"passive.hysteresis_fraction must be in [0, 1), got {pas.hysteresis_fraction}")
    _positive(pas, "passive", "velocity_band", "moment_cap")

    a = s.actuation
    shortest = MIN_STEPS_PER_PERIOD * p.time_step
    _require(shortest <= a.period <= MAX_PERIOD,
             f"actuation.period must be in [{shortest:g}, {MAX_PERIOD:g}] s ({MIN_STEPS_PER_PERIOD} plant steps "
             f"at least), got {a.period}")
    _require(0 <= a.left_phase_offset < 1, f"actuation.left_phase_offset must be in [0, 1), got {a.left_phase_offset}")
    _non_negative(a, "actuation", "damping_ratio")
    for name, pattern in a.dofs.items():
        _require(name in model.GENERIC_DOFS,
                 f"actuation.dofs: unknown joint name {name!r}; known: {', '.join(model.GENERIC_DOFS)}")
        for side in ("flexor", "extensor"):
            k = getattr(pattern, f"{side}_c")
            _require(k >= 0, f"actuation.dofs.{name}.{side}_c: stiffness constant must be >= 0, got {k}")
            for i, block in enumerate(getattr(pattern, side)):
                where = f"actuation.dofs.{name}.{side}[{i}]"
                _require(block.level >= 0, f"{where}.level must be >= 0, got {block.level}")
                for edge in (block.start_percent, block.end_percent):
                    _require(0 <= edge <= 100, f"{where}: block edges must be in [0, 100] %, got {edge}")

    for name, cap in a.max_moment.items():
        _require(name in a.dofs, f"actuation.max_moment: {name!r} is not an actuated joint; actuated: "
                                 f"{', '.join(a.dofs)}")
        _require(cap > 0, f"actuation.max_moment.{name} must be > 0 N·m, got {cap}")

    h = s.hat_controller
    _non_negative(h, "hat_controller", "rotation_kp", "rotation_kd", "lateral_kp", "lateral_kd", "forward_kv")
    _require(len(h.reference_rpy) == 3, f"hat_controller.reference_rpy needs 3 angles, got {len(h.reference_rpy)}")

    init = s.initial_state
    for field in ("joint_angles", "joint_velocities"):
        for name in getattr(init, field):
            _require(name in model.JOINT_NAMES, f"initial_state.{field}: unknown joint name {name!r}")
    for name, angle in init.joint_angles.items():
        _require(abs(angle) <= math.pi, f"initial_state.joint_angles.{name} must be in [-pi, pi] rad, got {angle}")
    _require(0 <= init.foot_penetration < 0.05,
             f"initial_state.foot_penetration must be in [0, 0.05) m, got {init.foot_penetration}")

    f = s.fall
    _require(0 < f.pelvis_height_fraction < 1,
             f"fall.pelvis_height_fraction must be in (0, 1), got {f.pelvis_height_fraction}")
    _require(0 < f.max_hat_tilt <= 90, f"fall.max_hat_tilt must be in (0, 90] deg, got {f.max_hat_tilt}")

    step_rate = 1.0 / p.time_step
    for name in ("sample_rate", "replay_rate"):
        rate = getattr(s.log, name)
        _require(0 < rate <= step_rate * (1 + 1e-9),
                 f"log.{name} must be in (0, {step_rate:g}] Hz (the plant's step rate), got {rate}")

    for name in s.log.outputs:
        _require(name in LOG_OUTPUTS, f"log.outputs: unknown output {name!r} (known: {', '.join(LOG_OUTPUTS)})")
    for name in LOG_OUTPUTS_NEEDED:
        _require(name in s.log.outputs, f"log.outputs must hold {name} (the gait metrics read it)")

    ctl = s.controller
    _require(isinstance(ctl.params, dict), "controller.params must be a mapping")
    for name in ("update_period", "sensor_delay"):
        value = getattr(ctl, name)
        steps = value / p.time_step
        _require(value >= 0 and abs(steps - round(steps)) < 1e-6,
                 f"controller.{name} must be a whole number of plant steps ({p.time_step:g} s) >= 0, got {value}")
    _non_negative(ctl.sensor_noise, "controller.sensor_noise", "position", "velocity", "seed")
    _validate_gym(s)
    grounds = 0
    for i, d in enumerate(s.disturbances):
        where = f"disturbances[{i}]"
        if isinstance(d, Ground):
            grounds += 1
            _require(grounds == 1, f"{where}: only one !Ground item is allowed")
            for name in ("pitch_deg", "roll_deg"):
                angle = getattr(d, name)
                _require(abs(angle) <= MAX_SLOPE_DEG,
                         f"{where}.{name} must be within ±{MAX_SLOPE_DEG:g} deg, got {angle}")
            _require(d.friction is None or d.friction > 0, f"{where}.friction must be > 0, got {d.friction}")
            continue
        _require(d.body in model.SEGMENT_NAMES,
                 f"{where}.body: unknown body {d.body!r}; known: {', '.join(model.SEGMENT_NAMES)}")
        if isinstance(d, Payload):
            _require(d.mass > 0, f"{where}.mass must be > 0 kg, got {d.mass}")
            _require(len(d.offset) == 3, f"{where}.offset needs 3 coordinates (m), got {len(d.offset)}")
            continue
        _require(len(d.force) == 3, f"{where}.force needs 3 components (N, world), got {len(d.force)}")
        _require(any(d.force), f"{where}.force is zero: a push needs a force (N, world)")
        _require(d.duration > 0, f"{where}.duration must be > 0 s, got {d.duration}")
        _require((d.start_time is None) != (d.cycle is None),
                 f"{where}: give either start_time (s) or cycle and percent (a gait event), not both or neither")
        _require(d.start_time is None or d.start_time >= 0, f"{where}.start_time must be >= 0 s, got {d.start_time}")
        _require(d.cycle is None or d.cycle >= 1, f"{where}.cycle must be >= 1, got {d.cycle}")
        _require(0 <= d.percent < 100, f"{where}.percent must be in [0, 100), got {d.percent}")
        _require(d.leg in model.SIDES, f"{where}.leg must be 'right' or 'left', got {d.leg!r}")


def _validate_gym(s: Scenario):
    g = s.gym
    _require(g.action_mode in GYM_ACTION_MODES,
             f"gym.action_mode must be one of {', '.join(GYM_ACTION_MODES)}, got {g.action_mode!r}")
    _require(g.control_period > 0, f"gym.control_period must be > 0 s, got {g.control_period}")
    steps = g.control_period / s.plant.time_step
    _require(steps >= 1 - 1e-9 and abs(steps - round(steps)) < 1e-6,
             f"gym.control_period must be a whole number of plant steps ({s.plant.time_step:g} s), "
             f"got {g.control_period}")
    _require(g.control_period <= s.duration, f"gym.control_period must be <= duration, got {g.control_period}")
    largest = max((b.level for p in s.actuation.dofs.values() for b in p.flexor + p.extensor), default=0.0)
    _require(g.max_moment >= largest,
             f"gym.max_moment must be >= the largest block level ({largest:g} N·m), got {g.max_moment}")
    _positive(g, "gym", "target_speed")
    _non_negative(g, "gym", "progress_weight", "hat_effort_weight", "actuator_work_weight", "initial_angle_noise",
                  "initial_rate_noise")


# ---------------------------------------------------------------- dotted paths

# One way to name a field, for `sweep --parameter`, `--set` and `tune`: attribute or
# mapping names joined by dots, list items by index (`actuation.dofs.knee.flexor[0].level`).
_PART = re.compile(r"^([A-Za-z_]\w*)(?:\[(\d+)\])?$")


def _get(container, key):
    return container[key] if isinstance(container, (dict, list)) else getattr(container, key)


def field_location(obj, path):
    """(container, key) of the field at dotted `path` in `obj` (a Scenario, a DesignConfig,
    ...), or ConfigError naming the part that is not there."""
    parts = path.split(".")
    for depth, part in enumerate(parts):
        match = _PART.match(part)
        if not match:
            raise ConfigError(f"parameter {path!r}: cannot parse {part!r}")
        name, index = match.group(1), match.group(2)
        where = ".".join(parts[: depth + 1])
        if isinstance(obj, dict):
            if name not in obj:
                raise ConfigError(f"parameter {path!r}: no field {where!r}")
        elif name.startswith("_") or not hasattr(obj, name) or callable(getattr(obj, name)):
            raise ConfigError(f"parameter {path!r}: no field {where!r}")
        container, key = obj, name
        if index is not None:
            seq = _get(container, key)
            if not isinstance(seq, list) or int(index) >= len(seq):
                raise ConfigError(f"parameter {path!r}: {where!r} has no such item")
            container, key = seq, int(index)
        if depth == len(parts) - 1:
            return container, key
        obj = _get(container, key)


def get_field(obj, path):
    """The value at dotted `path` in `obj`."""
    return _get(*field_location(obj, path))


def set_field(obj, path, value):
    """Sets the field at dotted `path` in `obj` to `value`, in place."""
    container, key = field_location(obj, path)
    if isinstance(container, (dict, list)):
        container[key] = value
    else:
        setattr(container, key, value)


def with_field(scenario: Scenario, path: str, value) -> Scenario:
    """A validated copy of `scenario` with the field at `path` set to `value`, which must be
    of the field's kind: a number for a number (an integer for an integer), true or false,
    a string, a list."""
    scenario = complete_params(scenario)  # a typed controller's every param has a field
    current = get_field(scenario, path)
    number = (int, float)
    if isinstance(current, bool) or isinstance(value, bool):
        ok = isinstance(current, bool) and isinstance(value, bool)
    elif isinstance(current, number):
        ok = isinstance(value, number) and (not isinstance(current, int) or value == int(value))
        value = type(current)(value) if ok else value
    else:
        ok = isinstance(value, type(current)) and not isinstance(current, (dict,)) and not dc.is_dataclass(current)
    if not ok:
        kind = "an integer" if isinstance(current, int) and not isinstance(current, bool) else (
            "a number" if isinstance(current, float) else type(current).__name__)
        raise ConfigError(f"parameter {path!r} takes {kind}, got {value!r}")
    out = copy.deepcopy(scenario)
    set_field(out, path, value)
    validate(out)
    return out


def parse_assignment(text):
    """(path, value) of `PATH=VALUE`, VALUE read as YAML (3, 0.5, true, [1, 2], text)."""
    path, sep, raw = text.partition("=")
    if not sep or not path.strip():
        raise ConfigError(f"--set takes PATH=VALUE, got {text!r}")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError:
        raise ConfigError(f"--set {path.strip()}: cannot read the value {raw!r}") from None
    return path.strip(), value
