"""The `biped-drake` command line: every command's options (`parser`) and what argv must
look like before argparse reads it; the commands themselves are in `commands.py`."""

import argparse
import os
import re
from pathlib import Path


def numbers_as_values(argv):
    """`--levels -5,150` as `--levels=-5,150`: argparse reads a value that starts with '-'
    and is not one plain number as an option."""
    out = []
    for arg in argv:
        if out and out[-1] in VALUE_OPTIONS and arg.startswith("-") and _NUMBER_LIST.match(arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


VALUE_OPTIONS = ("--levels", "--duration")
_NUMBER_LIST = re.compile(r"^-[\d.]")


def _parents():
    """The options several commands share, declared once."""
    from biped_drake.control import SHIPPED

    scenario = argparse.ArgumentParser(add_help=False)
    scenario.add_argument("--config", type=Path, help="scenario YAML (overrides the shipped defaults)")
    scenario.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                          help="set one scenario field by its dotted path, after --config (repeatable): "
                               "--set hat_controller.rotation_kp=500")
    controller = argparse.ArgumentParser(add_help=False)
    controller.add_argument("--controller", metavar="SPEC",
                            help=f"a shipped controller ({', '.join(sorted(SHIPPED))}) or package.module:function of "
                                 "a marked factory (overrides the scenario's)")
    workers = argparse.ArgumentParser(add_help=False)
    workers.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local processes (default: cores)")
    workers.add_argument("--scheduler", help="tcp://HOST:PORT of a running Dask scheduler instead of local processes")
    quiet = argparse.ArgumentParser(add_help=False)
    quiet.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    return scenario, controller, workers, quiet


class _Parser(argparse.ArgumentParser):
    """argparse with its errors as every other: one line, exit status 2."""

    def error(self, message):
        self.exit(2, f"biped-drake: error: {one_line(message)} (see {self.prog} -h)\n")


# evaluate.SHIPPED_SUITES, named here so that --help need not import evaluate.
SUITE_HELP = "suite YAML, or a shipped suite's name: default (biped_drake/suite.yaml, the default), four_way"


def parser():
    p = _Parser(prog="biped-drake", description="3-D bipedal walking on Drake (Skelly & Chizeck 2001).")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    scenario, controller, workers, quiet = _parents()

    walk = sub.add_parser("walk", parents=[scenario, controller, quiet],
                          help="simulate one scenario and write log, metrics, config and replay")
    walk.add_argument("--duration", type=float, help="simulated seconds (overrides the scenario)")
    walk.add_argument("--out", default="out/walk", help="output folder (default: out/walk)")
    walk.add_argument("--no-replay", action="store_true", help="skip the Meshcat replay.html")

    des = sub.add_parser("design", parents=[scenario, quiet],
                         help="block activations from target kinematics and a stiffness schedule")
    des.add_argument("--kinematics", type=Path, help="target kinematics CSV (default: the shipped normal gait)")
    des.add_argument("--design", type=Path, help="design YAML overriding biped_drake/design.yaml")
    des.add_argument("--blocks", type=int, help="blocks per actuator (default: from the design YAML)")
    des.add_argument("--out", default="out/designed.yaml", help="scenario YAML to write")

    tun = sub.add_parser("tune", parents=[scenario, workers, quiet],
                         help="refine a designed pattern with CMA-ES over its design targets (optimize over "
                              "biped_drake/tune_space.yaml, --preset tune, one nominal walk)")
    tun.add_argument("--design", type=Path, help="design YAML to start from (default: biped_drake/design.yaml)")
    tun.add_argument("--seed", type=int, default=1)
    tun.add_argument("--generations", type=int, default=10)
    tun.add_argument("--popsize", type=int, help="candidates per generation (default: CMA-ES's own)")
    tun.add_argument("--sigma", type=float, default=0.3, help="CMA-ES's initial step, in units of each step")
    tun.add_argument("--duration", type=float, default=20.0, help="simulated seconds of the nominal walk")
    tun.add_argument("--extras", action="store_true",
                     help="also search the initial speed (the HAT's gains: name them in an optimize --space)")
    tun.add_argument("--resume", action="store_true", help="continue the search whose checkpoint --out holds")
    tun.add_argument("--out", default="out/tune")

    from biped_drake.sweep import DEFAULT_LEVELS, DEFAULT_PARAMETER

    swp = sub.add_parser("sweep", parents=[scenario, controller, workers, quiet],
                         help="one walk per level of one scenario parameter (Figs. 6 and 7)")
    swp.add_argument("--parameter", default=DEFAULT_PARAMETER, help=f"dotted path (default: {DEFAULT_PARAMETER})")
    swp.add_argument("--levels", default=",".join(f"{x:g}" for x in DEFAULT_LEVELS))
    swp.add_argument("--duration", type=float, default=40.0, help="simulated seconds per level")
    swp.add_argument("--replays", action="store_true", help="write level_<L>/replay.html for each level")
    swp.add_argument("--out", default="out/sweep")

    ev = sub.add_parser("evaluate", parents=[scenario, controller, workers, quiet],
                        help="a controller's scorecard over a suite of disturbance trials")
    ev.add_argument("--suite", help=SUITE_HELP)  # a str: Path would make "./four_way" the name four_way
    ev.add_argument("--duration", type=float, help="simulated seconds per trial (overrides the suite's)")
    ev.add_argument("--replays", action="store_true", help="write TRIAL/replay.html for each trial")
    ev.add_argument("--out", default="out/evaluate")

    from biped_drake import objective

    opt = sub.add_parser("optimize", parents=[scenario, controller, workers, quiet],
                         help="search parameters of the scenario (a controller's, say) by CMA-ES over a suite")
    opt.add_argument("--space", type=Path, required=True, help="space YAML: the parameters, their bounds and steps")
    opt.add_argument("--design", type=Path,
                     help="design YAML over biped_drake/design.yaml, which the space's design.* paths address")
    opt.add_argument("--objective", type=Path, help="objective YAML: weighted terms over the scorecard's columns")
    opt.add_argument("--preset", help=f"a shipped objective: {', '.join(objective.preset_names())}")
    opt.add_argument("--suite", help=SUITE_HELP)
    opt.add_argument("--duration", type=float, help="simulated seconds per trial (overrides the suite's)")
    opt.add_argument("--validate", metavar="SUITE",
                     help="a held-out suite (a file or a shipped name, as --suite): the start and the best are "
                          "evaluated on it at the end, side by side")
    opt.add_argument("--generations", type=int, default=10)
    opt.add_argument("--popsize", type=int, help="candidates per generation (default: CMA-ES's own)")
    opt.add_argument("--sigma", type=float, default=0.5, help="CMA-ES's initial step, in units of each step")
    opt.add_argument("--seed", type=int, default=1)
    opt.add_argument("--resume", action="store_true", help="continue the search whose checkpoint --out holds")
    opt.add_argument("--out", default="out/optimize")

    cmp = sub.add_parser("compare", parents=[quiet], help="several evaluate scorecards side by side on one page")
    cmp.add_argument("folders", nargs="+", metavar="DIR", help="evaluate output folders")
    cmp.add_argument("--out", default="out/compare")

    from biped_drake import walk_checks

    chk = sub.add_parser("check", help="check a walk's log.npz against the walking criteria (no fall, no flight, ...)")
    walk_checks.add_arguments(chk)
    return p


def one_line(text):
    """A message on one line: a path or a value with a newline in it cannot add a second."""
    return " ".join(str(text).split("\n"))
