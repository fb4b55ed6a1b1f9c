"""The paper's Figures 3 (joint angles against normal gait) and 5 (HAT controller effort)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from biped_drake import gait  # noqa: E402
from biped_drake.design import load_kinematics  # noqa: E402

SAGITTAL = (("hip", "right_hip_flexion", "hip flexion"), ("knee", "right_knee", "knee flexion"),
            ("ankle", "right_ankle", "ankle dorsiflexion"))


def cycle_angles(log, cycles):
    """{"hip"|"knee"|"ankle": (cycles, 101) degrees} of the right leg over % cycle."""
    names = [str(n) for n in log["position_names"]]
    out = {}
    for key, joint, _ in SAGITTAL:
        column = np.degrees(log["q"][:, names.index(f"{joint}_q")])
        out[key] = np.array([gait.resample_cycle(column, a, b) for a, b in cycles]).reshape(-1, 101)
    return out


def rms_to_normal(angles):
    """RMS difference (deg) of each sagittal angle's cycle mean from the normal mean."""
    percent, data = load_kinematics()
    x = np.linspace(0, 100, 101)
    return {key: float(np.sqrt(np.mean((a.mean(axis=0) - np.interp(x, percent, data[key][0])) ** 2)))
            for key, a in angles.items() if len(a)}


def joint_angles_figure(angles, path):
    percent, data = load_kinematics()
    x = np.linspace(0, 100, 101)
    fig, axes = plt.subplots(3, 1, figsize=(6, 8), sharex=True)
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
    plt.close(fig)


def hat_control_figure(log, cycles, path):
    panels = ((3, "force x (N)"), (4, "force y (N)"), (0, "frontal-plane moment, about x (N·m)"),
              (1, "sagittal-plane moment, about y (N·m)"))
    x = np.linspace(0, 100, 101)
    fig, axes = plt.subplots(4, 1, figsize=(6, 9), sharex=True)
    for ax, (k, label) in zip(axes, panels):
        for a, b in cycles:
            ax.plot(x, gait.resample_cycle(log["hat_wrench"][:, k], a, b), color="tab:red", lw=0.6, alpha=0.5)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylabel(label, fontsize=8)
    axes[0].set_title(f"HAT controller, {len(cycles)} cycles")
    axes[-1].set_xlabel("% gait cycle")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def stride_figure(summary, rows, path, parameter_label):
    """Fig. 6: a circle per stride, a line through the per-level means."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([r["level"] for r in rows], [r["stride_length_m"] for r in rows], "o", mfc="none", color="tab:blue")
    means = [(e["level"], e["stride_length_m"]["mean"]) for e in summary["levels"]
             if e["ok"] and e["stride_length_m"]["count"]]
    if means:
        ax.plot(*zip(*means), "-", color="tab:blue")
    ax.set_xlabel(parameter_label)
    ax.set_ylabel("stride length (m)")
    ax.set_title("Stride length vs hip-extensor activation")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def step_figure(summary, rows, path, parameter_label):
    """Fig. 7: right steps as circles with a solid line through their means, left steps
    as crosses with a dash-dot line."""
    fig, ax = plt.subplots(figsize=(6, 4))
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
    ax.set_title("Right and left step length vs hip-extensor activation")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
