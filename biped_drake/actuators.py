"""Joint actuators: moment plus stiffness and damping (Skelly & Chizeck 2001, 2.1).

Each actuated DOF has a flexor and an extensor. An actuator with moment M >= 0 (N·m)
adds the stiffness K = c·M (N·m/rad) and the damping B = 2ζ√(K·J0) (N·m·s/rad), J0 being
the moment of inertia about the joint axis of every segment distal to it. The stiffness
pulls toward θ_ref, the angle at which the mean passive curve balances the net moment:
P(θ_ref) = -(M_f - M_e). The joint moment is

    M = M_f - M_e + (K_f + K_e)(θ_ref - θ) - (B_f + B_e)ω.

Each actuator's moment is at most its cap (strength.py: a published peak, so that no
controller buys its balance with an unbounded stiffness); the actuator gives that much
where more is asked, and says so on its ``capped`` output. The stiffness and damping
terms could still give more than a cap (a set-point far from the joint, a joint moving
fast), so the pair's joint moment is cut too: at most the flexor's cap flexing and the
extensor's extending.

Sign convention: the paper prints "+(B_f + B_e)ω"; with ω the joint velocity a
positive coefficient there would pump energy in, so we write the damping as opposing
motion. Moments are positive in the flexing direction of `model.py`.
"""

import dataclasses
import functools

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from biped_drake import model
from biped_drake.passive import MeanPassiveInverse


@dataclasses.dataclass(frozen=True)
class ActuatorParams:
    """Per actuated joint (in `joint_names` order)."""

    joint_names: tuple
    flexor_c: np.ndarray  # 1/rad
    extensor_c: np.ndarray  # 1/rad
    distal_inertia: np.ndarray  # J0, kg·m²
    damping_ratio: float  # ζ
    max_moment: np.ndarray = None  # (2n,) N·m: each flexor's, then each extensor's, most (inf: uncapped)

    @functools.cached_property
    def caps(self):
        """(2n,) N·m: `max_moment`, or all uncapped where it is None."""
        n = len(self.joint_names)
        return np.full(2 * n, np.inf) if self.max_moment is None else np.asarray(self.max_moment, dtype=float)

    @functools.cached_property
    def moment_range(self):
        """(lowest, highest) joint moment (N·m) of each pair: minus the extensor's cap, the
        flexor's cap."""
        n = len(self.joint_names)
        return -self.caps[n:], self.caps[:n]

    @functools.cached_property
    def damping_coefficients(self):
        """(b_f, b_e) = 2ζ√(c·J0) of the flexors and extensors, N·m·s/rad per √(N·m)."""
        scale = 2.0 * self.damping_ratio * np.sqrt(self.distal_inertia)
        return scale * np.sqrt(self.flexor_c), scale * np.sqrt(self.extensor_c)


def actuator_gains(flexor_moment, extensor_moment, p: ActuatorParams):
    """(K, B): the summed stiffness (N·m/rad) and damping (N·m·s/rad) of both actuators.

    B = 2ζ√(K_f·J0) + 2ζ√(K_e·J0) = b_f·√M_f + b_e·√M_e with b = 2ζ√(c·J0).
    """
    b_f, b_e = p.damping_coefficients
    stiffness = p.flexor_c * flexor_moment + p.extensor_c * extensor_moment
    damping = b_f * np.sqrt(flexor_moment) + b_e * np.sqrt(extensor_moment)
    return stiffness, damping


def activation_terms(*, flexor_moment, extensor_moment, theta_ref, p: ActuatorParams):
    """(M0, K, B): the joint moment is M = M0 - K·θ - B·ω, M0 = M_f - M_e + K·θ_ref.

    They depend on the activation alone, which holds still between block edges."""
    stiffness, damping = actuator_gains(flexor_moment, extensor_moment, p)
    return flexor_moment - extensor_moment + stiffness * theta_ref, stiffness, damping


def actuator_moment(*, flexor_moment, extensor_moment, theta, omega, theta_ref, p: ActuatorParams):
    """The joint moment (N·m) of the flexor-extensor pair, given θ_ref (rad), cut to the
    pair's `moment_range`."""
    offset, stiffness, damping = activation_terms(flexor_moment=flexor_moment, extensor_moment=extensor_moment,
                                                  theta_ref=theta_ref, p=p)
    return np.clip(offset - stiffness * theta - damping * omega, *p.moment_range)


def check_activation(activation, joint_names, t):
    """Raises ValueError naming the first activation entry (the flexors, then the
    extensors, of `joint_names`) that is not a finite moment >= 0 N·m."""
    bad = np.flatnonzero(~(np.isfinite(activation) & (activation >= 0)))
    if len(bad):
        n = len(joint_names)
        i = bad[0]
        name = f"{joint_names[i % n]}_{'flexor' if i < n else 'extensor'}"
        raise ValueError(f"activation {name} is {activation[i]:g} N·m at t = {t:.3f} s: every actuator moment must "
                         "be finite and >= 0 (clip a controller's output at 0)")


class StiffnessFromMomentActuator(LeafSystem):
    """Flexor-extensor actuators on the actuated joints.

    .. pydrake_system::

        name: StiffnessFromMomentActuator
        input_ports:
        - activation
        - state
        output_ports:
        - generalized_force

    ``activation``: 2n moments (N·m, >= 0), the n flexors then the n extensors, in the
    order of ``joint_names``. ``state``: the plant's [q; v]. ``generalized_force``: nv
    joint moments (N·m), zero on every unactuated DOF. ``capped``: 2n flags, 1 where the
    activation asks more than the actuator's `max_moment`, which it then gives instead.
    """

    def __init__(self, plant, params: ActuatorParams, passive_inverse: MeanPassiveInverse):
        super().__init__()
        self._params = params
        self._inverse = passive_inverse
        n = len(params.joint_names)
        self._n = n
        self._nq = plant.num_positions()
        self._nv = plant.num_velocities()
        self._q_index = model.joint_position_indices(plant, params.joint_names)
        self._v_index = model.joint_velocity_indices(plant, params.joint_names)
        self._rate_index = self._nq + self._v_index  # the joint rates' places in [q; v]
        self._activation_port = self.DeclareVectorInputPort("activation", 2 * n)
        self._state_port = self.DeclareVectorInputPort("state", self._nq + self._nv)
        self.DeclareVectorOutputPort(
            "generalized_force",
            self._nv,
            self._calc_generalized_force,
            prerequisites_of_calc={self._activation_port.ticket(), self._state_port.ticket()},
        )
        self.DeclareVectorOutputPort("capped", 2 * n, self._calc_capped,
                                     prerequisites_of_calc={self._activation_port.ticket()})
        # The activation-dependent terms, recomputed only when the activation changes:
        # the schedule's holds still for hundreds of steps between block edges.
        self._terms_cache = self.DeclareCacheEntry(
            "activation terms (M0, K, B)",
            ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_activation_terms),
            prerequisites_of_calc={self._activation_port.ticket()},
        )

    @property
    def joint_names(self):
        return self._params.joint_names

    def _calc_activation_terms(self, context, value):
        """`activation_terms` of the current activation, with θ_ref(M_net) solved."""
        activation = self._activation_port.Eval(context)
        check_activation(activation, self._params.joint_names, context.get_time())
        activation = np.minimum(activation, self._params.caps)
        flexor, extensor = activation[: self._n], activation[self._n :]
        # θ_ref balances the net moment with the passive one: P(θ_ref) = -(M_f - M_e).
        theta_ref = self._inverse(extensor - flexor)
        value.set_value(activation_terms(flexor_moment=flexor, extensor_moment=extensor, theta_ref=theta_ref,
                                         p=self._params))

    def _calc_capped(self, context, output):
        output.SetFromVector((self._activation_port.Eval(context) > self._params.caps).astype(float))

    def _calc_generalized_force(self, context, output):
        offset, stiffness, damping = self._terms_cache.Eval(context)
        x = self._state_port.Eval(context)
        tau = np.zeros(self._nv)
        lowest, highest = self._params.moment_range
        tau[self._v_index] = np.minimum(np.maximum(offset - stiffness * x[self._q_index]
                                                   - damping * x[self._rate_index], lowest), highest)
        output.SetFromVector(tau)
