"""SIMBICON on its own clock: a walker that needs no hand on the HAT.

The recipe is SIMBICON's (Yin, Loken & van de Panne 2007, "SIMBICON: simple biped
locomotion control", ACM Trans. Graph. 26(3)), in 3-D as in Coros, Beaudoin & van de
Panne 2010 ("Generalized biped walking control", ACM Trans. Graph. 29(4)):

- **Its own clock.** A step is a state: one leg stands, the other swings. The swing
  lasts at least `step_time_min` and ends at the swing foot's contact (once it has lifted)
  or at `step_time_max`; the legs then swap (`step_update`). The schedule's 1.85 s cycle
  plays no part: the cadence is the walk's own.
- **Swing leg in the world.** The swing thigh's angle from vertical follows a target
  with SIMBICON's balance feedback θ = θ0 + cd·d + cv·v, where d and v are the centre of
  mass's position over the stance ankle and its velocity along the heading, less
  `speed_reference` (a larger one places the foot less far ahead, and the walk settles
  faster; not at that speed: docs/hand_free.md measures the map); sideways the
  same law, plus a step width (`foot_placement`). The world angles become hip angles
  through the pelvis's tilt (`swing_hip_angles`).
- **Speed.** With `speed_target` set, an integral loop over strides moves the law's
  speed reference until the centre of mass's mean speed over each stride is the goal
  (`speed_loop`, `travel_speed`), the goal ramping from the start's speed (`speed_goal`);
  `gaits` lists the params that differ by speed, interpolated at the goal (`gait_at`),
  since a cadence and stride fit for one speed walk only near it.
- **A line.** With `line_gain` > 0, at each swap the trunk's heading target turns toward
  the start's line by that gain times the centre of mass's sideways offset from it
  (`line_heading`), and the walk steers back as a person does; without it nothing in the
  laws refers to where the walk started, and its sideways position wanders.
- **Trunk through the stance hip.** The HAT's world orientation error is servoed by a
  moment on the pelvis that only the stance hip gives: it takes the swing hip's reaction
  too, τ_stance = -(m_trunk + m_swing) through the hip's three joint axes
  (`stance_hip_moments`). The lumbar holds the HAT on the pelvis.
- **Or the leg holds its rotation** (`stance_hip_yaw` leg): an ellipsoid foot holds a
  moment about the vertical only by its torsional friction, and given the servo's yaw it
  spins (the hand-free walkers' did, about 100° a stance). Then the stance hip's rotation
  holds the hip at 0, its flexion and adduction give the servo's pitch and roll
  (`stance_hip_moments_holding_rotation`), and the swing foot's toes steer: the swing hip
  rotates toward the heading target less the pelvis's yaw (`swing_hip_rotation_target`;
  not bounded: a yaw error past the hip's range asks more than it has).
- **Feet apart** (`foot_clearance`): the swing thigh's sideways target is kept where a
  straight leg would land its ankle that far outward of the stance ankle; the knee's
  flexion in the swing and the hip's rotation are not counted, so it holds at landing.
- **Everything else in joint space**: knees and ankles by PD toward their targets.

Each moment reaches the body only through the paper's actuators (section 2.1): at the
stiffness K = `stiffness` of every joint, `walker.moment_activation` puts the set-point
where the actuator gives the asked moment, cut to the actuator's published peak
(`actuation.strength`); its solve can miss where the set-point would pass the passive
curve's saturation (its docstring says how often), and the actuator's own cut holds
every joint moment within the caps.

What a point per foot cannot do: a foot that touches the ground at one point has no
torsional friction at all; the shipped scenario (`scripts/hand_free/simbicon.yaml`, the
leg holding its rotation) walks the 100 s on hydroelastic feet and falls at 1.59 s on
points.
"""

import dataclasses
import math
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import yaml
from pydrake.math import RollPitchYaw
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import control
from biped_drake.config import ConfigError, defaults_in, overlay_yaml
from biped_drake.hat_control import rotation_vector

SIDES = ("right", "left")
HIP_DOFS = ("flexion", "adduction", "rotation")
STANCE_HIP_YAW = ("trunk", "leg")  # simbicon.yaml says what each does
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
    speed_ramp: float = _default("speed_ramp")
    line_gain: float = _default("line_gain")
    line_yaw_max: float = _default("line_yaw_max")
    lateral_cd: float = _default("lateral_cd")
    lateral_cv: float = _default("lateral_cv")
    step_width: float = _default("step_width")
    foot_clearance: Optional[float] = _default("foot_clearance")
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
_NON_NEGATIVE = ("speed_ki", "line_gain", "line_yaw_max", "early_time", "torso_kp", "torso_kd", "lumbar_kp",
                 "lumbar_kd", "hip_kp", "hip_kd", "hip_rotation_kp", "hip_rotation_kd", "knee_kp", "knee_kd",
                 "ankle_kp", "ankle_kd", "swing_ankle_kd")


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
# loop's too), not the speed loop's goal, which chooses the gait.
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


# ------------------------------------------------------------------------- the laws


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


def step_update(stance, since, lifted, *, t, swing_contact, step_time_min, step_time_max):
    """(stance, since, lifted) after the sample at time t (s): the stance leg (0 right, 1
    left), when its step began (s), and whether the swing foot has left the ground in this
    step. The legs swap once the step has lasted step_time_min and the swing foot, having
    lifted, touches (`swing_contact`), or once it has lasted step_time_max."""
    lifted = lifted or not swing_contact
    elapsed = t - since
    if (elapsed >= step_time_min and lifted and swing_contact) or elapsed >= step_time_max:
        return 1 - stance, t, False
    return stance, since, lifted


def speed_goal(t, *, start, target, ramp):
    """The speed loop's goal (m/s) at time t (s): from `start` toward `target` at `ramp` (m/s²)."""
    return target + math.copysign(max(abs(start - target) - ramp * t, 0.0), start - target)


def travel_speed(displacement, duration, heading):
    """The centre of mass's mean speed (m/s) over a stride: the length of its x-y
    `displacement` (m, the straight line from the stride's start to its end) over `duration`
    (s), negative if it moved against the HAT's `heading` (a unit x-y vector). Not the
    displacement's projection on the heading: the trunk yaws ±14° within a stride, and a
    projection on its heading at the end would read the walk 3 % slow."""
    speed = math.hypot(*displacement) / duration
    return speed if np.dot(displacement, heading) >= 0 else -speed


def speed_loop(integral, *, goal, speed, gain):
    """The speed loop's integral (m/s) after a step, the stride that ended with it having
    gone at `speed` (m/s): moved by `gain` times the error, goal - speed. The law's
    reference is the goal plus this integral, so the walk settles at the goal whatever
    reference that takes."""
    return integral + gain * (goal - speed)


def line_heading(offset, *, gain, most):
    """The trunk's heading target (rad of yaw, world +x at 0) that steers the walk back to
    the start's line from a sideways `offset` (m, the centre of mass's y less the line's):
    -gain·offset, within ±most; exactly 0 (not -0.0) with the gain 0."""
    if gain == 0.0:
        return 0.0
    return max(-most, min(most, -gain * offset))


def foot_placement(base, gain_d, gain_v, d, v):
    """SIMBICON's swing target (rad): base + cd·d + cv·v, with d the centre of mass's
    offset from the stance ankle (m) and v its velocity (m/s)."""
    return base + gain_d * d + gain_v * v


def foot_clearance(sideways, *, outward, hip, stance_ankle, clearance, reach):
    """The swing thigh's sideways target (rad toward +y) kept where the swing ankle lands at
    least `clearance` (m) outward of the stance ankle: a leg of `reach` (m, hip to ankle)
    from the swing hip at lateral position `hip` (m) puts its ankle at hip + reach·sin(angle).
    `outward` is +1 for the left leg (+y), -1 for the right; positions along +y (m)."""
    bound = math.asin(float(np.clip((stance_ankle + outward * clearance - hip) / reach, -1.0, 1.0)))
    return max(sideways, bound) if outward > 0 else min(sideways, bound)


def swing_hip_angles(forward, sideways, *, swing, pelvis_pitch, pelvis_roll):
    """(hip flexion, hip adduction) (rad) that point the swing thigh `forward` (rad, forward
    of vertical) and `sideways` (rad, toward world +y) from a pelvis pitched forward by
    `pelvis_pitch` and rolled by `pelvis_roll` (rad, about world +x): the thigh's world
    angle is the hip angle minus the pelvis's pitch sagittally, and the adduction (which
    moves the right foot toward +y, the left toward -y) plus the roll sideways."""
    flexion = forward + pelvis_pitch
    adduction = sideways - pelvis_roll if swing == 0 else pelvis_roll - sideways
    return flexion, adduction


def stance_hip_moments(trunk_moment, swing_axes, swing_moments, stance_axes):
    """The stance hip's three joint moments (N·m) that, with the swing hip's
    `swing_moments` on the joints of world axes `swing_axes` (3x3, a column per joint),
    put `trunk_moment` (world, N·m) on the pelvis. A hip's joint moments τ put A·τ on the
    thigh and -A·τ on the pelvis, so the stance hip's A_st·τ_st = -(m + A_sw·τ_sw)."""
    return np.linalg.solve(stance_axes, -(trunk_moment + swing_axes @ swing_moments))


def stance_hip_moments_holding_rotation(trunk_moment, swing_axes, swing_moments, stance_axes, rotation_moment):
    """The stance hip's three joint moments (N·m) when its rotation joint gives
    `rotation_moment` (its own hold) instead of the trunk's yaw: the flexion and adduction
    put the x and y (world) components of `trunk_moment` on the pelvis, with the swing
    hip's reaction and the rotation joint's own (`stance_hip_moments`' balance, its z row
    left out)."""
    rest = -(trunk_moment + swing_axes @ swing_moments) - stance_axes[:, 2] * rotation_moment
    flexion, adduction = np.linalg.solve(stance_axes[:2, :2], rest[:2])
    return np.array([flexion, adduction, rotation_moment])


def swing_hip_rotation_target(heading_error, *, swing):
    """The swing hip's rotation (rad, internal +) that turns its foot's toes by
    `heading_error` (rad, +: toward the left, about world z) from the pelvis's heading:
    internal rotation turns the right foot's toes left and the left foot's right."""
    return heading_error if swing == 0 else -heading_error


def pd(kp, kd, target, angle, rate):
    return kp * (target - angle) - kd * rate


# --------------------------------------------------------------------- the LeafSystem


class SimbiconController(LeafSystem):
    """The controller (module docstring).

    .. pydrake_system::

        name: SimbiconController
        input_ports:
        - state
        - contact
        - body_poses
        - body_spatial_velocities
        - center_of_mass
        output_ports:
        - activation

    ``state``: the sensed [q; v]. ``contact``: the GaitPhaseEstimator's, right then left
    (1/0). ``body_poses``, ``body_spatial_velocities``, ``center_of_mass``: the sensed
    state's kinematics. ``activation``: 2n moments (N·m, >= 0), computed from the inputs
    at each step (no hold); the step's state is updated every plant step.
    """

    def __init__(self, walker, params: SimbiconParams):
        super().__init__()
        self._p = params
        self._walker = walker
        plant = walker.plant
        index = walker.index
        self._hip = [[index(f"{s}_hip_{d}") for d in HIP_DOFS] for s in SIDES]
        self._knee = [index(f"{s}_knee") for s in SIDES]
        self._ankle = [index(f"{s}_ankle") for s in SIDES]
        self._lumbar = [index(f"lumbar_{d}") for d in ("extension", "lateral_bending", "axial_rotation")]
        self._hat = plant.GetBodyByName("hat").index()
        self._pelvis = plant.GetBodyByName("pelvis").index()
        self._feet = [plant.GetBodyByName(f"{s}_foot").index() for s in SIDES]
        # Per leg: each hip joint's (parent body, its frame's pose in that body, its axis there).
        hip_joints = [[plant.GetJointByName(f"{s}_hip_{d}") for d in HIP_DOFS] for s in SIDES]
        self._hip_axes = [[(j.frame_on_parent().body().index(), j.frame_on_parent().GetFixedPoseInBodyFrame(),
                            j.revolute_axis()) for j in leg] for leg in hip_joints]
        # The last gait's ((speed, heading), params, what they fix).
        self._gait = ((None, 0.0), *self._derived(params, 0.0))

        self._state_port = self.DeclareVectorInputPort("state", plant.num_positions() + plant.num_velocities())
        self._contact_port = self.DeclareVectorInputPort("contact", 2)
        self._poses_port = self.DeclareAbstractInputPort("body_poses", plant.get_body_poses_output_port().Allocate())
        self._velocities_port = self.DeclareAbstractInputPort(
            "body_spatial_velocities", plant.get_body_spatial_velocities_output_port().Allocate())
        self._com_port = self.DeclareVectorInputPort("center_of_mass", 6)
        # [stance (0 right, 1 left), when its step began (s), the swing foot has lifted (1/0)]
        self._step = self.DeclareDiscreteState([float(SIDES.index(params.first_stance)), 0.0, 0.0])
        # The centre of mass's forward speed at the first sample (m/s; the speed loop's goal
        # starts there), NaN before it.
        self._first_speed = self.DeclareDiscreteState([math.nan])
        # [x, y (m) of the centre of mass when this step began; x, y (m) and time (s) when the
        # step before began], NaN before they did: the stride the speed loop measures.
        self._stride = self.DeclareDiscreteState(np.full(5, math.nan))
        self._speed_integral = self.DeclareDiscreteState([0.0])  # m/s
        # [the start's line: the centre of mass's y (m) at the first sample, NaN before it;
        # the trunk's heading target (rad)]
        self._line = self.DeclareDiscreteState([math.nan, 0.0])
        self.DeclarePeriodicDiscreteUpdateEvent(plant.time_step(), 0.0, self._update_step)
        self.DeclareVectorOutputPort("activation", 2 * walker.n, self._calc_activation)

    def _update_step(self, context, discrete_state):
        goal, t = self._goal(context), context.get_time()
        p = self._gait_at(goal, context.get_discrete_state(self._line).GetAtIndex(1))[0]
        stance, since, lifted = context.get_discrete_state(self._step).get_value()
        swing_contact = self._contact_port.Eval(context)[1 - int(stance)] > 0.5
        new_stance, new_since, lifted = step_update(int(stance), since, lifted > 0.5, t=t, swing_contact=swing_contact,
                                                    step_time_min=p.step_time_min, step_time_max=p.step_time_max)
        discrete_state.set_value(self._step, [float(new_stance), new_since, float(lifted)])
        swapped = new_since != since
        if p.speed_target is not None:
            self._update_speed_loop(context, discrete_state, p, since, goal, swapped=swapped)
        self._update_line(context, discrete_state, p, swapped=swapped)
        return EventStatus.Succeeded()

    def _update_line(self, context, discrete_state, p, *, swapped):
        """Keeps the start's line (a gait may turn the steering on later); at a swap, the
        next step's heading toward it (world +x with line_gain 0)."""
        line, heading = context.get_discrete_state(self._line).get_value()
        y = self._com_port.Eval(context)[1]
        line = y if math.isnan(line) else line
        if swapped:
            heading = line_heading(y - line, gain=p.line_gain, most=p.line_yaw_max)
        discrete_state.set_value(self._line, [line, heading])

    def _update_speed_loop(self, context, discrete_state, p, since, goal, *, swapped):
        """Keeps the first sample's speed and where each step began; at a swap, the
        integral's step over the stride that ends here (the first step alone)."""
        t, com = context.get_time(), self._com_port.Eval(context)
        discrete_state.set_value(self._first_speed, [self._first_sample_speed(context)])
        x, y, *before = context.get_discrete_state(self._stride).get_value()
        start = np.array([x, y]) if not math.isnan(x) else com[:2]
        if swapped:
            stride_start, stride_began = (start, since) if math.isnan(before[2]) else (before[:2], before[2])
            speed = travel_speed(com[:2] - stride_start, t - stride_began, self._heading(context))
            integral = context.get_discrete_state(self._speed_integral).GetAtIndex(0)
            discrete_state.set_value(self._speed_integral, [speed_loop(
                integral, goal=goal, speed=speed, gain=p.speed_ki)])
            before, start = [*start, since], com[:2]
        discrete_state.set_value(self._stride, [*start, *before])

    def _first_sample_speed(self, context):
        """The centre of mass's forward speed (m/s) at the first sample (its own, before the
        first update has kept it)."""
        first_speed = context.get_discrete_state(self._first_speed).GetAtIndex(0)
        if not math.isnan(first_speed):
            return first_speed
        return float(np.dot(self._com_port.Eval(context)[3:5], self._heading(context)))

    def _heading(self, context):
        """The HAT's heading: a unit vector in the world's x-y plane."""
        yaw = RollPitchYaw(self._poses_port.Eval(context)[self._hat].rotation()).yaw_angle()
        return np.array([math.cos(yaw), math.sin(yaw)])

    def _goal(self, context):
        """The speed loop's goal (m/s) now, or None with the loop off."""
        if self._p.speed_target is None:
            return None
        return speed_goal(context.get_time(), start=self._first_sample_speed(context), target=self._p.speed_target,
                          ramp=self._p.speed_ramp)

    def _derived(self, p, heading):
        """(p, R_RefW, the stiffness per joint): the trunk holds the `heading` (rad of yaw; the
        start's, world +x, unless the line steers it), leaned forward by torso_lean."""
        R_RefW = RollPitchYaw(0.0, p.torso_lean, heading).ToRotationMatrix().inverse()
        return p, R_RefW, np.full(self._walker.n, p.stiffness)

    def _gait_at(self, goal, heading):
        """(params, R_RefW, stiffness) of the gait at the loop's `goal` (as given with no gaits)
        and the trunk's `heading`, computed again only when either moves."""
        key = (goal if self._p.gaits else None, heading)
        if key != self._gait[0]:
            self._gait = (key, *self._derived(gait_at(self._p, goal), heading))
        return self._gait[1:]

    def _speed_reference(self, context, goal):
        """The law's speed reference (m/s): speed_reference, or the loop's goal plus its integral."""
        if goal is None:
            return self._p.speed_reference
        return goal + context.get_discrete_state(self._speed_integral).GetAtIndex(0)

    def _calc_activation(self, context, output):
        goal, walker = self._goal(context), self._walker
        heading_target = context.get_discrete_state(self._line).GetAtIndex(1)
        p, R_RefW, stiffness = self._gait_at(goal, heading_target)
        stance, since, _ = context.get_discrete_state(self._step).get_value()
        stance = int(stance)
        swing = 1 - stance
        early = context.get_time() - since < p.early_time
        x = self._state_port.Eval(context)
        theta, omega = x[walker.q_index], x[walker.rate_index]
        poses = self._poses_port.Eval(context)
        com = self._com_port.Eval(context)

        R_WH = poses[self._hat].rotation()
        yaw = RollPitchYaw(R_WH).yaw_angle()
        heading = np.array([[math.cos(yaw), math.sin(yaw)], [-math.sin(yaw), math.cos(yaw)]])
        d_forward, d_sideways = heading @ (com[:2] - poses[self._feet[stance]].translation()[:2])
        v_forward, v_sideways = heading @ com[3:5]
        pelvis = RollPitchYaw(poses[self._pelvis].rotation())

        moment = np.zeros(walker.n)
        for j in self._lumbar:
            moment[j] = pd(p.lumbar_kp, p.lumbar_kd, 0.0, theta[j], omega[j])
        flexion, adduction, rotation = self._hip[swing]
        width = p.step_width if swing == 1 else -p.step_width  # outward: -y for the right foot
        forward = foot_placement(p.swing_hip_early if early else p.swing_hip_late, p.cd, p.cv, d_forward,
                                 v_forward - self._speed_reference(context, goal))
        sideways = foot_placement(width, p.lateral_cd, p.lateral_cv, d_sideways, v_sideways)
        if p.foot_clearance is not None:
            hip = (poses[self._hip_axes[swing][0][0]] @ self._hip_axes[swing][0][1]).translation()
            ankle = poses[self._feet[swing]].translation()
            sideways = foot_clearance(sideways, outward=1 if swing == 1 else -1, hip=(heading @ hip[:2])[1],
                                      stance_ankle=(heading @ poses[self._feet[stance]].translation()[:2])[1],
                                      clearance=p.foot_clearance, reach=np.linalg.norm(ankle - hip))
        flexion_target, adduction_target = swing_hip_angles(forward, sideways, swing=swing,
                                                            pelvis_pitch=pelvis.pitch_angle(),
                                                            pelvis_roll=pelvis.roll_angle())
        moment[flexion] = pd(p.hip_kp, p.hip_kd, flexion_target, theta[flexion], omega[flexion])
        moment[adduction] = pd(p.hip_kp, p.hip_kd, adduction_target, theta[adduction], omega[adduction])
        toes = 0.0
        if p.stance_hip_yaw == "leg":
            toes = swing_hip_rotation_target(math.remainder(heading_target - pelvis.yaw_angle(), 2 * math.pi),
                                             swing=swing)
        moment[rotation] = pd(p.hip_rotation_kp, p.hip_rotation_kd, toes, theta[rotation], omega[rotation])
        for joint, target, kp, kd in (
                (self._knee[swing], p.swing_knee_early if early else p.swing_knee_late, p.knee_kp, p.knee_kd),
                (self._ankle[swing], p.swing_ankle, p.ankle_kp, p.swing_ankle_kd),
                (self._knee[stance], p.stance_knee, p.knee_kp, p.knee_kd),
                (self._ankle[stance], p.stance_ankle, p.ankle_kp, p.ankle_kd)):
            moment[joint] = pd(kp, kd, target, theta[joint], omega[joint])

        error = np.array(rotation_vector((R_WH @ R_RefW).matrix()))
        rate = self._velocities_port.Eval(context)[self._hat].rotational()
        axes = [np.array([(poses[body] @ X_BF).rotation() @ axis for body, X_BF, axis in leg]).T
                for leg in self._hip_axes]
        trunk = -p.torso_kp * error - p.torso_kd * rate
        if p.stance_hip_yaw == "trunk":
            moment[self._hip[stance]] = stance_hip_moments(trunk, axes[swing], moment[self._hip[swing]], axes[stance])
        else:
            hold = self._hip[stance][2]
            moment[self._hip[stance]] = stance_hip_moments_holding_rotation(
                trunk, axes[swing], moment[self._hip[swing]], axes[stance],
                pd(p.hip_rotation_kp, p.hip_rotation_kd, 0.0, theta[hold], omega[hold]))
        output.SetFromVector(walker.moment_activation(moment, theta, omega, stiffness))


@control.controller_factory(params=SimbiconParams)
def make(walker, **params):
    """The factory (`controller: {factory: simbicon, params: {...}}`)."""
    return SimbiconController(walker, load_params(params))
