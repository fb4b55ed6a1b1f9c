"""The plant's floor: how fast the walk's MultibodyPlant steps with no Python in the loop.

    python scripts/plant_floor.py [--duration 5] [--repeats 3] [--segment S]

The default walk (point contact, its 5 ms step) is logged for `--duration` s. The
generalized forces that its Python systems gave the plant at each step (the actuators', the
passive moments', and the HAT's wrench as Jᵀ·F at the point it acts on) are then replayed
open loop by a TrajectorySource into the same plant, its implicit damping's compensation a
MatrixGain as in the walk: every system left is Drake's own C++, and each step is the walk's
plant step (the contact solve, the articulated body algorithm, geometry). Its time per step
by CPU time, beside the walk's (logging on and off) and MuJoCo's humanoid's at the same
step (benchmark.py's anchor; skipped if mujoco is not installed), says what everything
but the plant costs and bounds the same-step ratio that taking it out of Python could reach.
How closely the replay follows the walk (its pelvis's largest distance from the log's) is
printed beside it: a replay that fell would step a different contact problem. The same replay
with as many empty Python LeafSystems as the walk makes Python callbacks at every step (each
reads the state and adds zeros to the forces) says what Python's systems cost before they
compute anything: the floor of any walk whose systems are Python.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from biped_drake import implicit_damping
from biped_drake.config import load_scenario
from biped_drake.diagram import build_diagram, connect_joint_moments, make_plant
from biped_drake.passive import PassiveParams

sys.path.insert(0, str(Path(__file__).parent))
from benchmark import mujoco_humanoid  # noqa: E402


def timed_walk(scenario, log):
    """(CPU s per plant step, the WalkingDiagram, its context) of the walk's diagram
    (`build_diagram`'s, as `biped-drake walk` builds it, with no fall monitor), logging on
    or off."""
    walk = build_diagram(scenario, log=log)
    simulator = Simulator(walk.diagram)
    context = simulator.get_mutable_context()
    walk.plant.SetPositionsAndVelocities(walk.plant.GetMyMutableContextFromRoot(context), walk.initial_state)
    simulator.Initialize()
    began = time.process_time()
    simulator.AdvanceTo(scenario.duration)
    return (time.process_time() - began) / round(scenario.duration / walk.plant.time_step()), walk, context


def logged_forces(walk, context, scenario):
    """(times, [q; v] per sample, the generalized forces (nv) the Python systems gave the
    plant per sample, the plant's joint damping) of a logged walk."""
    state = walk.state_logger.FindLog(context)
    logs = {name: logger.FindLog(context).data().T for name, logger in walk.loggers.items()}
    times, x = state.sample_times(), state.data().T
    forces = logs["actuator_moment"] + logs["passive_moment"] + hat_generalized_forces(walk, x, logs["hat_wrench"])
    damping = implicit_damping.plant_damping(scenario.numerics, PassiveParams.from_config(scenario.passive),
                                             walk.walker.actuator, walk.walker.table.levels)
    return times, x, forces, damping


def hat_generalized_forces(walk, x, wrenches):
    """Jᵀ·F per sample: the HAT controller's wrench [moment; force] (world) at the whole-body
    centre of mass, as a point of the HAT, in generalized forces."""
    plant = walk.plant
    context = plant.CreateDefaultContext()
    hat = plant.GetBodyByName("hat")
    tau = np.zeros((len(x), plant.num_velocities()))
    for i, (state, wrench) in enumerate(zip(x, wrenches)):
        plant.SetPositionsAndVelocities(context, state)
        X_WH = hat.EvalPoseInWorld(context)
        p_HCm = X_WH.inverse() @ plant.CalcCenterOfMassPositionInWorld(context)
        J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, hat.body_frame(), p_HCm,
                                              plant.world_frame(), plant.world_frame())
        tau[i] = J.T @ wrench
    return tau


# The Python callbacks the walk makes at every step: the actuator's and the passive moments'
# forces, the HAT controller's force and its logged wrench, the foot forces (logged at every
# step) and the gait-phase estimator's update (at the log's rate, every step). The
# schedule's activation is discrete state, read in C++.
WALK_PYTHON_CALLBACKS = 6


class EmptyPythonSystem(LeafSystem):
    """A Python system that reads the plant's state and gives zero generalized forces."""

    def __init__(self, plant):
        super().__init__()
        self._state = self.DeclareVectorInputPort("state", plant.num_positions() + plant.num_velocities())
        self.DeclareVectorOutputPort("generalized_force", plant.num_velocities(), self._calc,
                                     prerequisites_of_calc={self._state.ticket()})

    def _calc(self, context, output):
        self._state.Eval(context)
        output.SetZero()


def replay_diagram(scenario, times, forces, damping, empty=0):
    """The plant and the forces' TrajectorySource, with `empty` EmptyPythonSystems adding
    their zeros to the forces."""
    builder = DiagramBuilder()
    plant, _, _ = make_plant(scenario, builder, damping)
    source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(times, forces.T)))
    sources = [source.get_output_port()]
    for _ in range(empty):
        system = builder.AddSystem(EmptyPythonSystem(plant))
        builder.Connect(plant.get_state_output_port(), system.get_input_port())
        sources.append(system.get_output_port())
    connect_joint_moments(builder, plant, sources, damping)
    return builder.Build(), plant


def replay(scenario, times, x, forces, damping, segment, empty=0):
    """(CPU s per plant step, the pelvis's largest distance (m) from the log's) of the replay,
    in segments of `segment` samples each started from the walk's state (replayed open
    loop, a walk's rounding errors grow about tenfold every 0.1 s), with `empty`
    EmptyPythonSystems."""
    diagram, plant = replay_diagram(scenario, times, forces, damping, empty)
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    first = plant.GetBodyByName("pelvis").floating_positions_start() + 4  # after its quaternion
    pelvis = slice(first, first + 3)
    cpu, gap = 0.0, 0.0
    for start in range(0, len(times) - 1, segment):
        end = min(start + segment, len(times) - 1)
        context.SetTime(times[start])
        plant.SetPositionsAndVelocities(plant_context, x[start])
        simulator.Initialize()
        began = time.process_time()
        simulator.AdvanceTo(times[end])
        cpu += time.process_time() - began
        gap = max(gap, float(np.linalg.norm(plant.GetPositions(plant_context)[pelvis] - x[end, pelvis])))
    return cpu / (len(times) - 1), gap


def check(args, step):
    """A one-line message naming the first bad argument (`step`: the plant's, s), or None."""
    if not args.duration >= step:
        return f"--duration must be at least the plant's step, {step:g} s, got {args.duration:g}"
    if args.repeats < 1:
        return f"--repeats must be >= 1, got {args.repeats}"
    if args.segment is not None and not step <= args.segment <= args.duration:
        return f"--segment must be between the plant's step, {step:g} s, and --duration, got {args.segment:g}"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--duration", type=float, default=5.0, help="s of the walk replayed")
    parser.add_argument("--repeats", type=int, default=3, help="rounds, in the order ABCD or DCBA")
    parser.add_argument("--segment", type=float, help="s replayed from each of the walk's states (0.5 at most)")
    args = parser.parse_args()
    scenario = load_scenario()
    step = scenario.plant.time_step
    error = check(args, step)
    if error:
        print(f"plant_floor.py: error: {error}", file=sys.stderr)
        return 2
    try:
        import gymnasium  # noqa: F401
        import mujoco  # noqa: F401
        anchor = True
    except ImportError:
        anchor = False  # the walk against its plant alone still says what the rest costs
    scenario.duration = step * round(args.duration / step)
    segment = round(min(args.segment or 0.5, scenario.duration) / step)
    times, x, forces, damping = logged_forces(*timed_walk(scenario, log=True)[1:], scenario)
    runs = {"walk": [], "walk, logging off": [], "plant": [], "plant, empty Python": [], "mujoco": []}
    gaps, contacts = [], []
    for i in range(args.repeats):
        # DCBA then ABCD: a drift of the machine's speed within a round cancels.
        for which in tuple(runs)[::1 if i % 2 else -1]:
            if which.startswith("walk"):
                runs[which].append(timed_walk(scenario, log=which == "walk")[0])
            elif which.startswith("plant"):
                empty = WALK_PYTHON_CALLBACKS if which == "plant, empty Python" else 0
                per_step, gap = replay(scenario, times, x, forces, damping, segment, empty)
                runs[which].append(per_step)
                gaps.append(gap)
            elif anchor:
                _, cpu_rate, ncon, _ = mujoco_humanoid(scenario.duration, step)
                runs[which].append(step / cpu_rate)
                contacts.append(ncon)
    median = {name: 1e6 * statistics.median(r) for name, r in runs.items() if r}
    print(f"µs a step by CPU time, {1e3 * step:g} ms steps, the default walk's first {scenario.duration:g} s, "
          f"median of {args.repeats} rounds:")
    print(f"  the walk's diagram (build_diagram's, no fall monitor), logging on: {median['walk']:.0f}; "
          f"off: {median['walk, logging off']:.0f}")
    print(f"  its plant alone, its Python systems' forces replayed: {median['plant']:.0f} "
          f"(the pelvis within {1e3 * max(gaps):.2g} mm of the walk's)")
    print(f"  the same with {WALK_PYTHON_CALLBACKS} empty Python systems (the walk's callbacks a step) added: "
          f"{median['plant, empty Python']:.0f}, {median['plant, empty Python'] - median['plant']:.1f} more "
          f"(each {(median['plant, empty Python'] - median['plant']) / WALK_PYTHON_CALLBACKS:.1f})")
    print(f"  everything but the plant (the Python systems, the loggers, the diagram's own dispatch): "
          f"{100 * (1 - median['plant'] / median['walk']):.0f} % of the walk's step; with logging off "
          f"{100 * (1 - median['plant'] / median['walk, logging off']):.0f} %")
    if not anchor:
        print("  MuJoCo: not installed (pip install -e .[benchmark])")
        return 0
    print(f"  MuJoCo's humanoid held toward its start pose, mj_step from Python: {median['mujoco']:.0f} "
          f"({statistics.mean(contacts):.1f} contacts a step)")
    for name in ("walk", "plant", "plant, empty Python"):
        ratios = [m / w for m, w in zip(runs["mujoco"], runs[name])]
        print(f"same-step ratio, MuJoCo / the {name}: {statistics.median(ratios):.2f} "
              f"(rounds: {', '.join(f'{r:.2f}' for r in ratios)}; the goal 0.5)")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("plant_floor.py: interrupted", file=sys.stderr)
        sys.exit(130)
