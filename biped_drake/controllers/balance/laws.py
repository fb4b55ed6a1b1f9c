"""The balance controller's rules, each a pure function of what it reads (the package
docstring says what each rule is for and where it comes from)."""

import dataclasses as dc

import numpy as np

from biped_drake.controllers.balance.params import BalanceParams

SIDES = ("right", "left")
# Per leg, right then left: the sign that mirrors hip adduction and rotation (their axes
# are +x, +z on the right, -x, -z on the left, model.py), and the world y direction of
# the leg's side (the left is +y).
MIRROR = np.array([1.0, -1.0])
SIDE_Y = np.array([-1.0, 1.0])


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


def feet_apart(y_target, ankle_y, clearance):
    """(2,) world y (m) of the feet's targets (right, left) kept where each foot lands at
    least `clearance` (m) outward of the other's ankle (`ankle_y`: (2,) world y, right,
    left): the right's at most the left ankle's less it, the left's at least the right
    ankle's plus it."""
    return np.array([min(y_target[0], ankle_y[1] - clearance), max(y_target[1], ankle_y[0] + clearance)])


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
