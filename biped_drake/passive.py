"""Passive joint moments (Skelly & Chizeck 2001, section 2, equation 1).

Each of the 13 joint DOFs resists motion with a double exponential of its angle θ:

    M(θ) = a1·exp(-k1(θ - θ1)) - a2·exp(-k2(θ - θ2)),   k1 > 0 > k2,

the first term resisting extension (positive, flexing) and the second resisting flexion.
The paper uses one such curve for motion from extension to flexion and another for
flexion to extension, and their mean near zero velocity. Published data give only the
mean curve, so we estimate the two branches by scaling the term that resists the motion
by (1 + h) and the other by (1 - h): their mean is the published curve exactly, and the
loop width grows with the moment, as tissue hysteresis does. For |ω| < ω_band the moment
blends linearly from one branch to the other, so it stays continuous in ω.

Each exponential saturates at `moment_cap`: past the angle where it gets there the
joint's position limit (implicit in Drake's discrete solver) takes over, because an
explicit exponential stiffness would destabilise the discrete step.
"""

import dataclasses
import functools

import numpy as np
from pydrake.systems.framework import LeafSystem

from biped_drake import model


@dataclasses.dataclass(frozen=True)
class PassiveParams:
    """Per-joint arrays (one entry per joint, in `joint_names` order)."""

    joint_names: tuple
    a1: np.ndarray  # N·m
    k1: np.ndarray  # 1/rad
    theta1: np.ndarray  # rad
    a2: np.ndarray
    k2: np.ndarray
    theta2: np.ndarray
    hysteresis_fraction: float  # 1
    velocity_band: float  # rad/s
    moment_cap: float  # N·m

    @functools.cached_property
    def saturation_angles(self):
        """(lower, upper) rad: where the first and the second exponential reach the cap."""
        lower = self.theta1 - np.log(self.moment_cap / self.a1) / self.k1
        upper = self.theta2 - np.log(self.moment_cap / self.a2) / self.k2
        return lower, upper

    @functools.cached_property
    def exponent_coefficients(self):
        """(offset, slope, ln cap) with ln T_i = offset_i + slope_i·θ for both terms i."""
        offset = np.stack([np.log(self.a1) + self.k1 * self.theta1, np.log(self.a2) + self.k2 * self.theta2])
        return offset, -np.stack([self.k1, self.k2]), np.log(self.moment_cap)

    @staticmethod
    def from_config(config, joint_names=model.JOINT_NAMES):
        dofs = [config.dofs[model.generic_dof(j)] for j in joint_names]

        def column(field):
            return np.array([getattr(d, field) for d in dofs], dtype=float)

        return PassiveParams(
            tuple(joint_names),
            column("a1"),
            column("k1"),
            column("theta1"),
            column("a2"),
            column("k2"),
            column("theta2"),
            float(config.hysteresis_fraction),
            float(config.velocity_band),
            float(config.moment_cap),
        )


def _terms(theta, p: PassiveParams):
    """The two exponential magnitudes (both >= 0), each saturated at the cap."""
    # Both terms in one exp: T = exp(min(ln a + k·θ0 - k·θ, ln cap)); the min in the
    # exponent is the cap, and it also keeps exp from overflowing far past the range.
    offset, slope, log_cap = p.exponent_coefficients
    return np.exp(np.minimum(offset + slope * theta, log_cap))


def mean_passive_moment(theta, p: PassiveParams):
    """The mean of the two branches of equation 1 (N·m): the published curve."""
    t1, t2 = _terms(theta, p)
    return t1 - t2


def mean_passive_slope(theta, p: PassiveParams):
    """dP_mean/dθ (N·m/rad, <= 0): -k1·T1 + k2·T2, each term 0 where it is saturated."""
    offset, slope, log_cap = p.exponent_coefficients
    exponent = offset + slope * theta
    t1, t2 = np.where(exponent < log_cap, slope * np.exp(np.minimum(exponent, log_cap)), 0.0)
    return t1 - t2


def branch_moments(theta, p: PassiveParams):
    """(M_ext→flex, M_flex→ext) in N·m: the branches for ω > 0 and ω < 0."""
    t1, t2 = _terms(theta, p)
    h = p.hysteresis_fraction
    return t1 * (1 - h) - t2 * (1 + h), t1 * (1 + h) - t2 * (1 - h)


def passive_moment(theta, omega, p: PassiveParams):
    """Passive moment (N·m) at angle θ (rad) and velocity ω (rad/s)."""
    t1, t2 = _terms(theta, p)
    h = p.hysteresis_fraction
    # s·h with s = clip(ω/ω_band, -1, 1); np.clip costs more than the two bounds.
    sh = np.minimum(np.maximum(omega * (h / p.velocity_band), -h), h)
    return t1 - t2 - sh * (t1 + t2)


def max_band_damping(p: PassiveParams):
    """The largest dM/dω inside the velocity band (N·m·s/rad), at the cap."""
    return p.hysteresis_fraction * p.moment_cap / p.velocity_band


class MeanPassiveInverse:
    """θ(M): the exact inverse of the strictly decreasing mean passive curve.

    Solves a1·e^(-k1(θ-θ1)) + max(-M, 0) = a2·e^(-k2(θ-θ2)) + max(M, 0) in logarithms:
    h(θ) = ln(T1 + M⁻) - ln(T2 + M⁺) is monotone with |h'| >= min(k1, -k2) everywhere and
    concave or convex, so Newton's method converges from any start, even where the
    moment curve itself is flat (and θ(M) so steep that a table would be coarse).
    Moments beyond the capped curve's range map to the range's ends.
    """

    _NEWTON_STEPS = 6  # round-off from any start over |M| <= 100 N·m (tests/test_passive.py)

    def __init__(self, p: PassiveParams):
        self._p = p
        self._lower, self._upper = p.saturation_angles
        self._log_a1, self._log_a2 = np.log(p.a1), np.log(p.a2)
        # The root for M = 0, where the two logarithms (linear in θ) cross.
        self._theta0 = (self._log_a1 - self._log_a2 + p.k1 * p.theta1 - p.k2 * p.theta2) / (p.k1 - p.k2)

    def __call__(self, moment):
        p = self._p
        with np.errstate(divide="ignore"):
            log_flexing = np.log(np.maximum(moment, 0.0))
            log_extending = np.log(np.maximum(-moment, 0.0))
        theta = self._theta0
        for _ in range(self._NEWTON_STEPS):
            l1 = self._log_a1 - p.k1 * (theta - p.theta1)
            l2 = self._log_a2 - p.k2 * (theta - p.theta2)
            lhs = np.logaddexp(l1, log_extending)
            rhs = np.logaddexp(l2, log_flexing)
            slope = -p.k1 * np.exp(l1 - lhs) + p.k2 * np.exp(l2 - rhs)
            theta = theta - (lhs - rhs) / slope
        return np.clip(theta, self._lower, self._upper)


class PassiveJointMoments(LeafSystem):
    """Passive moments on every joint DOF of the biped.

    .. pydrake_system::

        name: PassiveJointMoments
        input_ports:
        - state
        output_ports:
        - generalized_force

    ``state``: the plant's state [q; v] (nq + nv). ``generalized_force``: nv moments in
    N·m, zero on the floating base, in the plant's velocity order.
    """

    def __init__(self, plant, params: PassiveParams):
        super().__init__()
        self._params = params
        self._nq = plant.num_positions()
        self._nv = plant.num_velocities()
        self._q_index = model.joint_position_indices(plant, params.joint_names)
        self._v_index = model.joint_velocity_indices(plant, params.joint_names)
        self._rate_index = self._nq + self._v_index  # the joint rates' places in [q; v]
        self._state_port = self.DeclareVectorInputPort("state", self._nq + self._nv)
        self.DeclareVectorOutputPort(
            "generalized_force",
            self._nv,
            self._calc_generalized_force,
            prerequisites_of_calc={self._state_port.ticket()},
        )

    def _calc_generalized_force(self, context, output):
        x = self._state_port.Eval(context)
        tau = np.zeros(self._nv)
        tau[self._v_index] = passive_moment(x[self._q_index], x[self._rate_index], self._params)
        output.SetFromVector(tau)
