"""The typed scenario: dataclasses loaded with Drake's `yaml_load_typed`.

Every default lives in `biped_drake/defaults.yaml`: `load_scenario` always starts from
that file and overlays the user's, so the dataclass defaults below only give the types.
Units are SI and stated per field.
"""

import dataclasses as dc
import math
from pathlib import Path
from typing import Dict, List

from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed
from pydrake.multibody.plant import MultibodyPlantConfig

from biped_drake import model

DEFAULTS_PATH = Path(__file__).with_name("defaults.yaml")


class ConfigError(ValueError):
    """A scenario that cannot be run; the message names the offending field."""


@dc.dataclass
class ContactConfig:
    friction: float = 0.9  # Coulomb friction coefficient (static = dynamic), 1
    point_stiffness: float = 2e5  # N/m, point contact
    hunt_crossley_dissipation: float = 5.0  # s/m
    hydroelastic_modulus: float = 1e6  # Pa
    hydroelastic_resolution_hint: float = 0.08  # m, mesh size of the ellipsoids
    hydroelastic_slab_thickness: float = 0.05  # m, of a compliant ground
    # "segments": compliant segments on a rigid ground; "ground": rigid segments on a
    # compliant ground. Only used when plant.contact_model is hydroelastic.
    hydroelastic_compliant_side: str = "segments"


@dc.dataclass
class PassiveDof:
    # Equation 1 of Skelly & Chizeck 2001 for the mean curve (moment in N·m, angles in rad):
    # M(θ) = a1·exp(-k1(θ - theta1)) - a2·exp(-k2(θ - theta2)).
    a1: float = 0.0  # N·m
    k1: float = 1.0  # 1/rad (> 0: the term resists extension)
    theta1: float = 0.0  # rad
    a2: float = 0.0  # N·m
    k2: float = -1.0  # 1/rad (< 0: the term resists flexion)
    theta2: float = 0.0  # rad
    source: str = ""


@dc.dataclass
class PassiveConfig:
    # Hysteresis: the branch for motion from extension to flexion scales the
    # flexion-resisting term by (1 + h) and the other by (1 - h); the opposite branch
    # the reverse. Their mean is the published curve. Estimated (no published branches).
    hysteresis_fraction: float = 0.1  # 1
    velocity_band: float = 0.5  # rad/s; |ω| below it blends linearly between branches
    moment_cap: float = 100.0  # N·m; each exponential saturates here, beyond it the joint limit acts
    dofs: Dict[str, PassiveDof] = dc.field(default_factory=dict)


@dc.dataclass
class Block:
    start_percent: float = 0.0  # % of the gait cycle, in the leg's own phase
    end_percent: float = 0.0  # % (a block with end < start wraps through 100 %)
    level: float = 0.0  # N·m, >= 0


@dc.dataclass
class ActuatorPattern:
    flexor_c: float = 4.0  # 1/rad, K_f = c_f·M_f
    extensor_c: float = 4.0  # 1/rad, K_e = c_e·M_e
    flexor: List[Block] = dc.field(default_factory=list)
    extensor: List[Block] = dc.field(default_factory=list)


@dc.dataclass
class ActuationConfig:
    period: float = 1.85  # s, gait cycle
    left_phase_offset: float = 0.5  # fraction of a cycle the left leg lags the right
    damping_ratio: float = 0.2  # ζ, B = 2ζ√(K·J0)
    # Keyed by generic DOF: a leg DOF ("knee") drives both legs, the left one shifted
    # by left_phase_offset; a lumbar DOF drives itself in the right leg's phase.
    dofs: Dict[str, ActuatorPattern] = dc.field(default_factory=dict)


@dc.dataclass
class HatControllerConfig:
    rotation_kp: float = 1000.0  # N·m/rad
    rotation_kd: float = 100.0  # N·m·s/rad
    lateral_kp: float = 1000.0  # N/m, along world y, toward the starting y
    lateral_kd: float = 200.0  # N·s/m
    forward_kv: float = 100.0  # N·s/m, F_x = -kv (v_x - forward_v_ref)
    forward_v_ref: float = 0.0  # m/s
    reference_rpy: List[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])  # rad, HAT in world


@dc.dataclass
class InitialState:
    joint_angles: Dict[str, float] = dc.field(default_factory=dict)  # rad, by joint name
    joint_velocities: Dict[str, float] = dc.field(default_factory=dict)  # rad/s, by joint name
    forward_speed: float = 0.0  # m/s, of every segment, along x
    # The pelvis height is chosen so that the lowest foot point is this far below z = 0.
    foot_penetration: float = 0.001  # m


@dc.dataclass
class FallConfig:
    pelvis_height_fraction: float = 0.6  # of the starting pelvis height
    max_hat_tilt: float = 45.0  # deg from vertical


# The system outputs a run can log beside the state (diagram.LOGGED_OUTPUTS), and those the
# gait metrics read.
LOG_OUTPUTS = ("activation", "passive_moment", "actuator_moment", "hat_wrench", "foot_forces")
LOG_OUTPUTS_NEEDED = ("hat_wrench", "foot_forces")


@dc.dataclass
class LogConfig:
    sample_rate: float = 200.0  # Hz
    replay_rate: float = 30.0  # frames/s of the Meshcat recording
    # The outputs logged beside the state, a subset of LOG_OUTPUTS that holds
    # LOG_OUTPUTS_NEEDED; without the three moments a run grows by 0.26 MB per simulated
    # second instead of 0.46.
    outputs: List[str] = dc.field(default_factory=lambda: list(LOG_OUTPUTS))


@dc.dataclass
class NumericsConfig:
    # A joint damping D inside the plant, cancelled by +D·ω in the applied moments, so
    # that SAP or lagged integrate the explicit damping implicitly (stepping.py).
    implicit_damping: bool = True
    # D as a fraction of the worst explicit damping (stepping.py): the step is stable for
    # explicit damping up to 2D, and the smaller D the less inertia h·D it adds.
    implicit_damping_fraction: float = 0.6  # 1


@dc.dataclass
class Scenario:
    duration: float = 10.0  # s
    plant: MultibodyPlantConfig = dc.field(default_factory=MultibodyPlantConfig)
    contact: ContactConfig = dc.field(default_factory=ContactConfig)
    passive: PassiveConfig = dc.field(default_factory=PassiveConfig)
    actuation: ActuationConfig = dc.field(default_factory=ActuationConfig)
    hat_controller: HatControllerConfig = dc.field(default_factory=HatControllerConfig)
    initial_state: InitialState = dc.field(default_factory=InitialState)
    fall: FallConfig = dc.field(default_factory=FallConfig)
    log: LogConfig = dc.field(default_factory=LogConfig)
    numerics: NumericsConfig = dc.field(default_factory=NumericsConfig)


def _first_line(error):
    lines = [line.strip() for line in str(error).splitlines() if line.strip()]
    return lines[0] if lines else type(error).__name__


def _overlay(where, **source):
    """The shipped defaults with a YAML file or text (`filename=` or `data=`) on top."""
    scenario = yaml_load_typed(filename=str(DEFAULTS_PATH), schema=Scenario)
    try:
        # Fields the source omits keep their default values.
        scenario = yaml_load_typed(**source, defaults=scenario, allow_schema_with_no_yaml=True)
    except (RuntimeError, ValueError, TypeError) as e:
        raise ConfigError(f"{where}: {_first_line(e)}") from None
    validate(scenario)
    return scenario


def load_scenario(path=None) -> Scenario:
    """The shipped defaults, overlaid with the YAML file at `path` if given."""
    if path is None:
        scenario = yaml_load_typed(filename=str(DEFAULTS_PATH), schema=Scenario)
        validate(scenario)
        return scenario
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file not found: {path}")
    return _overlay(path, filename=str(path))


def load_scenario_text(text: str) -> Scenario:
    """As `load_scenario`, from YAML text (a dumped scenario, say)."""
    return _overlay("scenario text", data=text)


def dump_scenario(scenario: Scenario) -> str:
    return yaml_dump_typed(scenario)


def _require(condition, message):
    if not condition:
        raise ConfigError(message)


def validate(s: Scenario):
    """Raises ConfigError naming the first field that makes no physical sense."""
    _require(s.duration > 0 and math.isfinite(s.duration), f"duration must be positive, got {s.duration}")
    _require(s.plant.time_step > 0, f"plant.time_step must be positive (a discrete plant), got {s.plant.time_step}")
    known_models = ("point", "hydroelastic", "hydroelastic_with_fallback")
    _require(s.plant.contact_model in known_models, f"plant.contact_model must be one of {known_models}")
    _require(
        not (s.numerics.implicit_damping and s.plant.discrete_contact_approximation == "tamsi"),
        "numerics.implicit_damping needs plant.discrete_contact_approximation sap, lagged or similar "
        "(TAMSI integrates joint damping explicitly)",
    )
    _require(
        s.numerics.implicit_damping_fraction >= 0.5,
        "numerics.implicit_damping_fraction must be >= 0.5 (below, the worst explicit damping is unstable)",
    )
    _require(
        s.contact.hydroelastic_compliant_side in ("segments", "ground"),
        "contact.hydroelastic_compliant_side must be 'segments' or 'ground'",
    )
    for name in ("friction", "point_stiffness", "hydroelastic_modulus", "hydroelastic_resolution_hint"):
        _require(getattr(s.contact, name) > 0, f"contact.{name} must be positive")
    _require(s.contact.hunt_crossley_dissipation >= 0, "contact.hunt_crossley_dissipation must be >= 0")

    p = s.passive
    missing = sorted(set(model.GENERIC_DOFS) - set(p.dofs))
    _require(not missing, f"passive.dofs lacks {missing[0] if missing else ''}")
    for name, dof in p.dofs.items():
        _require(name in model.GENERIC_DOFS, f"passive.dofs: unknown joint name {name!r}")
        _require(dof.a1 > 0 and dof.a2 > 0, f"passive.dofs.{name}: a1 and a2 must be positive")
        _require(dof.k1 > 0 and dof.k2 < 0, f"passive.dofs.{name}: need k1 > 0 and k2 < 0")
    _require(0 <= p.hysteresis_fraction < 1, "passive.hysteresis_fraction must be in [0, 1)")
    _require(p.velocity_band > 0, "passive.velocity_band must be positive")
    _require(p.moment_cap > 0, "passive.moment_cap must be positive")

    a = s.actuation
    _require(a.period > 0, f"actuation.period must be positive, got {a.period}")
    _require(0 <= a.left_phase_offset < 1, "actuation.left_phase_offset must be in [0, 1)")
    _require(a.damping_ratio >= 0, "actuation.damping_ratio must be >= 0")
    for name, pattern in a.dofs.items():
        _require(name in model.GENERIC_DOFS, f"actuation.dofs: unknown joint name {name!r}")
        for side in ("flexor", "extensor"):
            c = getattr(pattern, f"{side}_c")
            _require(c >= 0, f"actuation.dofs.{name}.{side}_c: stiffness constant must be >= 0, got {c}")
            for i, block in enumerate(getattr(pattern, side)):
                where = f"actuation.dofs.{name}.{side}[{i}]"
                _require(block.level >= 0, f"{where}.level must be >= 0, got {block.level}")
                for edge in (block.start_percent, block.end_percent):
                    _require(0 <= edge <= 100, f"{where}: block edges must be in [0, 100] %")

    h = s.hat_controller
    for name in ("rotation_kp", "rotation_kd", "lateral_kp", "lateral_kd", "forward_kv"):
        _require(getattr(h, name) >= 0, f"hat_controller.{name} must be >= 0")
    _require(len(h.reference_rpy) == 3, "hat_controller.reference_rpy needs 3 angles")

    for field in ("joint_angles", "joint_velocities"):
        for name in getattr(s.initial_state, field):
            _require(name in model.JOINT_NAMES, f"initial_state.{field}: unknown joint name {name!r}")
    _require(0 < s.fall.pelvis_height_fraction < 1, "fall.pelvis_height_fraction must be in (0, 1)")
    _require(s.log.sample_rate > 0 and s.log.replay_rate > 0, "log rates must be positive")
    for name in s.log.outputs:
        _require(name in LOG_OUTPUTS, f"log.outputs: unknown output {name!r} (known: {', '.join(LOG_OUTPUTS)})")
    for name in LOG_OUTPUTS_NEEDED:
        _require(name in s.log.outputs, f"log.outputs must hold {name} (the gait metrics read it)")
