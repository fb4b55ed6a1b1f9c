"""The Gym action -> the actuators' activation.

Two action modes (`gym.action_mode`), each n entries per half for the n actuated DOFs in
`diagram.actuated_joints` order:

- ``setpoint``: n set-points θ_ref (rad), then n stiffnesses K (N·m/rad), the
  equilibrium-point command that `control.equilibrium_point_moments` turns into flexor and
  extensor moments (M_f - M_e = -P_mean(θ_ref), c_f·M_f + c_e·M_e = K).
- ``raw``: n flexor moments, then n extensor moments (N·m).

With `gym.relative` (the default) an action is an offset from the open-loop pattern, so a
zero action gives the schedule's activation exactly. For set-points the schedule's
moments are read as the command they give (θ_ff, K_ff), and the activation is

    feedforward + EP(θ_ff + δθ, K_ff + δK) - EP(θ_ff, K_ff),

so that even the hip's push block (which no set-point gives: its moment exceeds the
capped passive curve) is kept at a zero offset. θ_ff and K_ff are solved only when the
feedforward changes. Every moment is clipped to the actuator's
range [0, max_moment]; a set-point to the joint's passive range (where its position limit
sits), a stiffness to [0, (c_f + c_e)·max_moment].
"""

import dataclasses
import functools

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from biped_drake import control
from biped_drake.passive import PassiveParams


@dataclasses.dataclass(frozen=True)
class ActionParams:
    """Per actuated DOF (in `joint_names` order), and the action's mode."""

    joint_names: tuple
    mode: str  # "setpoint" | "raw"
    relative: bool
    flexor_c: np.ndarray  # 1/rad
    extensor_c: np.ndarray  # 1/rad
    passive: PassiveParams  # the actuated joints' passive curves
    max_moment: float  # N·m
    inverse: object  # θ(M), the passive curves' mean inverse (walker.inverse)

    @staticmethod
    def from_walker(walker):
        """The action of `walker.scenario`'s gym section, on the walker's actuators."""
        g = walker.scenario.gym
        return ActionParams(walker.joints, g.action_mode, g.relative, walker.actuator.flexor_c,
                            walker.actuator.extensor_c, walker.passive, float(g.max_moment), walker.inverse)

    @functools.cached_property
    def max_stiffness(self):
        """N·m/rad: both actuators at max_moment."""
        return (self.flexor_c + self.extensor_c) * self.max_moment


def action_names(p: ActionParams):
    """The action's entries by name: `right_knee_setpoint`, ..., `right_knee_stiffness`, ...
    or, raw, `right_knee_flexor`, ..., `right_knee_extensor`, ..."""
    if p.mode == "raw":
        return list(control.activation_view(p.joint_names).get_fields())
    return [f"{j}_setpoint" for j in p.joint_names] + [f"{j}_stiffness" for j in p.joint_names]


def action_units(p: ActionParams):
    """Each entry's unit, in `action_names` order."""
    n = len(p.joint_names)
    return ["N·m"] * (2 * n) if p.mode == "raw" else ["rad"] * n + ["N·m/rad"] * n


def format_action_layout(p: ActionParams):
    """The action's layout as a table: index, name, unit, bounds."""
    low, high = action_bounds(p)
    kind = "offsets from the open-loop pattern" if p.relative else "absolute"
    rows = [f"# action_mode {p.mode}, {kind}"]
    for i, (name, unit, lo, hi) in enumerate(zip(action_names(p), action_units(p), low, high)):
        rows.append(f"{i:3d}  {name:34s} {unit:8s} [{lo:9.3f}, {hi:9.3f}]")
    return "\n".join(rows)


def action_bounds(p: ActionParams):
    """(low, high) of the action space, from the actuators' ranges: the set-points' passive
    range (rad), stiffness [0, (c_f + c_e)·max_moment] (N·m/rad), moments [0, max_moment]
    (N·m); offsets from the pattern (relative) may span the whole range either way."""
    if p.mode == "raw":
        high = np.full(2 * len(p.joint_names), p.max_moment)
        return (-high if p.relative else np.zeros_like(high)), high
    lower, upper = p.passive.saturation_angles
    if p.relative:
        high = np.concatenate([upper - lower, p.max_stiffness])
        return -high, high
    return np.concatenate([lower, np.zeros_like(lower)]), np.concatenate([upper, p.max_stiffness])


def _equilibrium_point(theta_ref, stiffness, p: ActionParams):
    ep = control.equilibrium_point_moments(theta_ref=theta_ref, stiffness=stiffness, flexor_c=p.flexor_c,
                                           extensor_c=p.extensor_c, passive=p.passive)
    return np.concatenate([ep.flexor_moment, ep.extensor_moment])


def feedforward_command(feedforward, p: ActionParams):
    """(θ_ff, K_ff, EP(θ_ff, K_ff)): the command that the schedule's activation gives (rad,
    N·m/rad), as the actuator solves it (P_mean(θ_ff) = -(M_f - M_e)), and the moments that
    command gives back (2n, N·m). They change only with the feedforward."""
    n = len(p.joint_names)
    flexor, extensor = feedforward[:n], feedforward[n:]
    theta = p.inverse(extensor - flexor)
    stiffness = p.flexor_c * flexor + p.extensor_c * extensor
    return theta, stiffness, _equilibrium_point(theta, stiffness, p)


def activation_from_action(action, feedforward, p: ActionParams, command=None):
    """The 2n flexor then extensor moments (N·m) that `action` commands, given the open-loop
    schedule's `feedforward` activation (module docstring). command: the feedforward's
    `feedforward_command`, if already known."""
    n = len(p.joint_names)
    if p.mode == "raw":
        activation = feedforward + action if p.relative else action
        return np.clip(activation, 0.0, p.max_moment)
    lower, upper = p.passive.saturation_angles
    theta, stiffness = action[:n], action[n:]
    if p.relative:
        theta_ff, stiffness_ff, base = command or feedforward_command(feedforward, p)
        moved = _equilibrium_point(np.clip(theta_ff + theta, lower, upper),
                                   np.clip(stiffness_ff + stiffness, 0.0, p.max_stiffness), p)
        activation = feedforward + (moved - base)
    else:
        activation = _equilibrium_point(np.clip(theta, lower, upper), np.clip(stiffness, 0.0, p.max_stiffness), p)
    return np.clip(activation, 0.0, p.max_moment)


class ActionToActivation(LeafSystem):
    """A Gym action, held for a control period, -> the actuators' activation.

    .. pydrake_system::

        name: ActionToActivation
        input_ports:
        - feedforward_activation
        - action
        output_ports:
        - activation

    ``feedforward_activation``: the open-loop schedule's 2n moments (N·m), flexors then
    extensors. ``action``: 2n entries as `action_names` gives them (module docstring).
    ``activation``: 2n moments (N·m, in [0, max_moment]), flexors then extensors.
    """

    def __init__(self, walker):
        super().__init__()
        self._params = ActionParams.from_walker(walker)
        n = 2 * len(self._params.joint_names)
        self._feedforward_port = self.DeclareVectorInputPort("feedforward_activation", n)
        self._action_port = self.DeclareVectorInputPort("action", n)
        self.DeclareVectorOutputPort(
            "activation", n, self._calc_activation,
            prerequisites_of_calc={self._feedforward_port.ticket(), self._action_port.ticket()},
        )
        # The schedule's own command, solved only when the feedforward changes (at block
        # edges), not at every new action.
        self._command_cache = self.DeclareCacheEntry(
            "feedforward command (θ_ff, K_ff, EP)",
            ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_command),
            prerequisites_of_calc={self._feedforward_port.ticket()},
        )

    @property
    def params(self):
        return self._params

    def _calc_command(self, context, value):
        value.set_value(feedforward_command(self._feedforward_port.Eval(context), self._params))

    def _calc_activation(self, context, output):
        p = self._params
        command = self._command_cache.Eval(context) if p.mode == "setpoint" and p.relative else None
        output.SetFromVector(activation_from_action(self._action_port.Eval(context),
                                                    self._feedforward_port.Eval(context), p, command))
