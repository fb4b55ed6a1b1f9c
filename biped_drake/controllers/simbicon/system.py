"""The SIMBICON controller's LeafSystem: the laws on the sensed state at every plant step."""

import math

import numpy as np
from pydrake.math import RollPitchYaw
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import control
from biped_drake.controllers.simbicon.laws import (beyond_band, foot_clearance, foot_placement, line_heading, pd,
                                                   speed_goal, speed_loop, stance_hip_moments,
                                                   stance_hip_moments_holding_rotation,
                                                   stance_hip_moments_holding_vertical, step_update, swing_hip_angles,
                                                   swing_hip_rotation_target, travel_speed, trunk_counter_rotation)
from biped_drake.controllers.simbicon.params import SIDES, SimbiconParams, gait_at, load_params
from biped_drake.hat_control import rotation_vector

HIP_DOFS = ("flexion", "adduction", "rotation")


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
        self._hip_flexions = [leg[0] for leg in self._hip]  # (right, left), as trunk_counter_rotation takes them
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
                integral, goal=goal, speed=speed, gain=p.speed_ki, error_max=p.speed_error_max)])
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
        if p.trunk_counter_rotation:
            axial, flexions = self._lumbar[2], self._hip_flexions
            twist, twist_rate = trunk_counter_rotation(p.trunk_counter_rotation, theta[flexions], omega[flexions])
            moment[axial] = pd(p.lumbar_kp, p.lumbar_kd, twist, theta[axial], omega[axial] - twist_rate)
        flexion, adduction, rotation = self._hip[swing]
        width = p.step_width if swing == 1 else -p.step_width  # outward: -y for the right foot
        forward = foot_placement(p.swing_hip_early if early else p.swing_hip_late, p.cd, p.cv, d_forward,
                                 v_forward - self._speed_reference(context, goal))
        sideways = (foot_placement(width, p.lateral_cd, p.lateral_cv, d_sideways, v_sideways)
                    + p.lateral_cv_push * beyond_band(v_sideways, p.lateral_push_band))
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
        if p.stance_hip_yaw != "trunk":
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
            holding = pd(p.hip_rotation_kp, p.hip_rotation_kd, 0.0, theta[hold], omega[hold])
            if p.stance_hip_yaw == "leg":
                moment[self._hip[stance]] = stance_hip_moments_holding_rotation(
                    trunk, axes[swing], moment[self._hip[swing]], axes[stance], holding)
            else:  # the hold's moment about the vertical, as its rotation axis would put it there
                moment[self._hip[stance]] = stance_hip_moments_holding_vertical(
                    trunk, axes[swing], moment[self._hip[swing]], axes[stance], axes[stance][2, 2] * holding)
        output.SetFromVector(walker.moment_activation(moment, theta, omega, stiffness))


@control.controller_factory(params=SimbiconParams)
def make(walker, **params):
    """The factory (`controller: {factory: simbicon, params: {...}}`)."""
    return SimbiconController(walker, load_params(params))
