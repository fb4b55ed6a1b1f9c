"""Checks a walk's log against the walking criteria, from log.npz and the SDF alone.

    python scripts/check_walk.py out/walk/log.npz [--min-strides 53]

Replays q through models/biped.sdf's collision geometry: no fall, only the feet more
than 5 mm into the ground, a foot within 5 mm of it at every instant after 3 s (heights
along the logged ground normal, so a sloped walk is judged on its slope), the stride
count, cycle time, stride length and its variation, forward progress, lateral drift,
and a HAT that never propels on average. Exits 1 if any check fails.
"""

import argparse
import sys

import numpy as np

from biped_drake import anthropometry, gait_metrics


def checks(log, min_strides, duration):
    g = gait_metrics.analyze(log, anthropometry.BODY_MASS_KG * 9.81, skip_cycles=0)
    s = g["summary"]
    t = log["t"]
    names = list(log["position_names"])
    pelvis = log["q"][:, [names.index(f"pelvis_{axis}") for axis in "xyz"]]
    z = pelvis @ np.asarray(log.get("ground_normal", (0.0, 0.0, 1.0)))  # above the ground plane
    return [
        (f"logged {duration:g} s", t[-1] >= duration - 1e-9, f"{t[-1]:.2f} s logged"),
        ("no fall: pelvis above 60 % of its start", z.min() >= 0.6 * z[0], f"lowest {100 * z.min() / z[0]:.0f} %"),
        ("only the feet more than 5 mm into the ground", s["lowest_non_foot_point_m"] > -0.005,
         f"lowest other segment point {1000 * s['lowest_non_foot_point_m']:.1f} mm"),
        ("no flight phase after 3 s", s["flight_fraction_after_3s"] == 0.0,
         f"{100 * s['flight_fraction_after_3s']:.2f} % of samples with both feet above 5 mm"),
        (f"at least {min_strides} complete strides", g["strides"] >= min_strides, f"{g['strides']} strides"),
        ("mean cycle 1.85 ± 0.05 s", abs(s["cycle_time_s"]["mean"] - 1.85) <= 0.05,
         f"{s['cycle_time_s']['mean']:.4f} s"),
        ("mean stride >= 0.6 m", s["stride_length_m"]["mean"] >= 0.6, f"{s['stride_length_m']['mean']:.3f} m"),
        ("stride CV <= 10 %", s["stride_cv"] <= 0.10, f"{100 * s['stride_cv']:.2f} %"),
        ("forward progress >= 30 m", s["forward_progress_m"] >= 30.0, f"{s['forward_progress_m']:.1f} m"),
        ("lateral drift <= 0.5 m", s["lateral_drift_m"] <= 0.5, f"{s['lateral_drift_m']:.3f} m"),
        ("mean HAT x force <= 0", s["hat_force_x_mean_N"] <= 0.0, f"{s['hat_force_x_mean_N']:.2f} N"),
    ]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("log", help="log.npz of a walk")
    parser.add_argument("--min-strides", type=int, default=53)
    parser.add_argument("--duration", type=float, default=100.0, help="s the log must cover")
    args = parser.parse_args()
    try:
        log = dict(np.load(args.log))
    except OSError as e:
        print(f"check_walk: cannot read {args.log}: {e}", file=sys.stderr)
        return 2
    results = checks(log, args.min_strides, args.duration)
    for name, ok, detail in results:
        print(f"{'PASS' if ok else 'FAIL'}  {name}: {detail}")
    return 0 if all(ok for _, ok, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
