"""The scorecard's metrics, one place: each is a name, a unit, a label and how to read it
from a trial's run. `evaluate.trial_row`, the scorecard's CSV columns and its page's table
all come from `METRICS`; a new metric is one more entry here.
"""

import dataclasses
import functools
from typing import Callable

import numpy as np

from biped_drake import hand_work


@dataclasses.dataclass(frozen=True)
class TrialRun:
    """What a metric reads: a run's metrics.json content and its log."""

    metrics: dict
    log: dict
    scenario: object = None  # the trial's Scenario: where its payloads sit (see hat_work_J)

    @property
    def summary(self):
        return self.metrics["gait"]["summary"]

    @functools.cached_property
    def work_J(self):
        """Positive mechanical work of the actuators (J), or None for a lean log (no
        actuator_moment logged)."""
        if "actuator_moment" not in self.log:
            return None
        return positive_work(self.log)

    @property
    def moved(self):
        """A walk that went somewhere: a quantity per metre means something."""
        return self.summary["forward_progress_m"] > 0.1

    @property
    def moving(self):
        """A walk that went somewhere, with its actuators' work: work per metre means something."""
        return self.work_J is not None and self.moved

    @functools.cached_property
    def hat_work_J(self):
        """The hand's (the HAT controller's) work ∫|P|dt in J, replayed from the log
        (`hand_work`), or None for a log without the hand's wrench or the state, or for a
        body heavier than the bare model with no scenario to say where the load sits."""
        if any(name not in self.log for name in ("t", "q", "v", "hat_wrench")):
            return None
        if self.scenario is not None:
            carried = self.scenario.disturbances
        elif np.isclose(self.metrics.get("total_mass_kg", np.nan), hand_work.bare_mass()):
            carried = ()  # the bare body: nothing carried moves the centre of mass
        else:
            return None
        return hand_work.hand_work_J(self.log, carried)


def positive_work(log):
    """Positive mechanical work of the actuators (J): ∫ Σ max(τ·ω, 0) dt over the log."""
    return hand_work.time_integral(log["t"], np.maximum(log["actuator_moment"] * log["v"], 0.0).sum(axis=1))


RECOVERY_BAND = 0.03  # a stride within ±3 % of the walk's own before the push has recovered
RECOVERY_REFERENCE_CYCLES = 2  # the walk's own stride: the mean of the last cycles before the push


def recovery_cycles(log, gait, band=RECOVERY_BAND):
    """Complete cycles after a push's start until a stride within ±band of the mean stride
    of the last RECOVERY_REFERENCE_CYCLES cycles that ended before it (the last ones: a
    controller may still be settling earlier). None: no push, no stride before it, or
    none back."""
    if "push_force" not in log or not np.any(log["push_force"]):
        return None
    t = log["t"]
    start = t[np.argmax(np.any(log["push_force"] != 0, axis=1))]
    ends = np.array([t[b] for _, b in gait["cycles"]])
    strides = np.asarray(gait["stride_length_m"])
    before, after = strides[ends < start], strides[ends >= start]
    if not len(before):
        return None
    back = np.flatnonzero(np.abs(after / before[-RECOVERY_REFERENCE_CYCLES:].mean() - 1.0) <= band)
    return int(back[0]) + 1 if len(back) else None


def _step_asymmetry(run):
    right, left = (run.summary[f"{side}_step_length_m"]["mean"] for side in ("right", "left"))
    return right - left if right is not None and left is not None else None


def _push_applied(run):
    # None without a push; False if a push never acted in full (it waited for a gait event
    # the walk never reached, or the trial ended first): no push survived.
    pushes = run.metrics["pushes"]
    return all(p["applied"] for p in pushes) if pushes else None


def _cost_of_transport(run):
    if not run.moving:
        return None
    weight = run.metrics["total_mass_kg"] * run.metrics["gravity_m_per_s2"]
    return run.work_J / (weight * run.summary["forward_progress_m"])


@dataclasses.dataclass(frozen=True)
class Metric:
    name: str  # the scorecard's column
    unit: str  # "" for a count, a ratio or a flag
    label: str  # the page's header
    value: Callable  # TrialRun -> a number, a flag or None
    on_page: bool = False  # a column of index.html's table


def _hat(kind, axis, on_page=False):
    return Metric(f"hat_{kind}_{axis}_rms", "N·m" if kind == "moment" else "N", f"HAT {kind} {axis} RMS",
                  lambda run: run.summary["hat_effort_rms"][f"{kind}_{axis}"]["mean"], on_page)


def _rms_to_normal(joint):
    return Metric(f"rms_to_normal_{joint}_deg", "deg", f"RMS to normal {joint}",
                  lambda run: run.summary.get("rms_to_normal_deg", {}).get(joint))


METRICS = (
    Metric("survived", "", "survived", lambda run: not run.metrics["fell"], on_page=True),
    # Beside survival, as OpenSim reports its reserve actuators: how hard the hand worked.
    Metric("hat_work_J", "J", "HAT hand work", lambda run: run.hat_work_J, on_page=True),
    Metric("hat_work_J_per_m", "J/m", "HAT hand work per metre",
           lambda run: run.hat_work_J / run.summary["forward_progress_m"]
           if run.hat_work_J is not None and run.moved else None),
    Metric("time_to_fall_s", "s", "fell at", lambda run: run.metrics["fall_time_s"], on_page=True),
    Metric("distance_m", "m", "distance", lambda run: run.summary["forward_progress_m"], on_page=True),
    Metric("speed_m_per_s", "m/s", "speed", lambda run: run.summary["speed_m_per_s"], on_page=True),
    Metric("stride_mean_m", "m", "stride", lambda run: run.summary["stride_length_m"]["mean"], on_page=True),
    Metric("stride_cv", "", "stride CV", lambda run: run.summary["stride_cv"], on_page=True),
    # People prefer steps 0.13 leg lengths wide, 0.12 m for 0.93 m legs (Donelan, Kram & Kuo 2001).
    Metric("step_width_m", "m", "step width", lambda run: run.summary["step_width_m"]["mean"]),
    Metric("lateral_drift_m", "m", "lateral drift", lambda run: run.summary["lateral_drift_m"]),
    # A walk whose feet pass through each other is not one a body could walk.
    Metric("leg_overlap_m", "m", "legs' overlap", lambda run: run.summary["leg_overlap_m"]),
    Metric("stance_foot_turn_deg", "deg", "a stance foot's turn", lambda run: run.summary["stance_foot_turn_deg"]),
    Metric("step_asymmetry_m", "m", "step asymmetry (right - left)", _step_asymmetry),
    Metric("push_applied", "", "push applied", _push_applied, on_page=True),
    Metric("push_recovery_cycles", "cycles", "recovered in",
           lambda run: recovery_cycles(run.log, run.metrics["gait"]), on_page=True),
    _hat("moment", "x"),
    _hat("moment", "y", on_page=True),  # the hand's sagittal moment: what holds the trunk up
    _hat("moment", "z"),
    _hat("force", "x"),
    _hat("force", "y"),
    Metric("hat_force_x_percent_bw", "% BW", "HAT force x RMS",
           lambda run: run.summary["hat_force_rms_percent_body_weight"]["x"]),
    Metric("hat_force_y_percent_bw", "% BW", "HAT force y RMS",
           lambda run: run.summary["hat_force_rms_percent_body_weight"]["y"], on_page=True),
    Metric("positive_work_J_per_m", "J/m", "actuator work per metre",
           lambda run: run.work_J / run.summary["forward_progress_m"] if run.moving else None),
    Metric("cost_of_transport", "", "cost of transport", _cost_of_transport, on_page=True),
    *(_rms_to_normal(joint) for joint in ("hip", "knee", "ankle")),
)
NAMES = tuple(m.name for m in METRICS)


def row(run: TrialRun):
    """{metric name: value} of every metric."""
    return {m.name: m.value(run) for m in METRICS}


def format_value(value):
    """A cell: three significant digits, flags as yes/no, nothing for None."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.3g}"
    return str(value)
