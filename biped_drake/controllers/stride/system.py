"""The stride controller's LeafSystem: once per cycle the PI law on the stride, in between
the pattern with the push block at its level."""

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import control
from biped_drake.config import ConfigError
from biped_drake.controllers.stride.laws import (complete_cycle, feedforward_level, law_error, modulate, pi_update,
                                                 push_indices, push_rows, split_level, target_at)
from biped_drake.controllers.stride.params import PUSH_BLOCK, PUSH_DOF, StrideParams, stride_params


class StrideController(LeafSystem):
    """The paper's pattern with the push level set once per cycle by a PI law on the
    stride (the package's docstring).

    .. pydrake_system::

        name: StrideController
        input_ports:
        - feedforward_activation
        - heel_strikes
        - stride_length
        - cycle_time
        output_ports:
        - activation
        - push_level

    Inputs: ``feedforward_activation``, 2n N·m (the schedule's, flexors then extensors);
    the GaitPhaseEstimator's ``heel_strikes`` (counts), ``stride_length`` (m) and
    ``cycle_time`` (s), each 2, right then left; only the right entries are read.

    Outputs: ``activation``, 2n N·m: the feed-forward with the push block's level replaced
    by the controller's, during that block only; ``push_level``, 1, N·m: the level.

    State (discrete): the level (N·m), the target it was set for (m), the sum of errors (m),
    the last cycle's error (m, 0 if it was split; `law_error`), the right strikes seen, the
    stride (m) and time (s) carried from a split cycle (`complete_cycle`), and whether each
    leg's push block is on. The inputs are sampled every `update_period` s (the
    estimator's period); a right strike count above the one seen is a new strike, and the
    level is set then. The block flags are set by events at the schedule's own block edges
    (same period, same offsets), so the output switches on the steps the schedule does.
    """

    def __init__(self, walker, params: StrideParams = None):
        super().__init__()
        params = params or StrideParams()
        scenario, joints, table = walker.scenario, walker.joints, walker.table
        n = 2 * walker.n
        pattern = scenario.actuation.dofs.get(PUSH_DOF)
        if pattern is None or len(pattern.extensor) <= PUSH_BLOCK:
            raise ConfigError(f"stride controller: actuation.dofs.{PUSH_DOF}.extensor[{PUSH_BLOCK}] (the push) "
                              "is not in the scenario")
        block = pattern.extensor[PUSH_BLOCK]
        rows = push_rows(table, start_percent=block.start_percent, end_percent=block.end_percent,
                         left_phase_offset=scenario.actuation.left_phase_offset)
        self._params = params
        self._indices = push_indices(joints)
        self._push_level = float(block.level)

        self._feedforward = self.DeclareVectorInputPort("feedforward_activation", n)
        self._strikes = self.DeclareVectorInputPort("heel_strikes", 2)
        self._stride = self.DeclareVectorInputPort("stride_length", 2)
        self._cycle = self.DeclareVectorInputPort("cycle_time", 2)

        lo, hi = params.level_range
        target0 = target_at(0.0, params.targets)
        level0 = min(max(feedforward_level(target0, params), lo), hi)
        self._level = self.DeclareDiscreteState([level0])
        self._aim = self.DeclareDiscreteState([target0])  # m: the target the level was set for
        self._integral = self.DeclareDiscreteState([0.0])
        self._last = self.DeclareDiscreteState([0.0])  # m: the last cycle's error, 0 if it was split
        self._seen = self.DeclareDiscreteState([0.0])
        self._carried = self.DeclareDiscreteState([0.0, 0.0])  # m, s: the pieces of a split cycle
        self._active = self.DeclareDiscreteState(rows[0].astype(float))

        self.DeclareVectorOutputPort(
            "activation", n, self._calc_activation,
            prerequisites_of_calc={self._feedforward.ticket(), self.discrete_state_ticket(self._level),
                                   self.discrete_state_ticket(self._active)},
        )
        self.DeclareStateOutputPort("push_level", self._level)

        # The flags change only where a row's differs from the one before it (cyclically).
        for row in range(len(rows)):
            if not np.array_equal(rows[row], rows[row - 1]):
                flags = rows[row].astype(float)
                self.DeclarePeriodicDiscreteUpdateEvent(
                    table.period, table.edges[row] * table.period,
                    lambda context, state, flags=flags: self._set_active(state, flags))
        self.DeclarePeriodicDiscreteUpdateEvent(1.0 / scenario.log.sample_rate, 0.0, self._on_sample)

    def _set_active(self, discrete_state, flags):
        discrete_state.set_value(self._active, flags)
        return EventStatus.Succeeded()

    def _on_sample(self, context, discrete_state):
        # Runs at every sample: Python scalars only until a new strike is seen.
        strikes = self._strikes.Eval(context)[0]
        if strikes <= context.get_discrete_state(self._seen).get_value()[0]:
            return EventStatus.DidNothing()
        p = self._params
        discrete_state.set_value(self._seen, [strikes])
        if strikes < 2:  # the estimator's first strike has no stride before it
            return EventStatus.Succeeded()
        carried = context.get_discrete_state(self._carried).get_value()
        piece, piece_time = self._stride.Eval(context)[0], self._cycle.Eval(context)[0]
        stride, *carry = complete_cycle(carried_stride=carried[0], carried_time=carried[1],
                                        stride=piece, cycle_time=piece_time, params=p)
        discrete_state.set_value(self._carried, carry)
        if stride is None:  # a piece of a cycle: the level at least the recovery level, or the top
            level = context.get_discrete_state(self._level).get_value()[0]
            discrete_state.set_value(self._level, [split_level(level, piece, piece_time, p)])
            return EventStatus.Succeeded()
        # The stride just ended answers the level set for the target of its start: a change
        # of target is not an error of that stride, only a new feed-forward.
        aim = context.get_discrete_state(self._aim).get_value()[0]
        target = target_at(context.get_time(), p.targets)
        split, error = carried[1] > 0, aim - stride
        level, integral = pi_update(
            level_ff=feedforward_level(target, p),
            error=law_error(error, context.get_discrete_state(self._last).get_value()[0], split=split),
            integral=context.get_discrete_state(self._integral).get_value()[0],
            kp=p.kp, ki=p.ki, level_range=p.level_range)
        discrete_state.set_value(self._level, [level])
        discrete_state.set_value(self._integral, [integral])
        discrete_state.set_value(self._last, [0.0 if split else error])
        discrete_state.set_value(self._aim, [target])
        return EventStatus.Succeeded()

    def _calc_activation(self, context, output):
        output.SetFromVector(modulate(
            self._feedforward.Eval(context),
            level=context.get_discrete_state(self._level).get_value()[0],
            push_level=self._push_level,
            active=context.get_discrete_state(self._active).get_value() > 0.5,
            indices=self._indices,
        ))


@control.controller_factory(params=StrideParams)
def make(walker, **params):
    """The shipped factory (`--controller stride`): params as `StrideParams`' fields."""
    return StrideController(walker, stride_params(**params))
