"""The balance controller as a LeafSystem: it reads the walk, applies the rules of `laws`
and asks the actuators for the result through the Walker's equilibrium-point map."""

import math

import numpy as np
from pydrake.math import RollPitchYaw
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import control
from biped_drake.actuators import actuator_gains
from biped_drake.controllers.balance.laws import (SIDES, HipIndices, feet_apart, gravity_moment, hip_actuator_moments,
                                                  integral_update, lateral_foot_target, push_off_shift,
                                                  speed_integral_update, stance_setpoints, stance_weights,
                                                  stride_speed, swing_hip_adduction, swing_setpoints, trunk_moment)
from biped_drake.controllers.balance.params import BalanceParams, load_params
from biped_drake.hat_control import rotation_vector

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
        - body_poses
        - body_spatial_velocities
        - center_of_mass
        - feedforward_activation (with base_pattern: feedforward only)
        output_ports:
        - activation

    ``state``: the sensed [q; v]. ``contact``, ``phase``: the GaitPhaseEstimator's, (2,)
    right then left (1/0; %). ``stride_length``, ``cycle_time``: the estimator's (m, s).
    ``heel_strikes``: the estimator's count per leg. ``body_poses``,
    ``body_spatial_velocities``, ``center_of_mass``: the sensed state's kinematics.
    ``feedforward_activation``: the schedule's 2n moments (N·m).
    ``activation``: 2n moments (N·m, >= 0), the n flexors then the n extensors of
    `diagram.actuated_joints(scenario)`, held between updates every `update_period` s.
    """

    def __init__(self, walker, params: BalanceParams):
        super().__init__()
        self._p = params
        self._walker = walker
        plant = walker.plant
        joints = walker.joints
        self._n = n = walker.n
        self._hips = HipIndices.of(joints)
        self._ankles = np.array([walker.index(f"{side}_ankle") for side in SIDES])
        if params.base_pattern == "design":
            self._theta_rows, self._k_rows, self._table = walker.setpoint_table(walker.designed_actuation(
                params.design, where="controller.params.design"))
            widths = np.diff(self._table.edges)
            for j in self._hips.flexion:
                mean = widths @ self._theta_rows[:, j]
                self._theta_rows[:, j] = mean + params.hip_amplitude * (self._theta_rows[:, j] - mean)
            self._feedforward = None
            self._phase_port = None
        else:
            self._table = None
            self._feedforward = self.DeclareVectorInputPort("feedforward_activation", 2 * n)

        self._hat = plant.GetBodyByName("hat").index()
        self._pelvis = plant.GetBodyByName("pelvis").index()
        self._feet = [plant.GetBodyByName(f"{side}_foot").index() for side in SIDES]
        self._hip_frames = [plant.GetJointByName(f"{side}_hip_flexion").frame_on_parent() for side in SIDES]
        # Per leg: the hip joints' frames on their parents and their axes there.
        hip_joints = [[plant.GetJointByName(f"{side}_hip_{dof}") for dof in ("flexion", "adduction", "rotation")]
                      for side in SIDES]
        # Per leg: (body, mass, centre of mass in the body frame) of its segments.
        self._leg_bodies = [[(b.index(), b.default_mass(), b.default_com()) for b in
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
        self._poses_port = self.DeclareAbstractInputPort("body_poses", plant.get_body_poses_output_port().Allocate())
        self._velocities_port = self.DeclareAbstractInputPort(
            "body_spatial_velocities", plant.get_body_spatial_velocities_output_port().Allocate())
        self._com_port = self.DeclareVectorInputPort("center_of_mass", 6)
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
        p = self._p
        x = self._state_port.Eval(context)
        contact = self._contact_port.Eval(context)
        phase = self._gait_phase_port.Eval(context)
        poses = self._poses_port.Eval(context)
        com = self._com_port.Eval(context)
        p_com, v_com = com[:3], com[3:]

        def pose(frame):  # X_WF of a frame fixed on a body
            return poses[frame.body().index()] @ frame.GetFixedPoseInBodyFrame()

        theta_base, stiffness = self._base(context)
        theta, omega = x[self._walker.q_index], x[self._walker.rate_index]

        error = np.array(rotation_vector(poses[self._hat].rotation().matrix() @ self._R_WRef.T))
        rate = self._velocities_port.Eval(context)[self._hat].rotational()
        integral = context.get_discrete_state(self._integral).get_value()
        weights = stance_weights(contact, phase, ramp_in_percent=p.ramp_in_percent,
                                 stance_end_percent=p.stance_end_percent, ramp_out_percent=p.ramp_out_percent)

        swing_adduction = np.zeros(2)
        if p.lateral_weight > 0:
            target = lateral_foot_target(y_com=p_com[1], vy_com=v_com[1], y_ref=self._y_ref, omega0=self._omega0,
                                         offset=p.lateral_offset, gain=p.lateral_gain)
            if p.foot_clearance is not None:
                target = feet_apart(target, [poses[foot].translation()[1] for foot in self._feet], p.foot_clearance)
            p_hip = np.array([pose(f).translation() for f in self._hip_frames])
            roll = RollPitchYaw(poses[self._pelvis].rotation()).roll_angle()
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
        axes = np.array([[X.rotation() @ a for X, a in zip((pose(f) for f in frames), leg_axes)]
                         for frames, leg_axes in self._hip_axes]).transpose(0, 2, 1)
        gravity = np.zeros((2, 3))
        if p.gravity_roll > 0 or p.gravity_pitch > 0:
            for i, (legs, p_hip) in enumerate(zip(self._leg_bodies, (pose(f).translation()
                                                                      for f in self._hip_frames))):
                leg_moment = sum(m * (poses[b] @ c) for b, m, c in legs)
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


@control.controller_factory(params=BalanceParams)
def make(walker, **params):
    """The factory (`controller: {factory: balance, params: {...}}`): a BalanceController
    for `walker`, its params checked (load_params)."""
    return BalanceController(walker, load_params(params))
