"""The walk against how much of the external hand it gets: issue #21's table.

    python scripts/hand_scale_table.py [--scales 1 0.5 0.2 0.1 0] [--controllers open_loop balance]
                                       [--speeds 0.5 0.7 ...] [--hand scenario|shipped]
                                       [--hand-pitch upright|walker] [--config FILE]
                                       [--duration 100] [--workers 2] [--out out/hand_scale]

For each HAT controller gain scale (every gain of the scenario's `hat_controller`, or with
`--hand shipped` of the shipped defaults' for a scenario with no hand, times it), each
controller and each `--speeds` target (none: the scenario's own; a target sets the HAT's
`forward_v_ref`, and a controller's `speed_target` where its params have one; with
`--hand-pitch walker` the hand's pitch reference is the trunk lean the `simbicon` controller
holds at that speed, its `torso_lean` there, where the shipped hand holds the HAT upright;
the table's `hat_pitch_reference_rad` says which), one walk of `--duration` on the scenario:
when it fell, if it did, and which checks of `biped-drake check` it failed, the hand's
effort (RMS per axis, its work), the cost of transport, each joint's peak activation
(`actuator_peak_N_m`) and the peak moments its actuators gave (`joint_moment_peak_N_m`,
flexing and extending, stiffness and damping included), the cadence, stride and speed, the
RMS to normal gait and the vertical ground reaction force's two peaks in body weights
(normal walking: 1.1-1.2). Writes table.md and table.csv into `--out` (`biped_drake.tables`)
and prints the table.
"""

import argparse
import os
import sys
from pathlib import Path

import numpy as np
from biped_drake import model, run, scorecard_metrics, tables, walk_checks
from biped_drake.config import ConfigError, dump_scenario, load_scenario, load_scenario_text, with_field
from biped_drake.controllers import simbicon

HAT_GAINS = ("rotation_kp", "rotation_kd", "lateral_kp", "lateral_kd", "forward_kv")
CONTROLLERS = {"open_loop": "", "balance": "balance", "stride": "stride", "simbicon": "simbicon"}


def scaled(scenario, scale, controller, hand):
    """`scenario` with every HAT gain `hand`'s times `scale` (a HatControllerConfig: the
    scenario's own, or the shipped defaults' for a scenario with no hand), driven by
    `controller` ("": the schedule)."""
    for gain in HAT_GAINS:
        scenario = with_field(scenario, f"hat_controller.{gain}", getattr(hand, gain) * scale)
    return with_field(scenario, "controller.factory", controller)


def per_dof(values):
    """{generic DOF: the larger of both sides' values (a number, or a pair elementwise)}
    of (joint, value) pairs."""
    out = {}
    for joint, value in values:
        dof = model.generic_dof(joint)
        out[dof] = np.maximum(out.get(dof, 0.0), value).tolist()
    return out


def at_speed(scenario, speed):
    """`scenario` with the HAT's forward damper toward `speed` (m/s), and its controller's
    `speed_target` too if the controller has one (None: `scenario` as it is)."""
    if speed is None:
        return scenario
    scenario = with_field(scenario, "hat_controller.forward_v_ref", speed)
    if "speed_target" in scenario.controller.params:
        scenario = with_field(scenario, "controller.params.speed_target", speed)
    return scenario


def at_walkers_lean(scenario, speed):
    """`scenario` with the hand's pitch reference at the trunk lean (rad) its `simbicon`
    controller's gait has at `speed` (m/s; None: at its `speed_target`), as the hand's damper
    is toward the walker's speed. Its roll and yaw stay the scenario's, and while the walk's
    goal ramps up to `speed` the walker's lean is its gaits' on the way."""
    if scenario.controller.factory != "simbicon":
        name = repr(scenario.controller.factory) if scenario.controller.factory else "none (the schedule)"
        raise ConfigError(f"--hand-pitch walker takes the simbicon controller's torso_lean; the controller is {name}")
    p = simbicon.load_params(scenario.controller.params)
    speed = p.speed_target if speed is None else speed
    lean = simbicon.gait_at(p, speed).torso_lean
    roll, _, yaw = scenario.hat_controller.reference_rpy
    return with_field(scenario, "hat_controller.reference_rpy", [roll, lean, yaw])


def walk(job):
    """Worker: (scenario YAML, scale, controller name, speed target) -> the table's row."""
    scenario_yaml, scale, name, speed = job
    result = run.simulate(load_scenario_text(scenario_yaml))
    trial = scorecard_metrics.TrialRun(result.metrics, result.log, result.scenario)
    s, m = trial.summary, result.metrics
    effort = s["hat_effort_rms"]
    peaks = per_dof((actuator.rsplit("_", 1)[0], peak) for actuator, peak in (m["actuator_peak_N_m"] or {}).items())
    # The moments the actuators gave, stiffness and damping terms included: [flexing, extending].
    delivered = per_dof((m["joint_moment_peak_N_m"] or {}).items())
    grf = s["vertical_grf_peaks_body_weight"]
    rms = s.get("rms_to_normal_deg", {})
    row = {
        "controller": name, "hat_scale": scale, "speed_target_m_per_s": speed,
        "hat_pitch_reference_rad": result.scenario.hat_controller.reference_rpy[1],
        "fell": f"at {m['fall_time_s']:.2f} s" if m["fell"] else "no",
        "checks_failed": walk_checks.failed_checks(result.log, result.scenario.duration),
        "strides": s["stride_length_m"]["count"], "stride_m": s["stride_length_m"]["mean"],
        "speed_m_per_s": s["speed_m_per_s"],
        "cadence_steps_per_min": s["cadence_steps_per_min"],
        "hat_moment_x_rms": effort["moment_x"]["mean"], "hat_moment_y_rms": effort["moment_y"]["mean"],
        "hat_moment_z_rms": effort["moment_z"]["mean"],
        "hat_force_x_percent_bw": s["hat_force_rms_percent_body_weight"]["x"],
        "hat_force_y_percent_bw": s["hat_force_rms_percent_body_weight"]["y"],
        "hat_work_J": trial.hat_work_J,
        "cost_of_transport": scorecard_metrics.row(trial)["cost_of_transport"],
        **{f"rms_to_normal_{j}_deg": rms.get(j) for j in ("hip", "knee", "ankle")},
        "grf_first_peak_bw": grf["first"]["mean"], "grf_second_peak_bw": grf["second"]["mean"],
        **{f"peak_{dof}_N_m": peak for dof, peak in peaks.items()},
        **{f"given_{dof}_{way}_N_m": pair[i] for dof, pair in delivered.items()
           for i, way in enumerate(("flexing", "extending"))},
    }
    return {"row": row}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scales", type=float, nargs="+", default=[1.0, 0.5, 0.2, 0.1, 0.0])
    parser.add_argument("--controllers", nargs="+", default=["open_loop", "balance"], choices=sorted(CONTROLLERS))
    parser.add_argument("--speeds", type=float, nargs="+", default=[None],
                        help="m/s: targets (the HAT's forward_v_ref; a controller's speed_target)")
    parser.add_argument("--hand", choices=("scenario", "shipped"), default="scenario",
                        help="whose HAT gains the scales multiply: the scenario's, or the shipped defaults'")
    parser.add_argument("--hand-pitch", choices=("upright", "walker"), default="upright",
                        help="the hand's pitch reference: the scenario's (upright as shipped), or the simbicon "
                             "walker's own trunk lean at each speed")
    parser.add_argument("--config", type=Path, help="scenario YAML over the shipped defaults")
    parser.add_argument("--duration", type=float, default=100.0)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", type=Path, default=Path("out/hand_scale"))
    args = parser.parse_args()

    def jobs():
        if any(not 0.0 <= s <= 10.0 for s in args.scales):
            raise ConfigError(f"--scales must each be in [0, 10], got {args.scales}")
        base = with_field(load_scenario(args.config), "duration", args.duration)
        hand = (load_scenario() if args.hand == "shipped" else base).hat_controller

        def scenario(name, speed, scale):
            at_scale = at_speed(scaled(base, scale, CONTROLLERS[name], hand), speed)
            return at_walkers_lean(at_scale, speed) if args.hand_pitch == "walker" else at_scale

        return [(dump_scenario(scenario(name, speed, scale)), scale, name, speed)
                for name in args.controllers for speed in args.speeds for scale in args.scales]

    return tables.main(jobs, walk, args, "hand_scale_table")


if __name__ == "__main__":
    sys.exit(main())
