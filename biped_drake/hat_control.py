"""The upper-body (HAT) controller (Skelly & Chizeck 2001, section 2).

An external wrench applied at the whole-body centre of mass: PD moments on the HAT's
three rotations toward a reference orientation, a PD force along world y toward the
starting lateral position, and a force along x from the forward velocity only,
F_x = -k_v (v_x - v_ref); the forward position is free and there is no vertical force,
so the legs carry the whole weight.
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RollPitchYaw
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import LeafSystem

from biped_drake.config import HatControllerConfig


def rotation_vector(R):
    """The axis·angle (rad) of the rotation matrix R (angle in [0, π)), as 3 floats."""
    # Scalar arithmetic: this runs every step, and 3x3 numpy temporaries cost more.
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R.tolist()
    angle = math.acos(min(1.0, max(-1.0, 0.5 * (r00 + r11 + r22 - 1.0))))
    # (R - Rᵀ)/2 holds sin(angle)·axis; angle/sin(angle) -> 1 as angle -> 0.
    scale = 0.5 * (angle / math.sin(angle) if angle > 1e-9 else 1.0)
    return scale * (r21 - r12), scale * (r02 - r20), scale * (r10 - r01)


def hat_wrench(*, R_error, w_WH, p_WCm, v_WCm, y_ref, gains: HatControllerConfig):
    """[moment; force] in world (N·m, N) on the HAT, both applied at the centre of mass.

    R_error = R_WH·R_WRefᵀ: the HAT's orientation relative to its reference, in world;
    w_WH: the HAT's angular velocity (rad/s); p_WCm, v_WCm: the whole-body centre of mass
    position (m) and velocity (m/s); y_ref the reference lateral position (m).
    """
    ex, ey, ez = rotation_vector(R_error)
    wx, wy, wz = w_WH.tolist()
    kp, kd = gains.rotation_kp, gains.rotation_kd
    return np.array([
        -kp * ex - kd * wx,
        -kp * ey - kd * wy,
        -kp * ez - kd * wz,
        -gains.forward_kv * (float(v_WCm[0]) - gains.forward_v_ref),
        -gains.lateral_kp * (float(p_WCm[1]) - y_ref) - gains.lateral_kd * float(v_WCm[1]),
        0.0,
    ])


def hat_power(wrench, w_WH, v_WQ):
    """The hand's power (W) on the HAT, P = M·ω + F·v, per sample: `wrench` (..., 6) as
    `hat_wrench` lays it out, [moment; force] in world at the point Q; w_WH (..., 3) the
    HAT's angular velocity (rad/s) and v_WQ (..., 3) the velocity (m/s) of Q as a point
    of the HAT (the HAT-fixed point at the whole-body centre of mass, not the centre of
    mass's own velocity), both in world. Negative: the hand brakes the body."""
    wrench = np.asarray(wrench, float)
    return np.einsum("...i,...i->...", wrench[..., :3], w_WH) + np.einsum("...i,...i->...", wrench[..., 3:], v_WQ)


class HatPdController(LeafSystem):
    """The HAT PD controller.

    .. pydrake_system::

        name: HatPdController
        input_ports:
        - state
        output_ports:
        - spatial_forces
        - wrench

    ``state``: the plant's [q; v]. ``spatial_forces``: one ExternallyAppliedSpatialForce
    on the HAT body at the whole-body centre of mass, for the plant's
    ``applied_spatial_force`` port. ``wrench``: the same as 6 numbers, moment xyz (N·m)
    then force xyz (N), in world.
    """

    def __init__(self, plant, gains: HatControllerConfig, y_ref):
        super().__init__()
        self._plant = plant
        self._gains = gains
        self._R_RefW = RollPitchYaw(gains.reference_rpy).ToRotationMatrix().inverse().matrix()
        self._y_ref = float(y_ref)
        self._hat = plant.GetBodyByName("hat")
        # One force, refilled at every evaluation: set_value copies it into the output.
        self._applied = ExternallyAppliedSpatialForce()
        self._applied.body_index = self._hat.index()
        # A scratch plant context, overwritten from the input at every evaluation (it
        # carries nothing from one evaluation to the next).
        self._plant_context = plant.CreateDefaultContext()
        nx = plant.num_positions() + plant.num_velocities()
        self._state_port = self.DeclareVectorInputPort("state", nx)
        self._spatial_forces_port = self.DeclareAbstractOutputPort(
            "spatial_forces",
            lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_spatial_forces,
            prerequisites_of_calc={self._state_port.ticket()},
        )
        # Read from the cached spatial force (a function of the state alone), so logging it
        # costs no second evaluation.
        self.DeclareVectorOutputPort(
            "wrench", 6, self._calc_wrench, prerequisites_of_calc={self._state_port.ticket()}
        )

    def _calc_spatial_forces(self, context, output):
        plant, ctx = self._plant, self._plant_context
        plant.SetPositionsAndVelocities(ctx, self._state_port.Eval(context))
        # [R_WH | p_WH] in one call; numpy 3x3 products: cheaper than RotationMatrix and RigidTransform calls.
        X_WH = self._hat.EvalPoseInWorld(ctx).GetAsMatrix34()
        R_WH, p_WH = X_WH[:, :3], X_WH[:, 3]
        w_WH = self._hat.EvalSpatialVelocityInWorld(ctx).rotational()
        p_WCm = plant.CalcCenterOfMassPositionInWorld(ctx)
        v_WCm = plant.CalcCenterOfMassTranslationalVelocityInWorld(ctx)
        applied = self._applied
        applied.p_BoBq_B = (p_WCm - p_WH) @ R_WH  # R_WHᵀ·p_HoCm_W: the CoM in the HAT frame
        applied.F_Bq_W = SpatialForce(hat_wrench(R_error=R_WH @ self._R_RefW, w_WH=w_WH, p_WCm=p_WCm, v_WCm=v_WCm,
                                                 y_ref=self._y_ref, gains=self._gains))  # R_WH·R_WRefᵀ
        output.set_value([applied])

    def _calc_wrench(self, context, output):
        (applied,) = self._spatial_forces_port.Eval(context)
        output.SetFromVector(applied.F_Bq_W.get_coeffs())
