"""The Gym action -> the actuators' activation, on the Walker's equilibrium-point map.

Two action modes (`gym.action_mode`), each n entries per half for the n actuated DOFs in
`walker.joints` order:

- ``setpoint``: n set-points θ_ref (rad), then n stiffnesses K (N·m/rad), the
  equilibrium-point command that `walker.activation` turns into flexor and extensor
  moments (M_f - M_e = -P_mean(θ_ref), c_f·M_f + c_e·M_e = K).
- ``raw``: n flexor moments, then n extensor moments (N·m).

With `gym.relative` (the default) an action is an offset from the open-loop pattern, so a
zero action gives the schedule's activation exactly. For set-points that is
`walker.modulate` of the schedule's activation: its moments read as the command they give
(θ_ff, K_ff), and the activation is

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


@dataclasses.dataclass(frozen=True)
class ActionParams:
    """The action's mode on the walker's actuators."""

    walker: object  # walker.Walker: the joints and the equilibrium-point map
    mode: str  # "setpoint" | "raw"
    relative: bool
    max_moment: float  # N·m

    @staticmethod
    def from_walker(walker):
        """The action of `walker.scenario`'s gym section."""
        g = walker.scenario.gym
        return ActionParams(walker, g.action_mode, g.relative, float(g.max_moment))

    @property
    def joint_names(self):
        return self.walker.joints

    @property
    def setpoint_range(self):
        """(lower, upper) rad per joint: the passive range, where the position limits sit."""
        return self.walker.passive.saturation_angles

    @functools.cached_property
    def max_stiffness(self):
        """N·m/rad: both actuators at max_moment."""
        return (self.walker.actuator.flexor_c + self.walker.actuator.extensor_c) * self.max_moment


def action_names(p: ActionParams):
    """The action's entries by name: `right_knee_setpoint`, ..., `right_knee_stiffness`, ...
    or, raw, `right_knee_flexor`, ..., `right_knee_extensor`, ..."""
    if p.mode == "raw":
        return list(p.walker.ActivationView.get_fields())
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
    lower, upper = p.setpoint_range
    if p.relative:
        high = np.concatenate([upper - lower, p.max_stiffness])
        return -high, high
    return np.concatenate([lower, np.zeros_like(lower)]), np.concatenate([upper, p.max_stiffness])


def checked_action(action, names, what="action"):
    """`action` as floats, or a ValueError saying what is wrong with it; `names`: the
    action's entries (`action_names`), `what`: how the message names the action."""
    try:
        array = np.asarray(action, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be {len(names)} numbers, got {action!r:.80}") from None
    if array.shape != (len(names),):
        raise ValueError(f"{what} must have shape ({len(names)},), got {array.shape}")
    bad = np.flatnonzero(~np.isfinite(array))
    if len(bad):
        raise ValueError(f"{what} must be finite, got {array[bad[0]]} for {names[bad[0]]}")
    return array


def activation_from_action(action, feedforward, p: ActionParams, setpoints=None):
    """The 2n flexor then extensor moments (N·m) that `action` commands, given the open-loop
    schedule's `feedforward` activation (module docstring). setpoints: the feedforward's
    `walker.setpoints`, if already known."""
    n, walker = len(p.joint_names), p.walker
    if p.mode == "raw":
        activation = feedforward + action if p.relative else action
    elif p.relative:
        activation = walker.modulate(feedforward, setpoint_shift=action[:n], stiffness_change=action[n:],
                                     setpoint_range=p.setpoint_range, max_stiffness=p.max_stiffness,
                                     setpoints=setpoints)
    else:
        activation = walker.activation(np.clip(action[:n], *p.setpoint_range),
                                       np.clip(action[n:], 0.0, p.max_stiffness))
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
        n = 2 * walker.n
        self._feedforward_port = self.DeclareVectorInputPort("feedforward_activation", n)
        self._action_port = self.DeclareVectorInputPort("action", n)
        self.DeclareVectorOutputPort(
            "activation", n, self._calc_activation,
            prerequisites_of_calc={self._feedforward_port.ticket(), self._action_port.ticket()},
        )
        # The schedule's own command, solved only when the feedforward changes (at block
        # edges), not at every new action.
        self._setpoints_cache = self.DeclareCacheEntry(
            "feedforward set-points (θ_ff, K_ff)",
            ValueProducer(allocate=lambda: AbstractValue.Make(None), calc=self._calc_setpoints),
            prerequisites_of_calc={self._feedforward_port.ticket()},
        )

    @property
    def params(self):
        return self._params

    def _calc_setpoints(self, context, value):
        value.set_value(self._params.walker.setpoints(self._feedforward_port.Eval(context)))

    def _calc_activation(self, context, output):
        p = self._params
        setpoints = self._setpoints_cache.Eval(context) if p.mode == "setpoint" and p.relative else None
        output.SetFromVector(activation_from_action(self._action_port.Eval(context),
                                                    self._feedforward_port.Eval(context), p, setpoints))
