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
from biped_drake.controllers.balance import WALKING_BARS, bar_fraction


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
    for label, value, low, high in WALKING_BARS:
        values = {name: value(r.metrics["gait"]["summary"]) for name, r in results.items()}
        rows.append({"bar": label, **values, "pass": bool(bar_fraction(values["balance"], low, high) <= 1.0)})
        print(f"{'PASS' if rows[-1]['pass'] else 'FAIL'}  {label}: balance {values['balance']:.2f}, "
              f"open loop {values['open loop']:.2f}")
    fell = {name: r.metrics["fell"] for name, r in results.items()}
    print(f"fell: {fell}; outputs in {args.out}")
    outputs.atomic_write(args.out / "bars.json", json.dumps({"duration_s": args.duration, "fell": fell, "bars": rows},
                                                          indent=2))
    return 0 if all(row["pass"] for row in rows) and not fell["balance"] else 1


if __name__ == "__main__":
    sys.exit(main())
