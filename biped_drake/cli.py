"""Command line: `biped-drake walk | design | tune | sweep` (see `biped-drake -h`).

Bad input ends in one line on stderr naming what is wrong, and exit status 2.
"""

import argparse
import dataclasses
import os
import sys
from pathlib import Path

from biped_drake.config import ConfigError, load_scenario, validate


class UsageError(Exception):
    pass


def _writable_dir(path: Path):
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UsageError(f"cannot create output folder {path}: {e.strerror}") from None
    if not os.access(path, os.W_OK):
        raise UsageError(f"output folder is not writable: {path}")
    return path


def _walk(args):
    from biped_drake import run

    scenario = load_scenario(args.config)
    if args.duration is not None:
        scenario = dataclasses.replace(scenario, duration=args.duration)
        validate(scenario)
    out = _writable_dir(Path(args.out))
    result = run.simulate(scenario, replay=not args.no_replay, progress=not args.quiet)
    run.write_outputs(result, out)
    if not args.quiet:
        m = result.metrics
        status = f"fell at {m['fall_time_s']:.2f} s ({m['fall_reason']})" if m["fell"] else "no fall"
        print(f"{m['simulated_s']:.2f} s simulated in {m['wall_s']:.1f} s ({m['realtime_factor']:.1f}x real time), "
              f"{status}; outputs in {out}")
    return 0


def _design(args):
    from biped_drake import design
    from biped_drake.config import dump_scenario
    from biped_drake.run import atomic_write

    cfg = design.load_design_config(args.stiffness)
    if args.blocks is not None:
        if args.blocks < 1:
            raise UsageError("--blocks must be >= 1")
        cfg.blocks = args.blocks
    base = load_scenario(args.config)
    scenario, designed = design.design_scenario(base, cfg, design.load_kinematics(args.kinematics))
    validate(scenario)
    out = Path(args.out)
    _writable_dir(out.parent)
    atomic_write(out, dump_scenario(scenario))
    table = out.with_name(out.stem + "_setpoints.csv")
    atomic_write(table, design.designed_table(designed, cfg))
    if not args.quiet:
        print(f"wrote {out} and {table}")
    return 0


def _tune(args):
    import time

    from biped_drake import design, tune
    from biped_drake.config import dump_scenario
    from biped_drake.run import atomic_write

    for name in ("generations", "workers"):
        if getattr(args, name) < 1:
            raise UsageError(f"--{name} must be >= 1")
    if args.duration <= 0:
        raise UsageError("--duration must be positive")
    base = load_scenario(args.config)
    cfg = design.load_design_config(args.stiffness)
    out = _writable_dir(Path(args.out))
    start = time.perf_counter()
    scenario, history = tune.tune(base, cfg, generations=args.generations, workers=args.workers, seed=args.seed,
                                  duration=args.duration, popsize=args.popsize, extras=args.extras,
                                  progress=(lambda _: None) if args.quiet else print)
    atomic_write(out / "best.yaml", dump_scenario(scenario))
    atomic_write(out / "history.csv", tune.history_csv(history))
    if not args.quiet:
        print(f"wrote {out / 'best.yaml'} and {out / 'history.csv'} in {time.perf_counter() - start:.0f} s")
    return 0


def _parse_levels(text):
    try:
        levels = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise UsageError(f"--levels must be comma-separated numbers, got {text!r}") from None
    if not levels:
        raise UsageError("--levels is empty")
    return levels


def _executor(args):
    if args.scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise UsageError("--scheduler needs the dask distributed package: pip install 'biped-drake[dask]'") from None
        try:
            client = Client(args.scheduler, timeout="10s")
        except (OSError, TimeoutError) as e:
            raise UsageError(f"cannot reach the Dask scheduler at {args.scheduler}: {e}") from None
        return client.get_executor(), client.close
    from concurrent.futures import ProcessPoolExecutor

    executor = ProcessPoolExecutor(args.workers)
    return executor, executor.shutdown


def _sweep(args):
    from biped_drake import sweep
    from biped_drake.run import write_sweep_outputs

    if args.workers < 1:
        raise UsageError("--workers must be >= 1")
    if args.duration <= 0:
        raise UsageError("--duration must be positive")
    levels = _parse_levels(args.levels)
    scenario = load_scenario(args.config)
    scenario = dataclasses.replace(scenario, duration=args.duration)
    for level in levels:  # a bad path or value fails here, before any run starts
        sweep.with_parameter(scenario, args.parameter, level)
    out = _writable_dir(Path(args.out))
    executor, close = _executor(args)
    progress = None
    bar = None
    if not args.quiet:
        from tqdm import tqdm

        bar = tqdm(total=len(levels), unit="run")

        def progress(result):
            bar.update(1)
            bar.set_postfix_str(f"level {result['level']:g}: " + ("ok" if result["ok"] else "crashed"))

    try:
        results = sweep.sweep(scenario, executor, parameter=args.parameter, levels=levels, replays=args.replays,
                              progress=progress)
    finally:
        close()
        if bar is not None:
            bar.close()
    summary = write_sweep_outputs(results, sweep.summarize(results, args.parameter, args.duration), out,
                                  parameter_label=args.parameter)
    if not args.quiet:
        for e in summary["levels"]:
            if not e["ok"]:
                print(f"level {e['level']:g}: crashed ({e['error']})")
                continue
            s = e["stride_length_m"]
            fell = f", fell at {e['fall_time_s']:.1f} s" if e["fell"] else ""
            mean = f"{s['mean']:.3f}" if s["mean"] is not None else "-"
            print(f"level {e['level']:g}: stride {mean} m over {s['count']} strides{fell}")
        print(f"slope {summary['stride_slope_m_per_unit']} m per unit; outputs in {out}")
    return 0


def parser():
    p = argparse.ArgumentParser(prog="biped-drake", description="3-D bipedal walking on Drake (Skelly & Chizeck 2001).")
    sub = p.add_subparsers(dest="command", required=True)
    walk = sub.add_parser("walk", help="simulate one scenario and write log, metrics, config and replay")
    walk.add_argument("--config", type=Path, help="scenario YAML (overrides the shipped defaults)")
    walk.add_argument("--duration", type=float, help="simulated seconds (overrides the scenario)")
    walk.add_argument("--out", default="out/walk", help="output folder (default: out/walk)")
    walk.add_argument("--no-replay", action="store_true", help="skip the Meshcat replay.html")
    walk.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    walk.set_defaults(func=_walk)

    des = sub.add_parser("design", help="block activations from target kinematics and a stiffness schedule")
    des.add_argument("--kinematics", type=Path, help="target kinematics CSV (default: the shipped normal gait)")
    des.add_argument("--stiffness", type=Path, help="design YAML overriding biped_drake/design.yaml")
    des.add_argument("--config", type=Path, help="base scenario YAML (default: the shipped defaults)")
    des.add_argument("--blocks", type=int, help="blocks per actuator (default: from the design YAML)")
    des.add_argument("--out", default="out/designed.yaml", help="scenario YAML to write")
    des.add_argument("--quiet", action="store_true")
    des.set_defaults(func=_design)

    tun = sub.add_parser("tune", help="refine a designed pattern with CMA-ES over its design targets")
    tun.add_argument("--config", type=Path, help="base scenario YAML (default: the shipped defaults)")
    tun.add_argument("--stiffness", type=Path, help="design YAML to start from (default: biped_drake/design.yaml)")
    tun.add_argument("--seed", type=int, default=1)
    tun.add_argument("--generations", type=int, default=10)
    tun.add_argument("--popsize", type=int, help="candidates per generation (default: CMA-ES's own)")
    tun.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    tun.add_argument("--duration", type=float, default=20.0, help="simulated seconds per evaluation")
    tun.add_argument("--extras", action="store_true", help="also search the initial speed and HAT gains")
    tun.add_argument("--out", default="out/tune")
    tun.add_argument("--quiet", action="store_true")
    tun.set_defaults(func=_tune)

    from biped_drake.sweep import DEFAULT_LEVELS, DEFAULT_PARAMETER

    swp = sub.add_parser("sweep", help="one walk per level of one scenario parameter (Figs. 6 and 7)")
    swp.add_argument("--config", type=Path, help="scenario YAML (default: the shipped defaults)")
    swp.add_argument("--parameter", default=DEFAULT_PARAMETER, help=f"dotted path (default: {DEFAULT_PARAMETER})")
    swp.add_argument("--levels", default=",".join(f"{x:g}" for x in DEFAULT_LEVELS))
    swp.add_argument("--duration", type=float, default=40.0, help="simulated seconds per level")
    swp.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local processes")
    swp.add_argument("--scheduler", help="tcp://HOST:PORT of a running Dask scheduler instead of local processes")
    swp.add_argument("--replays", action="store_true", help="write level_<L>/replay.html for each level")
    swp.add_argument("--out", default="out/sweep")
    swp.add_argument("--quiet", action="store_true")
    swp.set_defaults(func=_sweep)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, UsageError) as e:
        print(f"biped-drake: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("biped-drake: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
