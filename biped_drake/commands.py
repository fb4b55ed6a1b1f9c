"""The commands of `biped-drake walk | design | tune | sweep | evaluate | optimize | compare |
check` (see `biped-drake -h`); `cli.main` is the entry point that runs them.

Bad input, and any fault that stops a run, ends in one line on stderr naming what is
wrong, and exit status 2; SIGINT and SIGTERM end a run cleanly with status 130, leaving
every output folder as it was.
"""

import contextlib
import dataclasses
import logging
import math
import os
import sys
from pathlib import Path

from biped_drake import arguments, walk_checks
from biped_drake.arguments import one_line
from biped_drake.batch import BatchError
from biped_drake.cli import INTERRUPTED, closed_stdout
from biped_drake.config import ConfigError, load_scenario, validate
from biped_drake.outputs import InterruptedAfterCommit, OutputError, OutputFolder
from biped_drake.run import SimulationError


class UsageError(Exception):
    pass


MAX_POPSIZE = 1000  # candidates of one CMA-ES generation, each a walk


def _positive(args, *names):
    for name in names:
        value = getattr(args, name)
        if value is not None and not (math.isfinite(value) and value > 0):
            raise UsageError(f"--{name} must be a positive number, got {value}")


def _at_least(args, name, low):
    value = getattr(args, name)
    if value is not None and value < low:
        raise UsageError(f"--{name} must be >= {low}, got {value}")


def _scenario(args):
    """The scenario of --config, --controller (where the command has it) and every --set."""
    from biped_drake.config import parse_assignment, with_field

    scenario = _with_controller(load_scenario(args.config), getattr(args, "controller", None))
    for assignment in args.set:
        scenario = with_field(scenario, *parse_assignment(assignment))
    return scenario


def _with_controller(scenario, spec):
    """`scenario` driven by the controller `spec` (module:function or a shipped name), checked
    here so a bad name fails before any run; config.yaml then records it."""
    if spec is None:
        return scenario
    from biped_drake.control import resolve_factory

    from biped_drake.config import complete_params

    resolve_factory(spec)
    return complete_params(dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller,
                                                                                         factory=spec)))


def _progress_bar(total, unit):
    from tqdm import tqdm

    return tqdm(total=total, unit=unit, file=sys.stderr)


def _walk(args):
    from biped_drake import outputs, run

    _positive(args, "duration")
    scenario = _scenario(args)
    if args.duration is not None:
        scenario = dataclasses.replace(scenario, duration=args.duration)
        validate(scenario)
    with OutputFolder(args.out) as folder:
        result = run.simulate(scenario, replay=not args.no_replay, progress=not args.quiet)
        out = folder.commit(lambda staging: outputs.write_walk(result, staging))
    if not args.quiet:
        m = result.metrics
        status = f"fell at {m['fall_time_s']:.2f} s ({m['fall_reason']})" if m["fell"] else "no fall"
        print(f"{m['simulated_s']:.2f} s simulated in {m['wall_s']:.1f} s ({m['realtime_factor']:.1f}x real time), "
              f"{status}; outputs in {out}")
    return 0


def _design(args):
    from biped_drake import design
    from biped_drake.config import dump_scenario
    from biped_drake.outputs import atomic_write

    _at_least(args, "blocks", 1)
    cfg = design.load_design_config(args.design)
    if args.blocks is not None:
        cfg.blocks = args.blocks
    out = Path(args.out)
    if not out.name or out.is_dir():
        raise UsageError(f"--out must name a YAML file, got {args.out!r}")
    base = _scenario(args)
    scenario, designed = design.design_scenario(base, cfg, design.load_kinematics(args.kinematics))
    validate(scenario)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UsageError(f"cannot create folder {out.parent}: {e.strerror or e}") from None
    table = out.with_name(out.stem + "_setpoints.csv")
    atomic_write(out, dump_scenario(scenario))
    atomic_write(table, design.designed_table(designed, cfg))
    if not args.quiet:
        print(f"wrote {out} and {table}")
    return 0


def _tune(args):
    """`optimize` over tune_space.yaml (the design's targets) against the `tune` preset, on
    one nominal walk of --duration s."""
    from biped_drake import evaluate, objective, tune

    _check_search(args)
    _positive(args, "duration")
    scenario = _scenario(args)
    space = tune.space(scenario, args.design, args.extras)
    suite = tune.suite(args.duration)
    evaluate.trial_scenario(scenario, suite.trials[0], suite.duration)  # a valid scenario for --duration s
    return _search(args, scenario, space, objective.load_objective(preset=tune.PRESET), suite)


def _parse_levels(text):
    parts = [x.strip() for x in text.split(",")]
    if not text.strip() or any(not x for x in parts):
        raise UsageError(f"--levels must be comma-separated numbers with none empty, got {text!r}")
    try:
        levels = [float(x) for x in parts]
    except ValueError:
        raise UsageError(f"--levels must be comma-separated numbers, got {text!r}") from None
    if not all(math.isfinite(x) for x in levels):
        raise UsageError(f"--levels must be finite numbers, got {text!r}")
    return levels


def _sweep(args):
    from biped_drake import batch, outputs, sweep

    batch.check_workers(args.workers)
    _positive(args, "duration")
    levels = _parse_levels(args.levels)
    scenario = dataclasses.replace(_scenario(args), duration=args.duration)
    validate(scenario)
    sweep.check_levels(scenario, args.parameter, levels)  # before any run starts
    if args.scheduler:
        batch.check_scheduler(args.scheduler)
    bar = None if args.quiet else _progress_bar(len(levels), "run")

    def progress(_, result):
        bar.update(1)
        bar.set_postfix_str(f"level {result['level']:g}: " + ("ok" if result["ok"] else "crashed"))

    with OutputFolder(args.out) as folder:
        try:
            with batch.open_executor(workers=args.workers, scheduler=args.scheduler) as executor:
                batch.check_batch(executor, scenario)
                results = sweep.sweep(scenario, executor, parameter=args.parameter, levels=levels,
                                      replays=args.replays, progress=progress if bar else None)
        finally:
            if bar is not None:
                bar.close()
        batch.every_job_crashed(results)
        summary = sweep.summarize(results, args.parameter, args.duration)
        out = folder.commit(lambda staging: outputs.write_sweep(results, summary, sweep.sweep_csv(results), staging,
                                                                parameter_label=sweep.PARAMETER_LABELS.get(
                                                                    args.parameter, args.parameter)))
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
    return _crashed(results, "levels", out)


def _evaluate(args):
    from biped_drake import batch, evaluate

    batch.check_workers(args.workers)
    _positive(args, "duration")
    scenario = _scenario(args)
    suite = evaluate.load_suite(args.suite)
    if args.duration is not None:
        suite = dataclasses.replace(suite, duration=args.duration)
    for trial in suite.trials:  # a bad trial fails here, before any run starts
        evaluate.trial_scenario(scenario, trial, suite.duration)
    if args.scheduler:
        batch.check_scheduler(args.scheduler)
    bar = None if args.quiet else _progress_bar(len(suite.trials), "trial")

    def progress(_, result):
        bar.update(1)

    with OutputFolder(args.out) as folder:
        try:
            with batch.open_executor(workers=args.workers, scheduler=args.scheduler) as executor:
                batch.check_batch(executor, scenario)
                results = evaluate.evaluate(scenario, suite, executor, replays=args.replays,
                                            progress=progress if bar else None)
        finally:
            if bar is not None:
                bar.close()
        batch.every_job_crashed(results)
        card = evaluate.scorecard(suite, results, scenario.controller.factory)
        out = folder.commit(lambda staging: evaluate.write_scorecard(card, suite, results, staging))
    if not args.quiet:
        for row in card["trials"]:
            if not row["ok"]:
                print(f"{row['trial']}: crashed ({row['error']})")
        print(f"{card['survived']}/{len(card['trials'])} trials survived; largest push survived: "
              f"{evaluate.headline_text(card)}; "
              f"scorecard in {out}")
        if card["pushes_not_applied"]:
            print(f"pushes not applied (the trial ended or the walk fell before they acted): "
                  f"{', '.join(card['pushes_not_applied'])}")
    return _crashed(results, "trials", out)


def _check_search(args):
    """The options `optimize` and `tune` share, checked before anything runs."""
    from biped_drake import batch

    batch.check_workers(args.workers)
    _at_least(args, "generations", 1)
    _at_least(args, "popsize", 2)  # CMA-ES recombines at least two candidates
    if args.popsize is not None and args.popsize > MAX_POPSIZE:
        raise UsageError(f"--popsize must be <= {MAX_POPSIZE}, got {args.popsize}")
    if not 0 <= args.seed < 2**32:
        raise UsageError(f"--seed must be in [0, 2**32), got {args.seed}")
    _positive(args, "sigma")
    if args.scheduler:
        batch.check_scheduler(args.scheduler)


def _optimize(args):
    from biped_drake import evaluate, objective, search_space

    _check_search(args)
    _positive(args, "duration")
    if (args.objective is None) == (args.preset is None):
        raise UsageError("give --objective FILE or --preset NAME, one of them")
    scenario = _scenario(args)
    space = search_space.load_space(args.space, scenario, args.design)
    goal = objective.load_objective(args.objective, args.preset)
    suite = evaluate.load_suite(args.suite)
    if args.duration is not None:
        suite = dataclasses.replace(suite, duration=args.duration)
    for trial in suite.trials:
        evaluate.trial_scenario(scenario, trial, suite.duration)
    held_out = None
    if args.validate:
        held_out = evaluate.load_suite(args.validate)  # at its own duration: --duration is the search's
        for trial in held_out.trials:
            evaluate.trial_scenario(scenario, trial, held_out.duration)
    return _search(args, scenario, space, goal, suite, held_out)


def _search(args, scenario, space, goal, suite, held_out=None):
    """The CMA-ES search of `optimize` (and `tune`): generations on one executor, the
    output folder committed after each, --resume from its checkpoint."""
    import time

    from biped_drake import batch, evaluate, optimize

    inputs = optimize.search_inputs(scenario, space, goal, suite, seed=args.seed, popsize=args.popsize,
                                    sigma=args.sigma)
    state = optimize.new_state(space, seed=args.seed, popsize=args.popsize, sigma=args.sigma, inputs=inputs)
    if args.resume:
        state = optimize.resume(state, Path(args.out))
    bar = None if args.quiet else _progress_bar(args.generations, "generation")
    if bar is not None:
        bar.update(state.generation)
    start = time.perf_counter()
    kept = state.generation  # generations the output folder holds whole
    with OutputFolder(args.out) as folder:
        try:
            with batch.open_executor(workers=args.workers, scheduler=args.scheduler) as executor:
                batch.check_batch(executor, scenario)
                while state.generation < args.generations:
                    optimize.run_generation(state, executor, scenario, space, goal, suite)
                    folder.commit(lambda staging: optimize.write_outputs(state, scenario, space, staging))
                    kept = state.generation
                    if bar is not None:
                        bar.update(1)
                        bar.set_postfix_str(f"best {state.best['score']:.4g}")
                validation = None if held_out is None else optimize.validate(executor, scenario, state, space,
                                                                             held_out)
                replay = optimize.best_replay(scenario, state, space, suite)

                def write_all(staging):
                    optimize.write_outputs(state, scenario, space, staging, replay_html=replay,
                                           validated=validation is not None)
                    if validation is not None:
                        optimize.write_validation(validation, held_out, staging)

                folder.commit(write_all)
        except KeyboardInterrupt:
            if not kept:
                raise
            if bar is not None:
                bar.close()
            print(f"biped-drake: interrupted; {args.out} holds the search's first {kept} generations whole "
                  "(--resume continues it)", file=sys.stderr)
            return 130
        finally:
            if bar is not None:
                bar.close()
    if not args.quiet:
        values = ", ".join(f"{d.path} = {v:.4g}" for d, v in zip(space.parameters, state.best.get("values", [])))
        print(f"best score {state.best['score']:.4g} after {state.generation} generations "
              f"({len(state.history)} candidates, {time.perf_counter() - start:.0f} s): {values}; "
              f"outputs in {args.out}")
        if held_out is not None:
            for name, (card, _) in validation.items():
                print(f"held out ({args.validate}), {name}: {card['survived']}/{len(card['trials'])} trials survived; "
                      f"largest push survived: {evaluate.headline_text(card)}")
    crashed = [h for h in state.history if h["error"]]
    if len(crashed) == len(state.history):
        raise BatchError(f"every one of the {len(crashed)} candidates crashed; the first: {crashed[0]['error']}")
    return 0


def _compare(args):
    from biped_drake import compare

    cards = [compare.load_scorecard(folder) for folder in args.folders]
    compare.check_names(cards)
    with OutputFolder(args.out) as folder:
        out = folder.commit(lambda staging: compare.write_comparison(cards, staging))
    if not args.quiet:
        for card in cards:
            print(f"{card['name']}: {card['survived']}/{len(card['trials'])} survived; "
                  f"{_headline(card)}")
        print(f"comparison in {out}")
    return 0


def _headline(card):
    from biped_drake import evaluate

    return evaluate.headline_text({"pushes_not_applied": [], "largest_impulse_tried_N_s": {}, **card})


def _crashed(results, what, out):
    """Exit status 1, and one line naming the first, when some runs of a batch crashed."""
    crashed = [r for r in results if not r["ok"]]
    if not crashed:
        return 0
    print(f"biped-drake: error: {len(crashed)} of {len(results)} {what} crashed (the first: {crashed[0]['error']}); "
          f"the others are in {out}", file=sys.stderr)
    return 1


COMMANDS = {"walk": _walk, "design": _design, "tune": _tune, "sweep": _sweep, "evaluate": _evaluate,
            "optimize": _optimize, "compare": _compare, "check": walk_checks.run}


def run(argv):
    """Parses `argv` and runs its command: its exit status. Every fault is one line on
    stderr; an interrupt (KeyboardInterrupt, which SIGTERM raises too: `cli.main`) ends
    in one line and 130."""
    try:
        args = arguments.parser().parse_args(arguments.numbers_as_values(argv))
        if getattr(args, "quiet", False):
            logging.getLogger("drake").setLevel(logging.WARNING)  # Meshcat's address is no news to --quiet
        status = COMMANDS[args.command](args)
        sys.stdout.flush()  # a full disk or a closed pipe is found here, not at exit
        return status
    except (ConfigError, UsageError, OutputError, BatchError, SimulationError) as e:
        print(f"biped-drake: error: {one_line(e)}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the outputs are written: say so once
        return closed_stdout("the summary")
    except InterruptedAfterCommit as e:
        print(f"biped-drake: interrupted; the run had finished, its outputs are complete in {one_line(e.path)}",
              file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print(INTERRUPTED, file=sys.stderr)
        return 130
    except OSError as e:  # the machine's, not the input's: a full disk, a folder gone
        where = f" ({one_line(e.filename)})" if e.filename else ""
        with contextlib.suppress(OSError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        print(f"biped-drake: error: {e.strerror or e}{where}", file=sys.stderr)
        return 2
