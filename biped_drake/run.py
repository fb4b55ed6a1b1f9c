"""Running a scenario: simulate with fall detection, collect the log and the metrics.

`simulate` returns a RunResult: the log (t, q, v, their names, and every LeafSystem's
output, diagram.LOGGED_OUTPUTS), the metrics (simulated_s, wall_s, cpu_s, realtime_factor, fell,
fall_time_s, pushes, actuators_capped, gait) and, if recorded, the Meshcat replay. `outputs.write_walk` writes
them. A fault that is not a fall (a controller that raises or outputs NaN) is a
SimulationError naming it.
"""

import dataclasses
import time

import numpy as np
from pydrake.geometry import Meshcat, MeshcatParams
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from biped_drake import gait_metrics
from biped_drake.diagram import build_diagram
from biped_drake.config import Push, Scenario
from biped_drake.contact import ground_axes
from biped_drake.disturbances.push import draw_push_arrows, push_arrows
from biped_drake.replay import follow_walker


class SimulationError(Exception):
    """A simulation that stopped on a fault, not a fall; the message says what and when."""


def _failure(error, root_context):
    lines = str(error).strip().splitlines()
    return (f"the simulation stopped at t = {root_context.get_time():.3f} s: {type(error).__name__}"
            + (f": {lines[0]}" if lines else ""))


def push_record(w, scenario, root_context, fell):
    """Per `!Push` of `scenario`: its body, start time (s, None if it never started) and
    whether it was applied: started, and acted for its whole duration or until a fall."""
    pushes = [d for d in scenario.disturbances if isinstance(d, Push)]
    if not pushes:
        return []
    starts = w.push.start_times(w.push.GetMyContextFromRoot(root_context))
    end = root_context.get_time()
    return [{"body": p.body, "start_time_s": float(t) if np.isfinite(t) else None,
             "applied": bool(t < end and (fell or end >= t + p.duration - 1e-9))}
            for p, t in zip(pushes, starts)]


def capped_fractions(log, names):
    """{actuator: the fraction of the log's samples at which it was at its cap}, for the
    actuators that reached one (actuation.strength, actuation.max_moment); {} when none did."""
    if "actuator_capped" not in log:
        return {}
    fractions = np.asarray(log["actuator_capped"]).mean(axis=0)
    return {name: float(f) for name, f in zip(names, fractions) if f > 0}


def actuator_peaks(log, caps, names):
    """{actuator: the largest moment (N·m) it gave}: the logged activation (what was asked)
    cut to each actuator's cap (`caps`, 2n, inf: uncapped); None without a logged activation
    (a lean log, `log.outputs`)."""
    if "activation" not in log or not len(log["activation"]):
        return None
    given = np.minimum(np.asarray(log["activation"]), caps).max(axis=0)
    return {name: float(peak) for name, peak in zip(names, given)}


def joint_moment_peaks(log, joints):
    """{joint: [largest flexing, largest extending] moment (N·m, both >= 0)} that the
    actuators of each of `joints` gave: the logged actuator_moment, which holds the
    stiffness and damping terms K(θ_ref - θ) - Bω beside the activation; what the
    published peak joint moments (actuation.strength) compare with. None without it
    (a lean log)."""
    if "actuator_moment" not in log or not len(log["actuator_moment"]):
        return None
    names = list(log["velocity_names"])
    moments = np.asarray(log["actuator_moment"])[:, [names.index(f"{j}_w") for j in joints]]
    return {j: [float(max(m.max(), 0.0)), float(max(-m.min(), 0.0))] for j, m in zip(joints, moments.T)}


@dataclasses.dataclass
class RunResult:
    log: dict  # name -> array, as saved in log.npz
    metrics: dict
    scenario: Scenario
    replay_html: str = None


def fall_monitor(w, scenario, fall):
    """A Simulator monitor that ends the run of WalkingDiagram `w` when the body falls by
    `scenario.fall`'s rule, recording when and why in the dict `fall`; for any loop that
    drives the diagram's Simulator itself (the Gym env does)."""
    plant = w.plant
    pelvis, hat = plant.GetBodyByName("pelvis"), plant.GetBodyByName("hat")
    up = ground_axes(scenario.ground)[:, 2]  # heights above the ground plane
    start = pelvis.floating_positions_start() + 4  # after the quaternion
    min_height = scenario.fall.pelvis_height_fraction * (up @ w.initial_state[start:start + 3])
    cos_max_tilt = np.cos(np.radians(scenario.fall.max_hat_tilt))

    def monitor(root_context):
        context = plant.GetMyContextFromRoot(root_context)
        low = up @ pelvis.EvalPoseInWorld(context).translation() < min_height
        # HAT tilt: the angle between its z axis and the world's.
        tilted = hat.EvalPoseInWorld(context).rotation().matrix()[2, 2] < cos_max_tilt
        if low or tilted:
            fall["time"] = root_context.get_time()
            fall["reason"] = "pelvis below {:.0%} of its start".format(
                scenario.fall.pelvis_height_fraction) if low else f"HAT tilted over {scenario.fall.max_hat_tilt} deg"
            return EventStatus.ReachedTermination(w.diagram, fall["reason"])
        return EventStatus.Succeeded()

    return monitor


def simulate(scenario: Scenario, controller=None, replay=False, progress=False, meshcat=None,
             skip_cycles=2) -> RunResult:
    """Runs `scenario` for its duration or until the body falls.

    replay: record a Meshcat replay (RunResult.replay_html). meshcat: a Meshcat of your
    own to watch live in a browser while it records (implies replay). skip_cycles: the
    first gait cycles left out of the gait metrics as transient."""
    live = meshcat is not None
    if meshcat is None and replay:
        meshcat = Meshcat(MeshcatParams(host="localhost"))
    try:
        w = build_diagram(scenario, controller=controller, meshcat=meshcat)
    except RuntimeError as e:  # what Drake itself refuses
        lines = str(e).strip().splitlines()
        raise SimulationError(f"the diagram could not be built: {lines[0] if lines else type(e).__name__}") from None
    simulator = Simulator(w.diagram)
    root = simulator.get_mutable_context()
    fall = {}
    simulator.set_monitor(fall_monitor(w, scenario, fall))
    if meshcat is not None:
        # Drawing every frame live costs time; only a caller's own Meshcat is watched.
        meshcat.StartRecording(frames_per_second=scenario.log.replay_rate, set_visualizations_while_recording=live)
    start, cpu_start = time.perf_counter(), time.process_time()
    try:
        w.set_initial_state(root)  # evaluates a held controller's first output: its faults are the run's
        simulator.Initialize()
        _advance(simulator, scenario.duration, progress)
    except RuntimeError as e:
        # A body that blows up (a violent fall the step cannot resolve) has fallen.
        if "failed to converge" not in str(e):
            raise SimulationError(_failure(e, root)) from None
        fall.update(time=float(root.get_time()), reason="the discrete contact solver diverged")
    except KeyboardInterrupt:
        raise
    except BaseException as e:  # a controller's calc that raises or exits (GeneratorExit too), a NaN moment, ...
        raise SimulationError(_failure(e, root)) from None
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    log = collect_log(w, root)
    html = None
    if meshcat is not None:
        pushes = [d for d in scenario.disturbances if isinstance(d, Push)]
        if pushes:
            draw_push_arrows(meshcat, push_arrows(log, pushes, frame_rate=scenario.log.replay_rate),
                             path="/drake/disturbances/push")  # under /drake: it moves with the world
        meshcat.StopRecording()
        # One live publish of the last pose, so the saved page opens on the body rather
        # than on an empty floor (the log is already copied out).
        w.diagram.ForcedPublish(root)
        follow_walker(meshcat, log)
        meshcat.PublishRecording()
        html = meshcat.StaticHtml()

    simulated = float(root.get_time())
    mass, gravity = w.walker.mass, w.walker.gravity  # with any payload; the plant's gravity
    weight = mass * gravity
    gait = gait_metrics.analyze(log, weight, skip_cycles=skip_cycles)
    angles = gait_metrics.cycle_angles(log, gait["cycles"])
    gait["summary"]["rms_to_normal_deg"] = gait_metrics.rms_to_normal(angles)
    metrics = {
        "simulated_s": simulated,
        "wall_s": wall,
        "cpu_s": cpu,  # CPU time of the same span, which a busy machine does not inflate
        "realtime_factor": simulated / wall if wall > 0 else float("inf"),
        "fell": bool(fall),
        "fall_time_s": fall.get("time"),
        "fall_reason": fall.get("reason"),
        "samples": int(len(log["t"])),
        "total_mass_kg": mass,
        "gravity_m_per_s2": gravity,
        "pushes": push_record(w, scenario, root, bool(fall)),
        "actuators_capped": capped_fractions(log, w.walker.ActivationView.get_fields()),
        "actuator_peak_N_m": actuator_peaks(log, w.walker.actuator.caps, w.walker.ActivationView.get_fields()),
        "joint_moment_peak_N_m": joint_moment_peaks(log, w.walker.joints),
        "gait": gait,
    }
    return RunResult(log, metrics, scenario, html)


def _advance(simulator, duration, progress):
    if not progress:
        simulator.AdvanceTo(duration)
        return
    from tqdm import tqdm

    step = 0.1
    bar_format = "{l_bar}{bar}| {n:.1f}/{total:.1f} s [{elapsed}<{remaining}]"
    with tqdm(total=round(duration, 3), unit="sim s", bar_format=bar_format) as bar:
        t = 0.0
        while t < duration - 1e-12:
            t = min(t + step, duration)
            status = simulator.AdvanceTo(t)
            bar.update(simulator.get_context().get_time() - bar.n)
            if status.reason() == status.reason().kReachedTerminationCondition:
                break


def collect_log(w, root_context):
    """Every logged signal, sampled at the scenario's log rate, as arrays."""
    plant = w.plant
    state = w.state_logger.FindLog(root_context)
    t = np.array(state.sample_times())
    x = np.array(state.data().T)
    nq = plant.num_positions()
    log = {
        "t": t,
        "q": x[:, :nq],
        "v": x[:, nq:],
        "position_names": np.array(plant.GetPositionNames(add_model_instance_prefix=False)),
        "velocity_names": np.array(plant.GetVelocityNames(add_model_instance_prefix=False)),
        "actuated_joints": np.array(w.actuator.joint_names),
    }
    for name, logger in w.loggers.items():
        log[name] = np.array(logger.FindLog(root_context).data().T)
    forces = log.pop("foot_forces")
    log["right_foot_force"], log["left_foot_force"] = forces[:, :3], forces[:, 3:]
    log["ground_normal"] = w.ground_normal  # what heights above the ground are measured along
    log["schedule_period"] = np.array(w.walker.scenario.actuation.period)  # s: the cadence the checks expect
    log["schedule_played"] = np.array(float(w.plays_schedule))  # 0: a controller's own clock, held to its steadiness
    return log
