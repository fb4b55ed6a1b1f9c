"""A balance controller that acts only through the paper's actuators (issue 11).

The recipe is SIMBICON's (Yin, Loken & van de Panne 2007, "SIMBICON: simple biped
locomotion control", ACM Trans. Graph. 26(3)): the torso's world-frame orientation is
servoed through the stance hip, and the swing hip places the foot from the centre of
mass's state, with stance and swing switching at the feet's contact events. Laterally
the target is Hof's extrapolated centre of mass ξ = y + v/ω0 (Hof, Gazendam & Sinke
2005, J Biomech 38:1-8; Hof 2008, Hum Mov Sci 27:112-125), the capture point of the
linear inverted pendulum. Why this recipe: the model's timing belongs to the schedule
(a 1.85 s cycle the gait entrains to), so what is left to feedback is posture and
where the feet land, which is what SIMBICON's two rules do, each through one joint (and,
sagittally, the stance ankle's push and brake); a capture-point stepper (Pratt et al.
2006) would also choose the step time, which the schedule fixes, and Hof's law is
SIMBICON's lateral rule with its velocity gain taken from the pendulum (1/ω0) instead
of tuned.

Nothing but the actuators of section 2.1 acts: every rule is a shift of a joint's
set-point θ_ref at the base pattern's stiffness K, and `control.equilibrium_point_moments`
turns (θ_ref, K) into the flexor and extensor moments, so each joint gets
M_f - M_e + K(θ_ref - θ) - Bω with B = 2ζ√(K·J0), as from any other activation:

- **Base pattern**: the equilibrium-point design of `design.py` with `hip_push: false`
  (every block a set-point; the servo cannot act through the push block, whose K is
  16 N·m/rad), played on the schedule's clock; or the scenario's own schedule
  (`base_pattern: feedforward`).
- **Torso servo** (stance hips): from the HAT's orientation error e (the rotation vector
  of R_WH·R_WRefᵀ, world, the error the HAT controller acts on) and its angular
  velocity ω, a moment m = -(kp·e + kd·ω + ∫ki·e) on the pelvis, shared between the legs
  by `stance_weights` and turned into each stance leg's three hip moments through the
  hip joints' axes (`hip_moments_for`); each is a set-point shift τ/K. SIMBICON's other
  stance terms (cancelling the swing hip's reaction, a torque-only stance hip that
  `follow`s its own angle, gravity compensation) are there too, off by default.
- **Push-off** (stance ankle): the set-point moved toward plantarflexion in terminal
  stance, less when the walk is faster than `speed_target`. It is what lets the stance
  hip push less, and the hip's push is what pitches the trunk back.
- **Ankle brake** (stance ankle): before the push-off, a walk faster than `speed_target`
  moves the set-point toward plantarflexion too, which moves the centre of pressure
  toward the toes and slows the body vaulting over the foot, and a slower one toward
  dorsiflexion, the centre of pressure toward the heel: the ankle strategy (Horak
  & Nashner 1986, J Neurophysiol 55:1369-1381) that people use, with foot placement,
  against pushes on the pelvis while walking (Vlutters, van Asseldonk & van der Kooij
  2016, J Exp Biol 219:1514-1523). It acts once the walk has settled (`brake_after_strikes`).
- **Foot placement** (swing hip): sagittally the swing hip flexes less when the walk is
  fast (the cadence is the schedule's, so a shorter step is a slower walk); laterally
  the swing hip adduction points the leg at `lateral_foot_target`.

The parameters live in the scenario (`controller: {factory: balance, params: {...}}`);
their defaults, with the measurements behind them, in `balance.yaml`.
"""

import copy
import dataclasses as dc
import functools
import math
from pathlib import Path

import numpy as np
import yaml
from pydrake.math import RollPitchYaw
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import control, design, model
from biped_drake.actuators import actuator_gains
from biped_drake.config import ConfigError, overlay_yaml
from biped_drake.hat_control import rotation_vector

SIDES = ("right", "left")
# Per leg, right then left: the sign that mirrors hip adduction and rotation (their axes
# are +x, +z on the right, -x, -z on the left, model.py), and the world y direction of
# the leg's side (the left is +y).
MIRROR = np.array([1.0, -1.0])
SIDE_Y = np.array([-1.0, 1.0])


DEFAULTS_PATH = Path(__file__).with_name("balance.yaml")


@functools.cache
def _defaults():
    with open(DEFAULTS_PATH) as f:
        return yaml.safe_load(f)


def _default(name):
    """A field whose default is `name` in balance.yaml, the one place defaults live."""
    return dc.field(default_factory=lambda: copy.deepcopy(_defaults()[name]))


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
    if out.base_pattern not in ("design", "feedforward"):
        raise ConfigError(f"{where}.base_pattern must be 'design' or 'feedforward', got {out.base_pattern!r}")
    if out.ramp_out_percent > out.stance_end_percent:
        raise ConfigError(f"{where}.ramp_out_percent must be <= stance_end_percent, got {out.ramp_out_percent}")
    return out


# ---------------------------------------------------------------- the walk it is built for

# Issue 11's bars for the 100 s walk (README, "The balance controller"): (label, its value
# in a walk's gait summary, lowest, highest; None: no bound on that side).
WALKING_BARS = (
    ("HAT sagittal moment RMS <= 20 N·m", lambda s: s["hat_effort_rms"]["moment_y"]["mean"], None, 20.0),
    ("HAT frontal moment RMS <= 10 N·m", lambda s: s["hat_effort_rms"]["moment_x"]["mean"], None, 10.0),
    ("HAT forward force RMS <= 2 % BW", lambda s: s["hat_force_rms_percent_body_weight"]["x"], None, 2.0),
    ("HAT lateral force RMS <= 2 % BW", lambda s: s["hat_force_rms_percent_body_weight"]["y"], None, 2.0),
    ("|mean HAT Fx| <= 5 N", lambda s: s["hat_force_x_mean_N"], -5.0, 5.0),
    ("pelvic tilt mean 8-12 deg", lambda s: s["pelvic_tilt_mean_deg"]["mean"], 8.0, 12.0),
    ("pelvic tilt excursion <= 7 deg", lambda s: s["pelvic_tilt_excursion_deg"]["mean"], None, 7.0),
    ("RMS to normal hip <= 6 deg", lambda s: s["rms_to_normal_deg"]["hip"], None, 6.0),
    ("RMS to normal knee <= 8 deg", lambda s: s["rms_to_normal_deg"]["knee"], None, 8.0),
    ("RMS to normal ankle <= 5 deg", lambda s: s["rms_to_normal_deg"]["ankle"], None, 5.0),
)


def bar_fraction(value, low, high):
    """How far `value` goes toward a bar's edge, 1 at the edge (<= 1 meets the bar):
    value / high for a bar with no lower bound, |value - middle| / half its width for a
    band [low, high]."""
    if low is None:
        return value / high
    return abs(value - 0.5 * (low + high)) / (0.5 * (high - low))


# ---------------------------------------------------------------- pure functions


def trunk_moment(error, rate, integral, p: BalanceParams):
    """The moment (N·m, world) the torso servo asks the stance hips to put on the pelvis:
    -(kp·e + kd·ω) - the integral, per axis (roll x, pitch y, yaw z; the pitch's kp·e
    within ±pitch_p_limit), from the HAT's
    rotation error and angular velocity (world, rad and rad/s) and the integral moments
    ((3,), N·m)."""
    kp = np.array([p.roll_kp, p.pitch_kp, p.yaw_kp])
    kd = np.array([p.roll_kd, p.pitch_kd, p.yaw_kd])
    proportional = kp * np.asarray(error)
    proportional[1] = np.clip(proportional[1], -p.pitch_p_limit, p.pitch_p_limit)
    return -(proportional + kd * np.asarray(rate)) - np.asarray(integral)


def pelvis_moment(axes, tau):
    """The moment (N·m, world) that hip joint moments `tau` ((2, 3): per leg, right then
    left, flexion, adduction, rotation) put on the pelvis: a revolute joint's moment τ
    turns its child by +τ about its axis and its parent by -τ, so -Σ_i A_i·τ_i, where
    `axes` (2, 3, 3) holds per leg the world axes of its three hip joints as columns."""
    return -np.einsum("ijk,ik->j", np.asarray(axes), np.asarray(tau))


def hip_moments_for(moments, axes):
    """(2, 3) hip joint moments (N·m) with which each leg puts its row of `moments`
    ((2, 3) N·m, world) on the pelvis: τ_i = -A_i⁻¹·m_i (`pelvis_moment`)."""
    axes = np.asarray(axes)
    return np.array([-np.linalg.solve(axes[i], m) if np.any(m) else np.zeros(3) for i, m in enumerate(moments)])


def gravity_moment(*, p_com_rest, mass_rest, p_hip, gravity):
    """The moment (N·m, world) of gravity (m/s², along -z) about a hip joint at p_hip (m)
    on a mass `mass_rest` (kg) at p_com_rest (m): the body but that leg, which the leg
    holds up."""
    return np.cross(np.asarray(p_com_rest) - np.asarray(p_hip), [0.0, 0.0, -mass_rest * gravity])


def integral_update(integral, error, *, dt, p: BalanceParams, walking=True):
    """The integral moments ((3,) N·m: roll, pitch, yaw about world x, y, z) after dt (s)
    more of the HAT's error, each held within ±integral_limit; unchanged unless
    `walking` (a foot on the ground)."""
    if not walking:
        return np.asarray(integral, float)
    step = dt * np.array([p.roll_ki, p.pitch_ki, 0.0]) * np.asarray(error)
    return np.clip(np.asarray(integral, float) + step, -p.integral_limit, p.integral_limit)


def stance_weights(contact, phase, *, ramp_in_percent, stance_end_percent, ramp_out_percent):
    """Each leg's share (right, left; summing to 1, or both 0 with no foot down) of the
    torso servo, from the contact flags (1 or 0) and the legs' gait phases (%).

    A leg in contact takes over linearly over `ramp_in_percent` after its heel strike and
    hands on over the `ramp_out_percent` before `stance_end_percent`; a foot that is down
    outside those (before any strike is counted, say) shares equally with any other."""
    contact = np.asarray(contact, float)
    phase = np.asarray(phase, float)
    rise = np.clip(phase / ramp_in_percent, 0.0, 1.0) if ramp_in_percent > 0 else np.ones(2)
    fall = (np.clip((stance_end_percent - phase) / ramp_out_percent, 0.0, 1.0) if ramp_out_percent > 0
            else (phase < stance_end_percent).astype(float))
    share = contact * rise * fall
    total = share.sum()
    if total > 1e-9:
        return share / total
    down = contact.sum()
    return contact / down if down > 0 else np.zeros(2)


def lateral_foot_target(*, y_com, vy_com, y_ref, omega0, offset, gain):
    """(2,) world y (m) at which the right and left feet should land: `offset` outside
    y_ref + gain·(ξ - y_ref) on each foot's side, ξ = y + v/ω0 being Hof's extrapolated
    centre of mass. gain = 1 is Hof's constant-offset law; for the linear inverted
    pendulum a gain a little above 1 brings ξ back to y_ref in a step, one below 1 lets it
    grow (the stepping is then left to whatever else holds the body, the HAT's force)."""
    xi = y_com + vy_com / omega0
    return y_ref + gain * (xi - y_ref) + SIDE_Y * offset


def swing_hip_adduction(*, y_target, p_hip, pelvis_roll, max_adduction, up=(0.0, 0.0, 1.0)):
    """(2,) hip adduction (rad, right, left) that points each leg from its hip joint
    (p_hip: (2, 3) world, m) at the ground point of world y `y_target`: a leg at world
    roll φ = atan2(Δy, h) is at adduction ±(φ - pelvis roll) (a right leg adducts
    about +x, a left one about -x), h being the hip's height above the ground plane
    through the origin with normal `up`."""
    p_hip = np.asarray(p_hip, float)
    phi = np.arctan2(np.asarray(y_target) - p_hip[:, 1], np.maximum(p_hip @ np.asarray(up), 0.1))
    return np.clip(MIRROR * (phi - pelvis_roll), -max_adduction, max_adduction)


@dc.dataclass(frozen=True)
class HipIndices:
    """Where each leg's hip DOFs sit among the actuated joints: (2,) index arrays."""

    flexion: np.ndarray
    adduction: np.ndarray
    rotation: np.ndarray

    @staticmethod
    def of(joints):
        def pair(dof):
            return np.array([joints.index(f"{side}_{dof}") for side in SIDES])

        return HipIndices(pair("hip_flexion"), pair("hip_adduction"), pair("hip_rotation"))


def stride_speed(*, stride_length, cycle_time, default):
    """The walking speed (m/s) of the legs' last complete strides, their mean of stride
    length over cycle time ((2,) each, m and s), or `default` while neither leg has
    completed a stride."""
    stride_length, cycle_time = np.asarray(stride_length, float), np.asarray(cycle_time, float)
    done = (stride_length != 0.0) & (cycle_time > 0.0)
    return float(np.mean(stride_length[done] / cycle_time[done])) if done.any() else default


def speed_integral_update(integral, speed_error, *, dt, p: BalanceParams):
    """The speed error's integral term (m/s) after dt (s) more of `speed_error` (m/s)."""
    return float(np.clip(integral + dt * p.speed_ki * speed_error, -p.speed_integral_limit, p.speed_integral_limit))


def push_off_shift(*, contact, phase, speed_error, p: BalanceParams, braking=True):
    """(2,) the stance ankles' set-point shifts (rad, <= 0: plantarflexion), from
    speed_error = v_x - speed_target (m/s). A leg in contact between push_start_percent
    and push_end_percent of its phase (%) pushes off: -(push_off - push_kv·speed_error)
    within [0, push_max] (a slow walk pushes harder). A leg in contact before
    push_start_percent brakes, if `braking`: a fast walk by -brake_kv·(speed_error -
    brake_deadband), a slow one by +brake_slow_kv·(-speed_error - brake_deadband)
    (dorsiflexion), each within [0, brake_max] and 0 inside the deadband."""
    phase, contact = np.asarray(phase, float), np.asarray(contact, float)
    pushing = contact * ((phase >= p.push_start_percent) & (phase < p.push_end_percent))
    early = contact * (phase < p.push_start_percent) * braking
    brake = float(np.clip(p.brake_kv * (speed_error - p.brake_deadband), 0.0, p.brake_max))
    brake -= float(np.clip(p.brake_slow_kv * (-speed_error - p.brake_deadband), 0.0, p.brake_max))
    return -pushing * float(np.clip(p.push_off - p.push_kv * speed_error, 0.0, p.push_max)) - early * brake


def swing_setpoints(*, theta_base, contact, swing_adduction, speed_error, hips: HipIndices, p: BalanceParams,
                    ankles=None, push=(0.0, 0.0), com_speed_error=None):
    """The set-points (rad) with the swing hips' foot placement: a leg out of contact
    (contact[i] = 0) has its hip flexion moved by sagittal_kv·speed_error (m/s,
    v_x - speed_target) and its adduction `lateral_weight` of the way to
    `swing_adduction` ((2,) rad, from swing_hip_adduction); `ankles` ((2,) indices), if
    given, get the `push` shifts (push_off_shift)."""
    out = np.array(theta_base, float)
    if ankles is not None:
        out[ankles] += push
    swing = 1.0 - np.asarray(contact, float)
    fast = speed_error if com_speed_error is None else com_speed_error
    beyond = np.sign(fast) * max(abs(fast) - p.step_deadband, 0.0)
    step = p.step_kv * beyond - p.sagittal_kv * speed_error
    out[hips.flexion] += swing * np.clip(step, -p.max_shift, p.max_shift)
    a = hips.adduction
    out[a] += swing * p.lateral_weight * (np.asarray(swing_adduction) - out[a])
    return out


def hip_actuator_moments(*, theta_ref, stiffness, damping, theta, omega, hips: HipIndices):
    """(2, 3) the actuators' moments (N·m) on each leg's hip flexion, adduction and
    rotation, K(θ_ref - θ) - Bω (the set-point's net moment is the passive curve's, small
    in mid-range, and left out); all arguments (n,) over the actuated joints."""
    index = np.stack([hips.flexion, hips.adduction, hips.rotation], axis=1)  # (2, 3)
    return stiffness[index] * (theta_ref[index] - theta[index]) - damping[index] * omega[index]


def stance_setpoints(*, theta_ref, theta_base, stiffness, theta, contact, weights, moment, axes, swing_moments,
                     hips: HipIndices, p: BalanceParams, gravity=np.zeros((2, 3))):
    """The set-points (rad) with the stance hips' torso servo: the pelvis moment `moment`
    ((3,) N·m, world, from trunk_moment), less `swing_compensation` of the swing hips'
    own moment on the pelvis (SIMBICON's τ_stance = -τ_torso - τ_swing), shared by
    `weights` and turned into hip moments (hip_moments_for), each applied as a set-point
    shift τ/K within ±max_shift. A leg in contact also moves each hip DOF's set-point
    `follow_*` of the way from the base to its own angle. `gravity` ((2, 3) N·m, world):
    per leg the gravity_moment about its hip, of which each leg also cancels
    gravity_roll, gravity_pitch (x, y) in its share."""
    out = np.array(theta_ref, float)
    contact = np.asarray(contact, float)
    swing = (1.0 - contact)[:, None]
    net = np.asarray(moment) - p.swing_compensation * pelvis_moment(axes, swing * swing_moments)
    feedforward = -np.asarray(gravity) * np.array([p.gravity_roll, p.gravity_pitch, 0.0])
    tau = hip_moments_for(np.asarray(weights)[:, None] * (net + feedforward), axes)
    follows = (p.follow_flexion, p.follow_adduction, p.follow_rotation)
    for k, (index, follow) in enumerate(zip((hips.flexion, hips.adduction, hips.rotation), follows)):
        shift = np.clip(tau[:, k] / np.maximum(stiffness[index], 1.0), -p.max_shift, p.max_shift)
        out[index] += contact * follow * (theta[index] - theta_base[index]) + shift
    return out


# ---------------------------------------------------------------- the system


class BalanceController(LeafSystem):
    """The balance controller (module docstring).

    .. pydrake_system::

        name: BalanceController
        input_ports:
        - state
        - contact
        - phase
        - stride_length
        - cycle_time
        - heel_strikes
        - feedforward_activation (with base_pattern: feedforward only)
        output_ports:
        - activation

    ``state``: the plant's [q; v]. ``contact``, ``phase``: the GaitPhaseEstimator's, (2,)
    right then left (1/0; %). ``stride_length``, ``cycle_time``: the estimator's (m, s).
    ``heel_strikes``: the estimator's count per leg.
    ``feedforward_activation``: the schedule's 2n moments (N·m).
    ``activation``: 2n moments (N·m, >= 0), the n flexors then the n extensors of
    `diagram.actuated_joints(scenario)`, held between updates every `update_period` s.
    """

    def __init__(self, walker, params: BalanceParams):
        super().__init__()
        self._p = params
        self._walker = walker
        self._plant = plant = walker.plant
        self._ctx = plant.CreateDefaultContext()  # scratch, overwritten at every update
        joints = walker.joints
        self._n = n = walker.n
        self._hips = HipIndices.of(joints)
        self._ankles = np.array([walker.index(f"{side}_ankle") for side in SIDES])
        if params.base_pattern == "design":
            self._theta_rows, self._k_rows, self._table = walker.setpoint_table(design_actuation(walker, params))
            widths = np.diff(self._table.edges)
            for j in self._hips.flexion:
                mean = widths @ self._theta_rows[:, j]
                self._theta_rows[:, j] = mean + params.hip_amplitude * (self._theta_rows[:, j] - mean)
            self._feedforward = None
            self._phase_port = None
        else:
            self._table = None
            self._feedforward = self.DeclareVectorInputPort("feedforward_activation", 2 * n)

        self._hat = plant.GetBodyByName("hat")
        self._pelvis = plant.GetBodyByName("pelvis")
        self._hip_frames = [plant.GetJointByName(f"{side}_hip_flexion").frame_on_parent() for side in SIDES]
        # Per leg: the hip joints' frames on their parents and their axes there.
        hip_joints = [[plant.GetJointByName(f"{side}_hip_{dof}") for dof in ("flexion", "adduction", "rotation")]
                      for side in SIDES]
        # Per leg: (body, mass, centre of mass in the body frame) of its segments.
        self._leg_bodies = [[(b, b.default_mass(), b.default_com()) for b in
                             (plant.GetBodyByName(f"{side}_{seg}") for seg in ("thigh", "shank", "foot"))]
                            for side in SIDES]
        self._leg_mass = sum(m for _, m, _ in self._leg_bodies[0])
        self._mass, self._gravity = walker.mass, walker.gravity
        self._hip_axes = [([j.frame_on_parent() for j in leg], [j.revolute_axis() for j in leg]) for leg in hip_joints]
        self._R_WRef = RollPitchYaw(walker.scenario.hat_controller.reference_rpy).ToRotationMatrix().matrix()
        self._y_ref = float(walker.initial_com[1])
        self._omega0 = math.sqrt(walker.gravity / params.leg_length)
        self._up = walker.up

        nx = plant.num_positions() + plant.num_velocities()
        self._state_port = self.DeclareVectorInputPort("state", nx)
        self._contact_port = self.DeclareVectorInputPort("contact", 2)
        self._gait_phase_port = self.DeclareVectorInputPort("phase", 2)
        self._stride_port = self.DeclareVectorInputPort("stride_length", 2)
        self._cycle_port = self.DeclareVectorInputPort("cycle_time", 2)
        self._strikes_port = self.DeclareVectorInputPort("heel_strikes", 2)
        if self._table is not None:  # the designed base pattern plays on the schedule's clock
            self._phase_port = self.DeclareVectorInputPort("schedule_phase", 1)
        self._activation = self.DeclareDiscreteState(self._initial_activation())
        self._integral = self.DeclareDiscreteState(3)
        self._speed_integral = self.DeclareDiscreteState(1)
        self.DeclareStateOutputPort("activation", self._activation)
        self.DeclarePeriodicDiscreteUpdateEvent(params.update_period, 0.0, self._update)

    def _initial_activation(self):
        if self._table is None:
            return np.zeros(2 * self._n)
        return np.concatenate(self._moments(self._theta_rows[0], self._k_rows[0]))

    def _moments(self, theta_ref, stiffness):
        """(M_f, M_e) that ask for `theta_ref` at `stiffness`, with the actuator's own c."""
        ep = self._walker.moments(theta_ref, stiffness)
        return ep.flexor_moment, ep.extensor_moment

    def _base(self, context):
        """(θ_ref, K) of the base pattern now, (n,) each."""
        if self._table is None:
            return self._walker.setpoints(self._feedforward.Eval(context))
        phase = self._phase_port.Eval(context)[0]
        row = min(int(np.searchsorted(self._table.edges, phase, side="right")) - 1, len(self._theta_rows) - 1)
        return self._theta_rows[row], self._k_rows[row]

    def _update(self, context, discrete_state):
        p, plant, ctx = self._p, self._plant, self._ctx
        x = self._state_port.Eval(context)
        contact = self._contact_port.Eval(context)
        phase = self._gait_phase_port.Eval(context)
        plant.SetPositionsAndVelocities(ctx, x)
        theta_base, stiffness = self._base(context)
        theta, omega = x[self._walker.q_index], x[self._walker.rate_index]

        X_WH = self._hat.EvalPoseInWorld(ctx)
        error = np.array(rotation_vector(X_WH.rotation().matrix() @ self._R_WRef.T))
        rate = self._hat.EvalSpatialVelocityInWorld(ctx).rotational()
        integral = context.get_discrete_state(self._integral).get_value()
        weights = stance_weights(contact, phase, ramp_in_percent=p.ramp_in_percent,
                                 stance_end_percent=p.stance_end_percent, ramp_out_percent=p.ramp_out_percent)

        v_com = plant.CalcCenterOfMassTranslationalVelocityInWorld(ctx)
        swing_adduction = np.zeros(2)
        if p.lateral_weight > 0:
            p_com = plant.CalcCenterOfMassPositionInWorld(ctx)
            target = lateral_foot_target(y_com=p_com[1], vy_com=v_com[1], y_ref=self._y_ref, omega0=self._omega0,
                                         offset=p.lateral_offset, gain=p.lateral_gain)
            p_hip = np.array([f.CalcPoseInWorld(ctx).translation() for f in self._hip_frames])
            roll = RollPitchYaw(self._pelvis.EvalPoseInWorld(ctx).rotation()).roll_angle()
            swing_adduction = swing_hip_adduction(y_target=target, p_hip=p_hip, pelvis_roll=roll,
                                                  max_adduction=p.max_adduction, up=self._up)
        speed_integral = context.get_discrete_state(self._speed_integral).get_value()[0]
        if p.speed_from_com:
            speed = v_com[0]
        else:
            speed = stride_speed(stride_length=self._stride_port.Eval(context),
                                 cycle_time=self._cycle_port.Eval(context), default=p.speed_target)
        speed_error = speed - p.speed_target + speed_integral
        braking = self._strikes_port.Eval(context).sum() >= p.brake_after_strikes
        push = push_off_shift(contact=contact, phase=phase, speed_error=speed_error, p=p, braking=braking)
        theta_ref = swing_setpoints(theta_base=theta_base, contact=contact, swing_adduction=swing_adduction,
                                    speed_error=speed_error, hips=self._hips, p=p, ankles=self._ankles, push=push,
                                    com_speed_error=v_com[0] - p.speed_target)
        swing_moments = np.zeros((2, 3))
        if p.swing_compensation > 0 and contact.min() < 0.5:
            m_f, m_e = self._moments(theta_ref, stiffness)
            _, damping = actuator_gains(m_f, m_e, self._walker.actuator)
            swing_moments = hip_actuator_moments(theta_ref=theta_ref, stiffness=stiffness, damping=damping,
                                                 theta=theta, omega=omega, hips=self._hips)
        axes = np.array([[X.rotation() @ a for X, a in zip((f.CalcPoseInWorld(ctx) for f in frames), leg_axes)]
                         for frames, leg_axes in self._hip_axes]).transpose(0, 2, 1)
        gravity = np.zeros((2, 3))
        if p.gravity_roll > 0 or p.gravity_pitch > 0:
            p_com = plant.CalcCenterOfMassPositionInWorld(ctx)
            for i, (legs, p_hip) in enumerate(zip(self._leg_bodies, (f.CalcPoseInWorld(ctx).translation()
                                                                      for f in self._hip_frames))):
                leg_moment = sum(m * (b.EvalPoseInWorld(ctx) @ c) for b, m, c in legs)
                rest = self._mass - self._leg_mass
                gravity[i] = gravity_moment(p_com_rest=(self._mass * p_com - leg_moment) / rest, mass_rest=rest,
                                            p_hip=p_hip, gravity=self._gravity)
        theta_ref = stance_setpoints(theta_ref=theta_ref, theta_base=theta_base, stiffness=stiffness, theta=theta,
                                     contact=contact, weights=weights,
                                     moment=trunk_moment(error, rate, integral, p), axes=axes,
                                     swing_moments=swing_moments, hips=self._hips, p=p, gravity=gravity)
        discrete_state.set_value(self._activation, np.concatenate(self._moments(theta_ref, stiffness)))
        discrete_state.set_value(self._integral, integral_update(integral, error, dt=p.update_period, p=p,
                                                                 walking=contact.sum() > 0))
        discrete_state.set_value(self._speed_integral, [speed_integral_update(
            speed_integral, speed - p.speed_target, dt=p.update_period, p=p)])
        return EventStatus.Succeeded()


def design_actuation(walker, params: BalanceParams):
    """The designed base pattern's actuation: design.yaml with `params.design` on top, for
    the walker's passive curves and the shipped normal gait."""
    cfg = overlay_yaml(yaml.safe_dump(params.design), design.DesignConfig, design.load_design_config(),
                       "controller.params.design")
    designed = design.design_pattern(cfg, walker.scenario.passive, design.load_kinematics())
    missing = sorted({model.generic_dof(j) for j in walker.joints} - set(designed))
    if missing:
        raise ConfigError(f"controller.params.design: no design for {missing[0]}")
    return dc.replace(walker.scenario.actuation, dofs={dof: d.pattern for dof, d in designed.items()})


@control.controller_factory(params=BalanceParams)
def make(walker, **params):
    """The factory (`controller: {factory: balance, params: {...}}`): a BalanceController
    for `walker`, its params checked (load_params)."""
    return BalanceController(walker, load_params(params))
