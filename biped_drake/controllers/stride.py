"""Stride-length control through the paper's terminal-stance hip-extensor level.

Skelly & Chizeck's Figures 6 and 7 vary one block of the pattern, the hip extensor over
33-50 % of each leg's own cycle (the paper's asterisk; the push, 165 N·m in the shipped
pattern), and the stride follows it: the open-loop sweep on the defaults (docs/model.md, "Sweep
results") walked from 95 to 225 N·m and measured mean strides of 1.164, 1.257, 1.316,
1.393 and 1.482 m at 125, 145, 165, 185 and 205 N·m, a slope of 0.0039 m per N·m.

This controller closes that loop. Once per gait cycle, at the right heel strike, it takes
the right foot's stride just ended, s_k (m), and the target r_k = `target_at(t)` (m), and
sets one level for both legs' push blocks:

    level_ff(r) = level_0 + (r − stride_0) / slope        the sweep's line (feed-forward)
    e_k         = r_{k−1} − s_k                           m: s_k answers the level set for r_{k−1}
    ê_k         = minmod(e_k, e_{k−1}), 0 for a split cycle   `law_error`
    Σ_k         = Σ_{k−1} + ê_k                           summed only up to a level limit
    level_k     = clip(level_ff(r_k) + kp·ê_k + ki·Σ_k, lo, hi)

`pi_update` is the last two lines; minmod(a, b) is the smaller of a and b if they have the
same sign, else 0. The level acts on the right push at 33-50 % and the left push at
83-100 % of the cycle that the strike begins, and the stride that the next right strike
ends is the first to show it. To the law the walker is then a one-cycle delay with the
sweep's gain g = slope, s_{k+1} ≈ s_ol + g·(level_k − level_0) + d_k, and with ê = e the
loop's characteristic polynomial is z² + (a + b − 1)·z − a with a = g·kp, b = g·ki:

- kp = 0 puts the roots at 0 and 1 − b: a model error (the feed-forward line's, or a
  persistent disturbance's, such as a payload or a slope) shrinks by 1 − b per cycle, and
  b = 1 is deadbeat. Any kp > 0 adds a root at negative z (an alternation from cycle to
  cycle) and moves the other one toward 1, so on this plant it only slows the loop.
- minmod passes a persistent error from its second cycle on, and while it shrinks (e_k
  smaller than e_{k−1}, same sign) it passes e_k in full: a model error waits one cycle,
  then shrinks by 1 − b as above.
- A push is not a model error. The walker recovers from one by itself, and whatever the
  level: after 45 N·s backward at 50 % of a cycle the open-loop walk took pieces of 0.56
  and 0.05 m, then 0.92 m, then its 1.35 m strides; with the level at 202 N·m instead of
  165 the third was about the same, 0.94 m. The law without minmod summed those errors (0.68 m,
  0.26 m: the level went to 225 N·m), the next strides overshot to 1.59 m, and 9 cycles
  passed before one was back within ±3 % of 1.20 m. With minmod a single far cycle (a push
  that splits no cycle: 0.65 m against 1.20 m after 60 N·s back at 10 %) is summed not at
  all; a split cycle is summed not at all and counts as 0 for the next one's minmod.

The defaults (`StrideParams`) are kp = 0 and ki = 150 N·m/m (b = 0.59): a model error of
10 % is passed from its second cycle and within 3 % at its fourth. Without minmod the law
had b <= 0.4, to keep the cycle after a push within ±3 % (b times the push cycle's error
comes back); minmod sums no one-cycle error, and b stays below 1 (no alternation, which
minmod would stop summing) for a local slope up to 1.7 times the line's (the sweep's
ranged 0.0030-0.0047 m/(N·m)). The feed-forward line alone is within 1 % of every default
target on the shipped scenario, so there the loop trims; with a 10 kg backpack the line
misses by 2.5-7 %, and the loop closes that gap. docs/shipped_controllers.md gives the measured tracking.
kp stays in the law for patterns whose stride carries over from cycle to cycle (a plant
pole that a PI zero cancels).

The output is the feed-forward activation (`feedforward_activation`, the schedule's) with
the push block's level replaced by the controller's, in that block only: everything else
passes through unchanged.

Split cycles: a strike is counted from the GaitPhaseEstimator's `heel_strikes` rising, and
the estimator counts strikes by force thresholds, so a toe scuff or a foot that lifts and
touches again just after toe-off counts as one (a step of the level from 135 to 199 N·m
did the latter), and a large push makes the feet take short pieces of steps. A measured
stride shorter than `min_stride` (0.5 m) or a cycle shorter than `min_cycle_time` (1 s) is
not a cycle: it is carried to the next strike and summed with it (`complete_cycle`), and
the strike that completes no cycle sets the level by `split_level`:

- a piece that took a cycle's time for less than a stride (the walker slowed down) raises
  the level to at least `recovery_level` (165 N·m, the open-loop level) until the cycle
  completes. After 60 N·s backward at 50 % of a cycle, the level over those pieces decided
  whether the walker walked on forward or took up a stable backward walk (−0.6 m strides,
  at the schedule's period): at 110, 134 (the line's for 1.20 m) or 150 N·m it walked
  backward, at 165, 199 or 225 N·m forward. A piece soon after a strike (a scuff) leaves
  the level as it is.
- a piece more than `backward_stride` (0.2 m) back is a step backward: the level goes to
  the top of the range, and the carry starts again. Walking backward at 134 N·m after
  that push, the walker took up forward walking again within four strikes at 225 N·m, and
  not at 95 N·m.

The estimator's first strike has no stride before it and leaves the level as it is.
"""

import dataclasses
import math
import numbers
from typing import List

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import control
from biped_drake.activation import BlockTable
from biped_drake.config import ConfigError

# The open-loop sweep on the shipped defaults (docs/model.md, "Sweep results"): the stride at the
# designed level and the slope of the stride against the level, 125..205 N·m.
OPEN_LOOP_LEVEL = 165.0  # N·m
OPEN_LOOP_STRIDE = 1.316  # m
STRIDE_PER_LEVEL = 0.0039  # m/(N·m)
WALKABLE_LEVELS = (95.0, 225.0)  # N·m: every level of the sweep in this range walked

# Three targets inside the open-loop range, one change up and one down (s, m).
DEFAULT_TARGETS = ((0.0, 1.20), (35.0, 1.45), (70.0, 1.30))

# Which block is the push: the sweep's parameter actuation.dofs.hip_flexion.extensor[2].
PUSH_DOF = "hip_flexion"
PUSH_BLOCK = 2
PUSH_OUTPUTS = ("right_hip_flexion_extensor", "left_hip_flexion_extensor")  # activation_view names


@dataclasses.dataclass
class StrideParams:
    """The controller's parameters: `controller.params` in a scenario."""

    # [[time s, stride m], ...]: each target holds from its time on
    targets: List[List[float]] = dataclasses.field(default_factory=lambda: [list(t) for t in DEFAULT_TARGETS])
    kp: float = 0.0  # N·m per m of the error the law takes, ê (0: see the module docstring)
    ki: float = 150.0  # N·m per m of summed error (per cycle): slope·ki = 0.59
    level_range: List[float] = dataclasses.field(default_factory=lambda: list(WALKABLE_LEVELS))  # N·m, [lo, hi]
    open_loop_level: float = OPEN_LOOP_LEVEL  # N·m: level_0 of the feed-forward line
    open_loop_stride: float = OPEN_LOOP_STRIDE  # m: stride_0, the stride at level_0
    stride_per_level: float = STRIDE_PER_LEVEL  # m/(N·m): slope
    min_stride: float = 0.5  # m: a shorter one is a piece of a cycle split by a miscounted strike
    min_cycle_time: float = 1.0  # s: likewise
    recovery_level: float = OPEN_LOOP_LEVEL  # N·m: the least level over a slowed split cycle (0: none)
    backward_stride: float = 0.2  # m: a piece back by more is a step backward (`split_level`)


def _number(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)


def stride_params(**params) -> StrideParams:
    """StrideParams from `controller.params` (YAML), or a ConfigError that names the param."""
    known = [f.name for f in dataclasses.fields(StrideParams)]
    for name in params:
        if name not in known:
            raise ConfigError(f"controller.params.{name}: not a stride controller param; known: {', '.join(known)}")
    for name in ("kp", "ki", "open_loop_level", "stride_per_level", "open_loop_stride", "min_stride",
                 "min_cycle_time", "recovery_level", "backward_stride"):
        if name in params and not (_number(params[name]) and params[name] >= 0):
            raise ConfigError(f"controller.params.{name} must be a finite number >= 0, got {params[name]!r}")
    for name in ("stride_per_level", "open_loop_stride"):
        if name in params and params[name] == 0:
            raise ConfigError(f"controller.params.{name} must be > 0, got {params[name]!r}")
    targets = params.get("targets", DEFAULT_TARGETS)
    if not (isinstance(targets, (list, tuple)) and targets
            and all(isinstance(p, (list, tuple)) and len(p) == 2 and all(_number(v) for v in p) for p in targets)):
        raise ConfigError(f"controller.params.targets must be [[time s, stride m], ...], got {targets!r}")
    times = [float(t) for t, _ in targets]
    if times[0] < 0 or any(b <= a for a, b in zip(times, times[1:])) or any(s <= 0 for _, s in targets):
        raise ConfigError(f"controller.params.targets needs times >= 0 s, increasing, and strides > 0 m, "
                          f"got {targets!r}")
    level_range = params.get("level_range", WALKABLE_LEVELS)
    if not (isinstance(level_range, (list, tuple)) and len(level_range) == 2 and all(_number(v) for v in level_range)
            and 0 <= level_range[0] < level_range[1]):
        raise ConfigError(f"controller.params.level_range must be [lo, hi] N·m with 0 <= lo < hi, got {level_range!r}")
    return StrideParams(**{
        **params,
        "targets": tuple((float(t), float(s)) for t, s in targets),
        "level_range": (float(level_range[0]), float(level_range[1])),
    })


def target_at(t, targets):
    """The target stride (m) at time t (s): the last of `targets` ((time s, stride m), ...,
    times increasing) whose time is <= t; the first one before its time."""
    k = 0
    for i, (time, _) in enumerate(targets):
        if time <= t:
            k = i
    return targets[k][1]


def feedforward_level(target, params: StrideParams):
    """The level (N·m) that the open-loop sweep's line gives for the stride `target` (m)."""
    return params.open_loop_level + (target - params.open_loop_stride) / params.stride_per_level


def law_error(error, last, *, split):
    """The error (m) that the law takes from a cycle's `error` = target − stride (m), given
    the cycle's before it, `last` (m; 0 if that one was split): none from a `split` cycle
    (one summed from pieces, `complete_cycle`); else the smaller of `error` and `last` if
    they have the same sign, and none if not.

    A push, a stumble or a step of the level that makes a foot touch again splits a cycle,
    and its stride answers that, not the level. A push that splits none still leaves a
    cycle far off (0.65 m against 1.20 m after 60 N·s back at 10 % of the cycle) from which
    the walker recovers by itself: with one cycle's error alone nothing is summed. An error
    that persists is summed from its second cycle on, and while it shrinks, in full.
    """
    if split or error * last <= 0:
        return 0.0
    return error if abs(error) <= abs(last) else last


def pi_update(*, level_ff, error, integral, kp, ki, level_range):
    """One cycle of the PI law: (level N·m, new Σe m) from the feed-forward level (N·m),
    this cycle's error e = target − stride (m) and the sum Σe before it (m).

        level = clip(level_ff + kp·e + ki·(Σe + e), lo, hi)

    Anti-windup: when the level clips and e pushes it further into the limit, Σe grows
    only as far as puts the level at the limit, and not at all if it was there already;
    so an error of the other sign brings the level off the limit at once.
    """
    lo, hi = level_range
    summed = integral + error
    raw = level_ff + kp * error + ki * summed
    if ki > 0 and ((raw > hi and error > 0) or (raw < lo and error < 0)):
        at_limit = ((hi if raw > hi else lo) - level_ff - kp * error) / ki  # the Σe that gives the limit
        summed = min(max(at_limit, integral), summed) if error > 0 else max(min(at_limit, integral), summed)
        raw = level_ff + kp * error + ki * summed
    return min(max(raw, lo), hi), summed


def complete_cycle(*, carried_stride, carried_time, stride, cycle_time, params: StrideParams):
    """(stride m or None, carried stride m, carried time s) after a right strike whose
    measured stride and cycle are `stride` (m) and `cycle_time` (s).

    A miscounted strike (a toe scuff, a foot that lifts and touches again) splits a cycle
    in two. The pieces are carried and summed (the estimator's strides telescope: each is
    the ankle's travel since the strike before) until they add up to at least `min_stride`
    and `min_cycle_time`; that sum is the cycle's stride, and the carry starts again at 0.
    A stride more than `backward_stride` back (a step backward: the walker walks
    backward) is no piece of a cycle forward: it completes none, and the carry starts again.
    """
    if stride < -params.backward_stride:
        return None, 0.0, 0.0
    carried_stride, carried_time = carried_stride + stride, carried_time + cycle_time
    if carried_stride >= params.min_stride and carried_time >= params.min_cycle_time:
        return carried_stride, 0.0, 0.0
    return None, carried_stride, carried_time


def split_level(level, stride, cycle_time, params: StrideParams):
    """The level (N·m) after a right strike that completes no cycle, from the level before
    it (N·m) and the piece's stride (m) and time (s): the top of the level range after a
    step backward (more than `backward_stride` back); at least `recovery_level` after a
    piece that took a cycle's time (`min_cycle_time`) for less than a stride (`min_stride`),
    a walker slowed down; else (a foot that touched again soon after its strike) the level
    before. Within the level range."""
    lo, hi = params.level_range
    if stride < -params.backward_stride:
        return hi
    if cycle_time >= params.min_cycle_time:
        level = max(level, params.recovery_level)
    return min(max(level, lo), hi)


def push_indices(joint_names):
    """The activation entries of the right and the left terminal-stance hip extensor."""
    fields = list(control.activation_view(joint_names).get_fields())
    return np.array([fields.index(name) for name in PUSH_OUTPUTS])


def push_rows(table: BlockTable, *, start_percent, end_percent, left_phase_offset):
    """(rows, 2) bool: which rows of the block table lie in the push block, right leg then
    left. The block spans [start_percent, end_percent) of each leg's own cycle; the left
    leg's is shifted by `left_phase_offset` cycles, as the schedule shifts it."""
    mids = 0.5 * (table.edges[:-1] + table.edges[1:])
    columns = []
    for shift in (0.0, left_phase_offset):
        if end_percent - start_percent >= 100.0:
            columns.append(np.ones_like(mids, dtype=bool))
            continue
        start, end = (start_percent / 100.0 + shift) % 1.0, (end_percent / 100.0 + shift) % 1.0
        columns.append((mids >= start) & (mids < end) if start <= end else (mids >= start) | (mids < end))
    return np.stack(columns, axis=1)


def push_active(t, table: BlockTable, rows):
    """(2,) bool: whether each leg's push block is on at time t (s), by the schedule's own
    phase (t / period, as `activation.activation_at` reads the table)."""
    phase = (t / table.period) % 1.0
    row = np.searchsorted(table.edges, phase, side="right") - 1
    return rows[min(row, len(rows) - 1)]


def modulate(feedforward, *, level, push_level, active, indices):
    """The feed-forward activation (N·m) with the push's own level `push_level` replaced by
    `level` (N·m) at the entries `indices` whose leg's block is `active`."""
    out = np.array(feedforward, dtype=float)
    on = indices[np.asarray(active, dtype=bool)]
    out[on] = np.maximum(out[on] + (level - push_level), 0.0)
    return out


class StrideController(LeafSystem):
    """The paper's pattern with the push level set once per cycle by a PI law on the
    stride (this module's docstring).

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
