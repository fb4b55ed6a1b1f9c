"""The SIMBICON controller's laws, pure functions of numbers (the package's docstring says
what each does in the walk)."""

import math

import numpy as np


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


def speed_loop(integral, *, goal, speed, gain, error_max=None):
    """The speed loop's integral (m/s) after a step, the stride that ended with it having
    gone at `speed` (m/s): moved by `gain` times the error, goal - speed, cut to
    ±`error_max` (m/s; None: not cut). The law's reference is the goal plus this integral,
    so the walk settles at the goal whatever reference that takes; the cut keeps a stride
    that a push stopped from winding the integral up, after which the walk would run."""
    error = goal - speed
    if error_max is not None:  # the error first: a NaN stays NaN
        error = min(max(error, -error_max), error_max)
    return integral + gain * error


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


def beyond_band(v, band):
    """The part of `v` beyond ±`band` (m/s): 0 within it, v - band·sign(v) outside, so a gain
    on it acts on a push's velocity and not on the walk's own sway."""
    return math.copysign(max(abs(v) - band, 0.0), v)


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


def hip_moment(axes, joint_moments):
    """The moment (world, N·m) that a hip's three joint moments put on its thigh (and minus
    it on the pelvis). The joints share one centre and the links between them are massless,
    so each joint's moment is that moment's part along its axis: τ = Aᵀ·M (τ = Jᵀ·w), with
    `axes` A (3x3, world, a column per joint). A·τ is the same only where the axes are
    orthogonal, at zero adduction."""
    return np.linalg.solve(axes.T, joint_moments)


def stance_hip_moments(trunk_moment, swing_axes, swing_moments, stance_axes):
    """The stance hip's three joint moments (N·m) that, with the swing hip's
    `swing_moments` on the joints of world axes `swing_axes` (3x3, a column per joint),
    put `trunk_moment` (world, N·m) on the pelvis: the stance thigh must get
    M = -(m + M_sw), `hip_moment`'s, so τ_st = A_stᵀ·M."""
    return stance_axes.T @ -(trunk_moment + hip_moment(swing_axes, swing_moments))


def stance_hip_moments_holding_rotation(trunk_moment, swing_axes, swing_moments, stance_axes, rotation_moment):
    """The stance hip's three joint moments (N·m) when its rotation joint gives
    `rotation_moment` (its own hold) instead of the trunk's yaw: the moment on the thigh
    has `stance_hip_moments`' x and y (world), the trunk's pitch and roll on the pelvis, and
    the z that makes its part along the rotation axis the hold's. The rotation axis runs
    along the thigh, so a flexed or abducted thigh tilts it and that z takes up the pitch
    and roll moments' parts along it: the foot's friction must hold that twist. Undefined
    with the rotation axis horizontal (the thigh flexed 90°)."""
    moment = -(trunk_moment + hip_moment(swing_axes, swing_moments))
    rotation = stance_axes[:, 2]
    moment[2] = (rotation_moment - rotation[:2] @ moment[:2]) / rotation[2]
    return stance_axes.T @ moment


def stance_hip_moments_holding_vertical(trunk_moment, swing_axes, swing_moments, stance_axes, vertical_moment):
    """The stance hip's three joint moments (N·m) that put the trunk's pitch and roll on the
    pelvis (`stance_hip_moments`' x and y, world) and, on the stance thigh, only
    `vertical_moment` about the world vertical: with the rotation joint held instead
    (`stance_hip_moments_holding_rotation`) a tilted thigh also gets part of the pitch and
    roll moments about the vertical."""
    moment = -(trunk_moment + hip_moment(swing_axes, swing_moments))
    moment[2] = vertical_moment
    return stance_axes.T @ moment


def swing_hip_rotation_target(heading_error, *, swing):
    """The swing hip's rotation (rad, internal +) that turns its foot's toes by
    `heading_error` (rad, +: toward the left, about world z) from the pelvis's heading:
    internal rotation turns the right foot's toes left and the left foot's right."""
    return heading_error if swing == 0 else -heading_error


def trunk_counter_rotation(gain, flexion, flexion_rate):
    """(target (rad), its rate (rad/s)) of the lumbar's axial rotation (+: the HAT turns
    left on the pelvis, about +z) that turns the trunk against the legs, as a person's
    shoulders turn against the pelvis with the arms' swing: `gain` times the left hip's
    flexion less the right's, so a right leg forward turns the HAT right. `flexion`,
    `flexion_rate`: the hips' (right, left), rad and rad/s."""
    return gain * (flexion[1] - flexion[0]), gain * (flexion_rate[1] - flexion_rate[0])


def pd(kp, kd, target, angle, rate):
    return kp * (target - angle) - kd * rate
