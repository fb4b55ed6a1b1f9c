"""The scenario's schema: dataclasses whose every default is read from
`biped_drake/defaults.yaml` (`_default`), so `Scenario()` is the shipped scenario. Units
are SI and stated per field."""

import copy
import dataclasses as dc
import functools
from pathlib import Path
from typing import Dict, List, Optional

import yaml
from pydrake.common.yaml import yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig

from biped_drake.disturbances import DisturbanceList

DEFAULTS_PATH = Path(__file__).parent.parent / "defaults.yaml"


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
    # The right leg's shank and foot collide with the left's (not only with the ground).
    legs_collide: bool = _default("contact.legs_collide")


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
    # Caps (strength.py): the published set named (data/strength.yaml; "": none), then N·m
    # by generic DOF (both actuators) or actuator ("knee_extensor") in its place; a larger
    # commanded moment is cut to the cap (and reported). An actuator not capped is uncapped.
    strength: str = _default("actuation.strength")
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
class Ground:
    """The ground: a half space through the origin, its slope and friction (contact.ground_pose)."""

    pitch_deg: float = _default("ground.pitch_deg")  # deg, uphill +: the ground rises along +x
    roll_deg: float = _default("ground.roll_deg")  # deg, cross slope +: the ground rises toward -y
    friction: Optional[float] = _default("ground.friction")  # Coulomb coefficient; None keeps contact.friction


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
    ground: Ground = _section("ground", Ground)
    passive: PassiveConfig = _section("passive", PassiveConfig)
    actuation: ActuationConfig = _section("actuation", ActuationConfig)
    hat_controller: HatControllerConfig = _section("hat_controller", HatControllerConfig)
    initial_state: InitialState = _section("initial_state", InitialState)
    fall: FallConfig = _section("fall", FallConfig)
    log: LogConfig = _section("log", LogConfig)
    numerics: NumericsConfig = _section("numerics", NumericsConfig)
    controller: ControllerSpec = dc.field(default_factory=ControllerSpec)
    gym: GymConfig = _section("gym", GymConfig)
    # YAML tags !Push, !Payload: one per kind of biped_drake.disturbances.KINDS.
    disturbances: DisturbanceList = dc.field(default_factory=list)
