"""The balance controller against the open-loop pattern: both walks, the walking bars,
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
import math
import signal
import sys

from biped_drake import figures, load_scenario, outputs, run
from biped_drake.config import ConfigError, validate
from biped_drake.walk_checks import WALKING_BARS, bar_fraction
from biped_drake.cli import closed_stdout, interrupt


def measure(value, summary):
    """A bar's measure of a walk; None if the walk has no complete cycle to measure it on
    (its per-cycle means are None, its rms_to_normal_deg empty)."""
    try:
        return value(summary)
    except KeyError:
        return None


def shown(value):
    return "no complete cycle" if value is None else f"{value:.2f}"


def report(args):
    if not (math.isfinite(args.duration) and args.duration > 0):
        raise ConfigError(f"--duration must be a positive number, got {args.duration}")
    base = dataclasses.replace(load_scenario(), duration=args.duration)
    validate(base)  # a duration past the scenario's limit, say
    balance = dataclasses.replace(base, controller=dataclasses.replace(base.controller, factory="balance"))
    # Locked before the walks, so that an unusable --out fails before the long simulation.
    with outputs.OutputFolder(args.out) as folder:
        results = {"open loop": run.simulate(base), "balance": run.simulate(balance)}
        rows = []
        for label, value, low, high in WALKING_BARS:
            values = {name: measure(value, r.metrics["gait"]["summary"]) for name, r in results.items()}
            met = values["balance"] is not None and bar_fraction(values["balance"], low, high) <= 1.0
            rows.append({"bar": label, **values, "pass": bool(met)})
        fell = {name: r.metrics["fell"] for name, r in results.items()}

        def write(staging):
            for name, result in results.items():
                walk = staging / name.replace(" ", "_")
                walk.mkdir()
                outputs.write_walk(result, walk)
            runs = {name: (r.log, r.metrics["gait"]["cycles"]) for name, r in results.items()}
            with open(staging / "hat_control_comparison.png", "wb") as f:
                figures.hat_control_comparison_figure(runs, f)
            bars = {"duration_s": args.duration, "fell": fell, "bars": rows}
            (staging / "bars.json").write_text(json.dumps(bars, indent=2))

        path = folder.commit(write)
    for row in rows:
        print(f"{'PASS' if row['pass'] else 'FAIL'}  {row['bar']}: balance {shown(row['balance'])}, "
              f"open loop {shown(row['open loop'])}")
    print(f"fell: {fell}; outputs in {path}")
    return 0 if all(row["pass"] for row in rows) and not fell["balance"] else 1


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=100.0, help="s of each walk")
    parser.add_argument("--out", default="out/balance")
    args = parser.parse_args()
    signal.signal(signal.SIGTERM, interrupt)  # as Ctrl-C: the staging folder removed, --out untouched
    try:
        return report(args)
    except (ConfigError, outputs.OutputError, run.SimulationError) as e:
        print(f"biped-drake: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return closed_stdout("the report (the outputs are written)")
    except KeyboardInterrupt:
        print("biped-drake: interrupted; the output folder was not changed", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
