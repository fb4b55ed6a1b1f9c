"""Stride tracking: the stride controller (`--controller stride`) on a scenario over a
schedule of target strides, and how well it tracks them.

    python scripts/stride_tracking.py [--config FILE] [--duration 100] [--out out/stride_tracking]
                                      [--targets "[[0, 1.20], [35, 1.45], [70, 1.30]]"] [--kp N] [--ki N]

Writes the usual walk outputs (log.npz, metrics.json, config.yaml, Figures 3 and 5; with
--replay also replay.html) and, in the same folder, `stride_tracking.png` (the stride per
cycle against the target, and the level the controller played) and `tracking.json`: per
target segment the cycles it took to come within ±3 % and the mean absolute error after,
per push the cycles to recover, and the cycles themselves. Prints them against the bars
(each target reached within ±3 % in <= 5 cycles and held with a mean absolute error <=
2 %; recovery within 5 cycles of each push; no fall) and exits 1 if one is missed.
Pushes come from the scenario (`disturbances: [!Push {...}]`, docs/scenario.md, "Disturbances"); a
scenario that names the stride controller keeps its params unless an option overrides one.

    python scripts/stride_tracking.py --suite [FILE] [--duration 30] [--workers 2] [--out out/stride_pushes]

runs instead every trial of an evaluation suite (default: the shipped one) with one push,
each for --duration s (30 by default: the suite's 15 s leave too few cycles after a push
to count five), on a process pool, and checks the recovery bar for each push it survives:
back within ±3 % of its target within 5 cycles, and staying there until the target
changes. Writes `recovery.json` and exits 1 if a survived push misses the bar or a trial
crashes; a trial that ends before its push (a gait event never reached) is reported and
left out of the bar.
"""

import argparse
import dataclasses
import json
import sys

import numpy as np
import yaml

from biped_drake import batch, evaluate, figures, load_scenario, run, stride_analysis
from biped_drake.config import ConfigError, Push, dump_scenario, load_scenario_text, validate
from biped_drake.controllers import stride
from biped_drake.outputs import OutputError, OutputFolder, write_walk

SETTLE_CYCLES = 5
TOLERANCE = 0.03
MAX_MAE = 0.02


def tracking_report(result, params, cycles):
    """tracking.json's content from a finished run and its cycles (`stride_analysis.logged_cycles`)."""
    segments = stride_analysis.segment_tracking(cycles, params.targets, tolerance=TOLERANCE)
    starts = stride_analysis.push_starts(result.log)
    changes = [t for t, _ in params.targets[1:]]
    pushes = []
    for start in starts:
        until = min([t for t in starts + changes if t > start], default=np.inf)
        pushes.append(stride_analysis.target_recovery(cycles, start, until=until, tolerance=TOLERANCE))
    return {
        "fell": result.metrics["fell"],
        "fall_time_s": result.metrics["fall_time_s"],
        "params": dataclasses.asdict(params),
        "segments": segments,
        "pushes": pushes,
        "cycles": {k: v.tolist() for k, v in cycles.items()},
    }


def bars(report):
    """[(name, ok, detail)] for the stride tracking's acceptance bars."""
    out = [("no fall", not report["fell"], f"fell at {report['fall_time_s']}" if report["fell"] else "walked")]
    for s in report["segments"]:
        name = f"{s['target_m']:.2f} m from {s['start_s']:g} s"
        settle, mae = s["settle_cycles"], s["mae"]
        out.append((f"{name}: within ±{100 * TOLERANCE:g} % in <= {SETTLE_CYCLES} cycles",
                    settle is not None and settle <= SETTLE_CYCLES, f"cycle {settle} of {s['cycles']}"))
        out.append((f"{name}: mean absolute error after <= {100 * MAX_MAE:g} %", mae is not None and mae <= MAX_MAE,
                    "none" if mae is None else f"{100 * mae:.2f} % (largest {100 * s['max_error']:.2f} %)"))
    for p in report["pushes"]:
        n = p["recovered_cycles"]
        err = p["push_cycle_error"]
        out.append((f"push at {p['push_start_s']:.2f} s: recovered in <= {SETTLE_CYCLES} cycles",
                    n is not None and n <= SETTLE_CYCLES,
                    f"cycle {n}; the push's cycle off by {'?' if err is None else f'{100 * err:.1f}'} %"))
    return out


def push_trial(job):
    """Worker: (trial name, scenario YAML) -> the trial's fall and its push's recovery."""
    name, scenario_yaml = job
    scenario = load_scenario_text(scenario_yaml)
    result = run.simulate(scenario)
    typed = stride.stride_params(**scenario.controller.params)
    cycles = stride_analysis.logged_cycles(result.log, scenario, typed)
    out = {"trial": name, "fell": result.metrics["fell"], "fall_time_s": result.metrics["fall_time_s"]}
    starts = stride_analysis.push_starts(result.log)  # none if the walk ended before the push's gait event
    if not starts:
        return {**out, "pushed": False}
    until = min([t for t, _ in typed.targets if t > starts[0]], default=np.inf)  # a new target is no push's
    recovery = stride_analysis.target_recovery(cycles, starts[0], until=until, tolerance=TOLERANCE)
    return {**out, "pushed": True, **recovery}


def suite_recovery(scenario, suite_path, workers, out):
    """--suite: the recovery bar over every push trial of the suite; the exit status."""
    if any(isinstance(d, Push) for d in scenario.disturbances):
        raise ConfigError("--suite: the scenario pushes already; the suite's trials bring the pushes")
    suite = evaluate.load_suite(suite_path)
    trials = [t for t in suite.trials if evaluate.push_impulses(t)]
    if not trials:
        raise ConfigError(f"{suite_path or evaluate.DEFAULT_SUITE}: the suite has no trial with one push")
    jobs = [(t.name, dump_scenario(evaluate.trial_scenario(scenario, t, scenario.duration))) for t in trials]

    def progress(i, result):
        print(f"  {trials[i].name}: {'fell' if result.get('fell') else 'walked' if result['ok'] else 'error'}",
              flush=True)

    with OutputFolder(out) as folder:
        with batch.open_executor(workers=workers) as executor:
            results = batch.run_jobs(executor, push_trial, jobs, progress=progress)
        results = [{"trial": t.name, **r} for t, r in zip(trials, results)]
        report = {"duration_s": scenario.duration, "tolerance": TOLERANCE,
                  "trials": [{k: v for k, v in r.items() if k not in ("ok", "traceback")} for r in results]}
        out = folder.commit(lambda staging: (staging / "recovery.json").write_text(json.dumps(report, indent=2)))
    pushed = [r for r in results if r["ok"] and r["pushed"]]
    survived = [r for r in pushed if not r["fell"]]
    missed = [r for r in survived if r["recovered_cycles"] is None or r["recovered_cycles"] > SETTLE_CYCLES]
    crashed = [r for r in results if not r["ok"]]
    for r in results:
        if not r["ok"]:
            detail = f"crashed: {r['error']}"
        elif not r["pushed"]:
            detail = f"ended at {r['fall_time_s'] or scenario.duration:.2f} s before its push"
        elif r["fell"]:
            detail = f"fell at {r['fall_time_s']:.2f} s"
        else:
            err = r["push_cycle_error"]
            detail = (f"push cycle {'?' if err is None else f'{100 * err:4.1f}'} % off, "
                      f"recovered at cycle {r['recovered_cycles']}")
        print(f"{r['trial']:32s} {detail}")
    ok = not missed and not crashed
    print(f"{'PASS' if ok else 'FAIL'}  {len(survived)} of {len(pushed)} pushes survived, "
          f"{len(survived) - len(missed)} back within ±{100 * TOLERANCE:g} % of the target in <= {SETTLE_CYCLES} "
          f"cycles{f'; {len(crashed)} crashed' if crashed else ''}; recovery.json in {out}")
    return 0 if ok else 1


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", help="scenario YAML (default: the shipped scenario)")
    parser.add_argument("--duration", type=float, help="s (default 100; 30 with --suite)")
    parser.add_argument("--out", help="output folder (default out/stride_tracking; out/stride_pushes with --suite)")
    parser.add_argument("--suite", nargs="?", const="", help="the push trials of this evaluation suite "
                        "(default: the shipped one) instead of one walk")
    parser.add_argument("--workers", type=int, default=2, help="processes for --suite (default 2)")
    parser.add_argument("--targets", help="YAML [[time s, stride m], ...] (default: the controller's)")
    parser.add_argument("--kp", type=float, help="N·m per m (default: the controller's)")
    parser.add_argument("--ki", type=float, help="N·m per m and cycle (default: the controller's)")
    parser.add_argument("--replay", action="store_true", help="also record replay.html")
    args = parser.parse_args()
    try:
        scenario = load_scenario(args.config)
        params = dict(scenario.controller.params) if scenario.controller.factory == "stride" else {}
        if args.targets is not None:
            params["targets"] = yaml.safe_load(args.targets)
        for name in ("kp", "ki"):
            if getattr(args, name) is not None:
                params[name] = getattr(args, name)
        typed = stride.stride_params(**params)
        duration = args.duration if args.duration is not None else 30.0 if args.suite is not None else 100.0
        scenario = dataclasses.replace(scenario, duration=duration,
                                       controller=dataclasses.replace(scenario.controller, factory="stride",
                                                                      params=params))
        validate(scenario)
    except (ConfigError, yaml.YAMLError) as e:
        print(f"stride_tracking: error: {e}", file=sys.stderr)
        return 2
    if args.suite is not None:
        if args.replay:
            print("stride_tracking: error: --replay records one walk, not a --suite", file=sys.stderr)
            return 2
        try:
            return suite_recovery(scenario, args.suite or None, args.workers, args.out or "out/stride_pushes")
        except (ConfigError, batch.BatchError, OutputError) as e:
            print(f"stride_tracking: error: {e}", file=sys.stderr)
            return 2

    with OutputFolder(args.out or "out/stride_tracking") as folder:
        result = run.simulate(scenario, replay=args.replay)
        cycles = stride_analysis.logged_cycles(result.log, scenario, typed)
        report = tracking_report(result, typed, cycles)

        def write(staging):
            write_walk(result, staging)
            (staging / "tracking.json").write_text(json.dumps(report, indent=2))
            figures.stride_tracking_figure(
                cycles, typed.targets, staging / "stride_tracking.png",
                duration=result.metrics["simulated_s"], feedforward=lambda r: stride.feedforward_level(r, typed),
                pushes=[p["push_start_s"] for p in report["pushes"]], tolerance=TOLERANCE)

        out = folder.commit(write)
    m = result.metrics
    print(f"{m['simulated_s']:.1f} s simulated in {m['wall_s']:.1f} s; outputs in {out}")
    print(f"kp {typed.kp:g} N·m/m, ki {typed.ki:g} N·m/m per cycle, level range {typed.level_range} N·m")
    for s in report["segments"]:
        strides = ", ".join(f"{x:.3f}" for x in s["strides_m"][:7])
        print(f"  {s['target_m']:.2f} m from {s['start_s']:g} s, {s['cycles']} cycles: {strides}, ...")
    results = bars(report)
    for name, ok, detail in results:
        print(f"{'PASS' if ok else 'FAIL'}  {name}: {detail}")
    return 0 if all(ok for _, ok, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
