"""Prints realtime factors (simulated s / wall s, median of 3 runs of 10 s) of
(a) the plant alone with passive joints, (b) the full diagram with point contact,
(c) the full diagram with hydroelastic contact, a profile of (b), the peak memory of a
100 s walk, and the sweep's speed-up of a process pool over serial runs.

Wall time on a shared virtual machine varies by up to 2x between minutes; with
--instructions it also counts the instructions of (b)'s first simulated second under
valgrind's callgrind, which gives the same count on every run of the same code.
"""

import argparse
import cProfile
import io
import os
import pstats
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from biped_drake import implicit_damping
from biped_drake.config import load_scenario
from biped_drake.diagram import build_diagram, connect_joint_moments, initial_state, make_plant
from biped_drake.passive import PassiveJointMoments, PassiveParams


def passive_only(scenario):
    builder = DiagramBuilder()
    params = PassiveParams.from_config(scenario.passive)
    damping = implicit_damping.worst_explicit_damping(params) if scenario.numerics.implicit_damping else {}
    plant, _, params = make_plant(scenario, builder, damping)
    passive = builder.AddSystem(PassiveJointMoments(plant, params))
    builder.Connect(plant.get_state_output_port(), passive.GetInputPort("state"))
    connect_joint_moments(builder, plant, [passive.GetOutputPort("generalized_force")], damping)
    return builder.Build(), plant, initial_state(plant, scenario)[0]


def full(scenario):
    w = build_diagram(scenario)
    return w.diagram, w.plant, w.initial_state


def realtime_factor(make, scenario, duration, profile=None):
    diagram, plant, x0 = make(scenario)
    simulator = Simulator(diagram)
    root = simulator.get_mutable_context()
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(root), x0)
    simulator.Initialize()
    start = time.perf_counter()
    if profile:
        profile.enable()
    simulator.AdvanceTo(duration)
    if profile:
        profile.disable()
    return duration / (time.perf_counter() - start)


def walk_peak_memory(duration):
    """Peak resident memory (MB) of a process that runs one default walk of `duration` s."""
    code = ("from biped_drake.config import load_scenario; from biped_drake.run import simulate; "
            f"s = load_scenario(); s.duration = {duration!r}; simulate(s)")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)
    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # Linux reports kB


def sweep_speedup(duration):
    """Wall time of a sweep of one level per core, serial against a process pool."""
    import os
    from concurrent.futures import ProcessPoolExecutor

    from biped_drake import sweep

    workers = os.cpu_count() or 1
    levels = [150.0 + 10.0 * i for i in range(workers)]
    scenario = load_scenario()
    scenario.duration = duration
    walls = {}
    for n in (1, workers):
        start = time.perf_counter()
        with ProcessPoolExecutor(n) as pool:
            sweep.sweep(scenario, pool, levels=levels)
        walls[n] = time.perf_counter() - start
    return (f"sweep of {workers} levels x {duration:g} s: serial {walls[1]:.1f} s, pool of {workers} "
            f"{walls[workers]:.1f} s, speed-up {walls[1] / walls[workers]:.2f}x")


# Where the instructions of a step go: (label, a Drake function whose inclusive count it is).
# The two inputs include the Python systems behind them and the Drake calls they make.
INSTRUCTION_SHARES = [
    ("contact solver (SAP)", "SapSolver<double>::SolveWithGuess("),
    ("contact solver (TAMSI)", "TamsiSolver<double>::SolveWithGuess("),
    ("HAT controller, through the applied spatial force input", "AddAppliedExternalSpatialForces("),
    ("schedule, actuator and passive moments, through the Adder", "AddAppliedExternalGeneralizedForces("),
    ("loggers, with the outputs they are first to evaluate", "VectorLogSink<double>::WriteToLog("),
]


def advance(duration):
    """Runs (b) for `duration` s: the target that --instructions counts."""
    diagram, plant, x0 = full(load_scenario())
    simulator = Simulator(diagram)
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()), x0)
    simulator.Initialize()
    simulator.AdvanceTo(duration)


def instructions_per_second(duration):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        command = ["valgrind", "--tool=callgrind", "--collect-atstart=no", "--toggle-collect=*Simulator*AdvanceTo*",
                   f"--callgrind-out-file={out}", sys.executable, __file__, "--advance", str(duration)]
        env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
        run = subprocess.run(command, capture_output=True, text=True, check=True, env=env)
        total = int(re.search(r"Collected : (\d+)", run.stderr).group(1))
        annotated = subprocess.run(["callgrind_annotate", "--inclusive=yes", str(out)], capture_output=True,
                                   text=True, check=True).stdout
    step = load_scenario().plant.time_step
    lines = [f"(b) under callgrind, the first {duration:g} s in steps of {1e3 * step:g} ms: "
             f"{total / duration / 1e6:.0f} M instructions per simulated s, "
             f"{total * step / duration / 1e3:.0f} k per step"]
    for label, function in INSTRUCTION_SHARES:
        match = re.search(r"^\s*([\d,]+) .*" + re.escape(function), annotated, re.MULTILINE)
        if match:
            lines.append(f"  {100 * int(match.group(1).replace(',', '')) / total:5.1f} %  {label}")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--sweep-duration", type=float, default=40.0, help="s per level (the sweep's default)")
    parser.add_argument("--memory-duration", type=float, default=100.0, help="s of the walk whose memory is measured")
    parser.add_argument("--instructions", action="store_true", help="also count instructions under valgrind")
    parser.add_argument("--advance", type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.advance:
        advance(args.advance)
        return
    base = load_scenario()
    hydro = load_scenario()
    hydro.plant.contact_model = "hydroelastic_with_fallback"
    cases = [("(a) plant + passive joints", passive_only, base), ("(b) full diagram, point contact", full, base),
             ("(c) full diagram, hydroelastic", full, hydro)]
    for label, make, scenario in cases:
        rates = [realtime_factor(make, scenario, args.duration) for _ in range(args.repeats)]
        print(f"{label}: {statistics.median(rates):.2f}x real time (runs: {', '.join(f'{r:.2f}' for r in rates)})")
    # Before the sweep: the peak is taken over every child process so far.
    print(f"peak memory of a {args.memory_duration:g} s walk (log included): "
          f"{walk_peak_memory(args.memory_duration):.0f} MB")
    print(sweep_speedup(args.sweep_duration))
    profile = cProfile.Profile()
    realtime_factor(full, base, min(args.duration, 3.0), profile)
    text = io.StringIO()
    pstats.Stats(profile, stream=text).sort_stats("tottime").print_stats(12)
    print("\nWhere the time goes in (b), by own time:")
    print("\n".join(text.getvalue().splitlines()[6:22]))
    if args.instructions:
        print()
        print(instructions_per_second(1.0))


if __name__ == "__main__":
    main()
