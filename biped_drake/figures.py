"""The paper's Figures 3 (joint angles against normal gait), 5 (HAT controller effort),
6 and 7 (stride and step length against a swept parameter).

Figures are drawn on `matplotlib.figure.Figure` objects, not through pyplot, so drawing
them never switches the backend of a notebook or a script that imports this module.
"""

import numpy as np
from matplotlib.figure import Figure

from biped_drake import gait_cycles
from biped_drake.gait_metrics import SAGITTAL
from biped_drake.design import load_kinematics


def _subplots(rows=1, cols=1, *, figsize, sharex=False):
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(rows, cols, sharex=sharex)


def joint_angles_figure(angles, path):
    percent, data = load_kinematics()
    x = np.linspace(0, 100, 101)
    fig, axes = _subplots(3, 1, figsize=(6, 8), sharex=True)
    for ax, (key, _, label) in zip(axes, SAGITTAL):
        mean, sd = data[key]
        ax.plot(percent, mean, "k-", lw=2, label="normal (Schwartz 2008, very slow)")
        ax.plot(percent, mean + sd, "k--", lw=1)
        ax.plot(percent, mean - sd, "k--", lw=1)
        for cycle in angles[key]:
            ax.plot(x, cycle, color="tab:blue", lw=0.6, alpha=0.5)
        ax.set_ylabel(f"{label} + (deg)")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[0].set_title(f"Right sagittal joint angles, {len(angles['hip'])} cycles")
    axes[-1].set_xlabel("% gait cycle (right heel strike to right heel strike)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


HAT_PANELS = ((3, "force x (N)"), (4, "force y (N)"), (0, "frontal-plane moment, about x (N·m)"),
              (1, "sagittal-plane moment, about y (N·m)"))


def hat_control_figure(log, cycles, path):
    hat_control_comparison_figure({"": (log, cycles)}, path)


def hat_control_comparison_figure(runs, path):
    """Figure 5 for one or more runs on the same axes: runs is {label: (log, cycles)}, each
    run's cycles drawn in its own colour (Figure 5 itself when there is one, unlabelled)."""
    x = np.linspace(0, 100, 101)
    fig, axes = _subplots(4, 1, figsize=(6, 9), sharex=True)
    colors = ("tab:red", "tab:blue", "tab:green", "tab:purple")
    for ax, (k, label) in zip(axes, HAT_PANELS):
        for (name, (log, cycles)), color in zip(runs.items(), colors):
            for i, (a, b) in enumerate(cycles):
                ax.plot(x, gait_cycles.resample_cycle(log["hat_wrench"][:, k], a, b), color=color, lw=0.6, alpha=0.5,
                        label=name if name and i == 0 else None)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylabel(label, fontsize=8)
    counts = ", ".join(f"{name + ': ' if name else ''}{len(cycles)} cycles" for name, (_, cycles) in runs.items())
    axes[0].set_title(f"HAT controller, {counts}", fontsize=9)
    if any(runs):
        axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("% gait cycle")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def stride_figure(summary, rows, path, parameter_label):
    """Fig. 6: a circle per stride, a line through the per-level means."""
    fig, ax = _subplots(figsize=(6, 4))
    ax.plot([r["level"] for r in rows], [r["stride_length_m"] for r in rows], "o", mfc="none", color="tab:blue")
    means = [(e["level"], e["stride_length_m"]["mean"]) for e in summary["levels"]
             if e["ok"] and e["stride_length_m"]["count"]]
    if means:
        ax.plot(*zip(*means), "-", color="tab:blue")
    ax.set_xlabel(parameter_label)
    ax.set_ylabel("stride length (m)")
    ax.set_title(f"Stride length vs {parameter_label}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def step_figure(summary, rows, path, parameter_label):
    """Fig. 7: right steps as circles with a solid line through their means, left steps
    as crosses with a dash-dot line."""
    fig, ax = _subplots(figsize=(6, 4))
    for side, marker, line, color in (("right", "o", "-", "tab:blue"), ("left", "x", "-.", "tab:green")):
        mine = [r for r in rows if r["side"] == side and np.isfinite(r["step_length_m"])]
        ax.plot([r["level"] for r in mine], [r["step_length_m"] for r in mine], marker, mfc="none", color=color,
                label=f"{side} steps")
        means = [(e["level"], e[f"{side}_step_length_m"]["mean"]) for e in summary["levels"]
                 if e["ok"] and e[f"{side}_step_length_m"]["count"]]
        if means:
            ax.plot(*zip(*means), line, color=color)
    ax.set_xlabel(parameter_label)
    ax.set_ylabel("step length (m)")
    ax.set_title(f"Right and left step length vs {parameter_label}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def push_recovery_figure(points, path):
    """Survival against push impulse per direction: points are ((direction, N·s, label of
    the push's timing), survived); one row per timing within each direction, filled
    markers survived, open ones fell."""
    fig, ax = _subplots(figsize=(6, 4))
    directions = sorted({d for (d, _, _), _ in points})
    timings = sorted({w for (_, _, w), _ in points})
    ticks = []
    for row, direction in enumerate(directions):
        for k, timing in enumerate(timings):
            y = row + 0.25 * (k - (len(timings) - 1) / 2)
            ticks.append((y, f"{direction}, {timing}"))
            for (d, impulse, w), survived in points:
                if (d, w) == (direction, timing):
                    color = "tab:green" if survived else "tab:red"
                    ax.plot(impulse, y, "o", color=color, mfc=color if survived else "none")
    ax.set_yticks([y for y, _ in ticks], [label for _, label in ticks], fontsize=7)
    ax.set_xlabel("push impulse (N·s)")
    ax.set_title("Push recovery: filled survived, open fell")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def stride_tracking_figure(cycles, targets, path, *, duration, feedforward=None, pushes=(), tolerance=0.03):
    """The stride controller's run: each cycle's stride (a dot at its middle) against the
    target schedule with its ±tolerance band, and the push level each cycle played (a
    step over the cycle), beside the feed-forward level `feedforward(target)` if given.
    `cycles` as `controllers.stride_analysis.logged_cycles` returns them; pushes: start times (s)."""
    fig, (top, bottom) = _subplots(2, 1, figsize=(8, 6), sharex=True)
    times = [t for t, _ in targets] + [duration]
    for (t0, r), t1 in zip(targets, times[1:]):
        top.plot([t0, t1], [r, r], "k-", lw=1.5)
        top.fill_between([t0, t1], r * (1 - tolerance), r * (1 + tolerance), color="0.85", lw=0)
        if feedforward is not None:
            bottom.plot([t0, t1], [feedforward(r)] * 2, "k--", lw=1)
    top.plot([], [], "k-", label="target")
    top.fill_between([], [], [], color="0.85", label=f"±{100 * tolerance:g} %")
    mid = 0.5 * (np.asarray(cycles["start_s"]) + np.asarray(cycles["end_s"]))
    top.plot(mid, cycles["stride_m"], "o", ms=4, color="tab:blue", label="stride per cycle (right)")
    top.set_ylabel("stride (m)")
    top.legend(loc="upper left", fontsize=8)
    top.set_title("Stride controller: the right stride per gait cycle against its target")
    edges = np.column_stack([cycles["start_s"], cycles["end_s"]]).ravel()
    bottom.plot(edges, np.repeat(cycles["level_N_m"], 2), "-", color="tab:red", label="level played per cycle")
    if feedforward is not None:
        bottom.plot([], [], "k--", lw=1, label="feed-forward (the sweep's line)")
    bottom.set_ylabel("hip-extensor push level (N·m)")
    bottom.set_xlabel("time (s)")
    bottom.legend(loc="upper left", fontsize=8)
    for ax in (top, bottom):
        for t in pushes:
            ax.axvline(t, color="tab:orange", lw=1, ls=":")
    if pushes:
        top.plot([], [], color="tab:orange", lw=1, ls=":", label="push")
        top.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
