"""The stride controller's walks, analysed from their logs: the cycles as the controller
measures them, how each target was tracked, and how the stride came back to its target
after a push (`scripts/stride_tracking.py` reports them)."""

import numpy as np

from biped_drake import gait_cycles, model
from biped_drake.activation import block_table
from biped_drake.controllers.stride import (PUSH_BLOCK, PUSH_DOF, StrideParams, complete_cycle, push_active,
                                            push_indices, push_rows, target_at)
from biped_drake.diagram import actuated_joints


def logged_cycles(log, scenario, params: StrideParams):
    """The right leg's complete cycles in a walk's log (`log.npz`'s arrays) as the controller
    measures them: strikes where the right foot's vertical force rises through the
    GaitPhaseEstimator's thresholds (`gait_cycles.contact_events`), strides the ankle's x travel
    between them, pieces of split cycles summed (`complete_cycle`).

    Returns {"start_s", "end_s", "stride_m", "target_m", "level_N_m"}, one entry per cycle:
    its first and last strike times, its stride, the target at its start, and the level
    that its right push block played (N·m, from the logged activation; NaN if it played
    none)."""
    t = np.asarray(log["t"])
    strikes = gait_cycles.contact_events(t, np.asarray(log["right_foot_force"])[:, 2])[0]
    ankle_x = model.replay_points(np.asarray(log["q"])[strikes])[1]["right_foot"][:, 0]
    start, cycles, carried = (t[strikes[0]] if len(strikes) else None), [], (0.0, 0.0)
    for j in range(1, len(strikes)):
        stride, *carried = complete_cycle(carried_stride=carried[0], carried_time=carried[1],
                                          stride=ankle_x[j] - ankle_x[j - 1],
                                          cycle_time=t[strikes[j]] - t[strikes[j - 1]], params=params)
        if stride is not None:
            cycles.append((start, t[strikes[j]], stride))
            start = t[strikes[j]]
    joints = actuated_joints(scenario)
    table = block_table(scenario.actuation, joints)
    block = scenario.actuation.dofs[PUSH_DOF].extensor[PUSH_BLOCK]
    rows = push_rows(table, start_percent=block.start_percent, end_percent=block.end_percent,
                     left_phase_offset=scenario.actuation.left_phase_offset)
    right_on = np.array([push_active(tk, table, rows)[0] for tk in t])
    right_level = np.asarray(log["activation"])[:, push_indices(joints)[0]]
    levels = []
    for a, b, _ in cycles:
        played = right_on & (t >= a) & (t < b)
        levels.append(float(np.median(right_level[played])) if played.any() else float("nan"))
    return {
        "start_s": np.array([c[0] for c in cycles]),
        "end_s": np.array([c[1] for c in cycles]),
        "stride_m": np.array([c[2] for c in cycles]),
        "target_m": np.array([target_at(c[0], params.targets) for c in cycles]),
        "level_N_m": np.array(levels),
    }


def segment_tracking(cycles, targets, *, tolerance=0.03):
    """Per target of `targets` ((time s, stride m), ...): the cycles that start from its
    time until the next one's, the first of them within ±`tolerance` (relative) of the
    target (`settle_cycles`, counted from 1; None if none is), and the mean and largest
    absolute relative error of the cycles after that one (`mae`, `max_error`)."""
    out = []
    for i, (time, target) in enumerate(targets):
        end = targets[i + 1][0] if i + 1 < len(targets) else np.inf
        mine = (cycles["start_s"] >= time) & (cycles["start_s"] < end)
        errors = np.abs(cycles["stride_m"][mine] - target) / target
        within = np.flatnonzero(errors <= tolerance)
        settle = int(within[0]) + 1 if len(within) else None
        rest = errors[settle:] if settle is not None else np.array([])
        out.append({
            "start_s": float(time), "target_m": float(target), "cycles": int(mine.sum()),
            "settle_cycles": settle,
            "mae": float(rest.mean()) if len(rest) else None,
            "max_error": float(rest.max()) if len(rest) else None,
            "strides_m": cycles["stride_m"][mine].tolist(),
        })
    return out


def push_starts(log):
    """The times (s) at which each logged push begins (the log's `push_force` turning on)."""
    if "push_force" not in log:
        return []
    on = np.linalg.norm(np.asarray(log["push_force"]), axis=1) > 0
    rises = np.flatnonzero(on & ~np.concatenate([[False], on[:-1]]))
    return [float(log["t"][i]) for i in rises]


def target_recovery(cycles, start, *, until=np.inf, tolerance=0.03):
    """After a push that begins at `start` (s): the error of the cycle it falls in, and the
    cycles (counted from 1, the first that starts after the push began) until the stride is
    within ±`tolerance` of the controller's target (not of the walk's own stride before
    the push, which the scorecard's `recovery_cycles` measures) and stays there through the cycles that start before
    `until` (s: the next push or change of target); None if it never does."""
    hit = np.flatnonzero((cycles["start_s"] <= start) & (cycles["end_s"] > start))
    errors = np.abs(cycles["stride_m"] - cycles["target_m"]) / cycles["target_m"]
    after = errors[(cycles["start_s"] > start) & (cycles["start_s"] < until)]
    outside = np.flatnonzero(after > tolerance)
    recovered = int(outside[-1]) + 2 if len(outside) else 1
    return {
        "push_start_s": float(start),
        "push_cycle_error": float(errors[hit[0]]) if len(hit) else None,
        "errors_after": after[:8].tolist(),
        "recovered_cycles": recovered if recovered <= len(after) else None,
    }
