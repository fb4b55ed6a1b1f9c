"""The stride controller's laws, pure functions of numbers and of the schedule's block
table (the package's docstring says what each does in the walk)."""

import numpy as np

from biped_drake import control
from biped_drake.activation import BlockTable
from biped_drake.controllers.stride.params import PUSH_OUTPUTS, StrideParams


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
