"""The balance controller against the open-loop pattern: both walks, the issue's bars,
and Figure 5 of both on the same axes.

    python scripts/balance_report.py [--duration 100] [--out out/balance]

Walks the default scenario with the open-loop schedule and with `--controller balance`
(the paper's HAT controller present in both, at its shipped gains), writes each walk's
outputs to OUT/open_loop and OUT/balance, `hat_control_comparison.png` (Figure 5 of both)
and `bars.json`, and prints every bar with the measured values. Exits 1 if a bar is missed.
"""

import argparse
import dataclasses
import json
import sys
from pathlib import Path

from biped_drake import figures, load_scenario, outputs, run

# (label, metric path in gait summary, test): issue 11's bars for the 100 s walk.
BARS = (
    ("HAT sagittal moment RMS <= 20 N·m", lambda s: s["hat_effort_rms"]["moment_y"]["mean"], lambda v: v <= 20),
    ("HAT frontal moment RMS <= 10 N·m", lambda s: s["hat_effort_rms"]["moment_x"]["mean"], lambda v: v <= 10),
    ("HAT forward force RMS <= 2 % BW", lambda s: s["hat_force_rms_percent_body_weight"]["x"], lambda v: v <= 2),
    ("HAT lateral force RMS <= 2 % BW", lambda s: s["hat_force_rms_percent_body_weight"]["y"], lambda v: v <= 2),
    ("|mean HAT Fx| <= 5 N", lambda s: s["hat_force_x_mean_N"], lambda v: abs(v) <= 5),
    ("pelvic tilt mean 8-12 deg", lambda s: s["pelvic_tilt_mean_deg"]["mean"], lambda v: 8 <= v <= 12),
    ("pelvic tilt excursion <= 7 deg", lambda s: s["pelvic_tilt_excursion_deg"]["mean"], lambda v: v <= 7),
    ("RMS to normal hip <= 6 deg", lambda s: s["rms_to_normal_deg"]["hip"], lambda v: v <= 6),
    ("RMS to normal knee <= 8 deg", lambda s: s["rms_to_normal_deg"]["knee"], lambda v: v <= 8),
    ("RMS to normal ankle <= 5 deg", lambda s: s["rms_to_normal_deg"]["ankle"], lambda v: v <= 5),
)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=100.0, help="s of each walk")
    parser.add_argument("--out", type=Path, default=Path("out/balance"))
    args = parser.parse_args()
    base = dataclasses.replace(load_scenario(), duration=args.duration)
    balance = dataclasses.replace(base, controller=dataclasses.replace(base.controller, factory="balance"))
    results = {"open loop": run.simulate(base), "balance": run.simulate(balance)}
    args.out.mkdir(parents=True, exist_ok=True)
    for name, result in results.items():
        outputs.save_walk(result, args.out / name.replace(" ", "_"))
    runs = {name: (r.log, r.metrics["gait"]["cycles"]) for name, r in results.items()}
    with open(args.out / "hat_control_comparison.png", "wb") as f:
        figures.hat_control_comparison_figure(runs, f)
    rows = []
    for label, value, ok in BARS:
        values = {name: value(r.metrics["gait"]["summary"]) for name, r in results.items()}
        rows.append({"bar": label, **values, "pass": bool(ok(values["balance"]))})
        print(f"{'PASS' if rows[-1]['pass'] else 'FAIL'}  {label}: balance {values['balance']:.2f}, "
              f"open loop {values['open loop']:.2f}")
    fell = {name: r.metrics["fell"] for name, r in results.items()}
    print(f"fell: {fell}; outputs in {args.out}")
    outputs.atomic_write(args.out / "bars.json", json.dumps({"duration_s": args.duration, "fell": fell, "bars": rows},
                                                          indent=2))
    return 0 if all(row["pass"] for row in rows) and not fell["balance"] else 1


if __name__ == "__main__":
    sys.exit(main())
