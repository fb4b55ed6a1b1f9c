"""Running a scenario: simulate with fall detection, collect the log, write the outputs.

`walk(scenario, out_dir)` writes, each file atomically (a temporary file renamed into
place, so an interrupted run leaves no half-written file):
  log.npz       t, q, v, their names, and every LeafSystem's output (diagram.LOGGED_OUTPUTS);
  metrics.json  simulated_s, wall_s, cpu_s, realtime_factor, fell, fall_time_s, ...;
  config.yaml   the complete resolved scenario (rerunning it reproduces the log);
  replay.html   the Meshcat recording, self-contained (unless replay=False);
  joint_angles.png, hat_control.png   the paper's Figures 3 and 5.
"""

import contextlib
import dataclasses
import io
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
from pydrake.geometry import Meshcat, MeshcatParams
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from biped_drake import analysis, figures
from biped_drake.config import Scenario, dump_scenario
from biped_drake.diagram import build_diagram


@dataclasses.dataclass
class RunResult:
    log: dict  # name -> array, as saved in log.npz
    metrics: dict
    scenario: Scenario
    replay_html: str = None


def _fall_monitor(w, scenario, fall):
    """A Simulator monitor that ends the run when the body falls, recording when."""
    plant = w.plant
    pelvis, hat = plant.GetBodyByName("pelvis"), plant.GetBodyByName("hat")
    z0 = w.initial_state[plant.GetBodyByName("pelvis").floating_positions_start() + 6]
    min_height = scenario.fall.pelvis_height_fraction * z0
    cos_max_tilt = np.cos(np.radians(scenario.fall.max_hat_tilt))

    def monitor(root_context):
        context = plant.GetMyContextFromRoot(root_context)
        low = pelvis.EvalPoseInWorld(context).translation()[2] < min_height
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
    w = build_diagram(scenario, controller=controller, meshcat=meshcat)
    simulator = Simulator(w.diagram)
    root = simulator.get_mutable_context()
    w.plant.SetPositionsAndVelocities(w.plant.GetMyMutableContextFromRoot(root), w.initial_state)
    fall = {}
    simulator.set_monitor(_fall_monitor(w, scenario, fall))
    if meshcat is not None:
        # Drawing every frame live costs time; only a caller's own Meshcat is watched.
        meshcat.StartRecording(frames_per_second=scenario.log.replay_rate, set_visualizations_while_recording=live)
    simulator.Initialize()
    start, cpu_start = time.perf_counter(), time.process_time()
    try:
        _advance(simulator, scenario.duration, progress)
    except RuntimeError as e:
        # A body that blows up (a violent fall the step cannot resolve) has fallen.
        if "failed to converge" not in str(e):
            raise
        fall.update(time=float(root.get_time()), reason="the discrete contact solver diverged")
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    log = collect_log(w, root)
    html = None
    if meshcat is not None:
        meshcat.StopRecording()
        # One live publish of the last pose, so the saved page opens on the body rather
        # than on an empty floor (the log is already copied out).
        w.diagram.ForcedPublish(root)
        _view_from_the_side(meshcat, log)
        meshcat.PublishRecording()
        html = meshcat.StaticHtml()

    simulated = float(root.get_time())
    weight = w.plant.CalcTotalMass(w.plant.CreateDefaultContext()) * 9.81
    gait_metrics = analysis.analyze(log, weight, skip_cycles=skip_cycles)
    angles = figures.cycle_angles(log, gait_metrics["cycles"])
    gait_metrics["summary"]["rms_to_normal_deg"] = figures.rms_to_normal(angles)
    metrics = {
        "simulated_s": simulated,
        "wall_s": wall,
        "cpu_s": cpu,  # CPU time of the same span, which a busy machine does not inflate
        "realtime_factor": simulated / wall if wall > 0 else float("inf"),
        "fell": bool(fall),
        "fall_time_s": fall.get("time"),
        "fall_reason": fall.get("reason"),
        "samples": int(len(log["t"])),
        "gait": gait_metrics,
    }
    return RunResult(log, metrics, scenario, html)


def _view_from_the_side(meshcat, log):
    """Points the replay's camera at the body's last position, from its right side."""
    x = float(log["q"][-1, list(log["position_names"]).index("pelvis_x")])
    meshcat.SetCameraPose(camera_in_world=[x + 1.0, -4.0, 1.4], target_in_world=[x, 0.0, 0.8])


def _advance(simulator, duration, progress):
    if not progress:
        simulator.AdvanceTo(duration)
        return
    from tqdm import tqdm

    step = 0.1
    with tqdm(total=round(duration, 3), unit="sim s", bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} s [{elapsed}<{remaining}]") as bar:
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
    return log


@contextlib.contextmanager
def _atomic(path: Path, mode="w"):
    """Opens a temporary file beside `path` and renames it onto `path` on success."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as f:
            yield f
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def atomic_write(path: Path, text: str):
    with _atomic(Path(path)) as f:
        f.write(text)


def write_outputs(result: RunResult, out_dir: Path):
    """Writes log.npz, metrics.json, config.yaml and replay.html (if recorded)."""
    out_dir = Path(out_dir)
    metrics_text = json.dumps(result.metrics, indent=2)  # fails before anything is written
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **result.log)
    with _atomic(out_dir / "log.npz", "wb") as f:
        f.write(buffer.getvalue())
    atomic_write(out_dir / "metrics.json", metrics_text)
    atomic_write(out_dir / "config.yaml", dump_scenario(result.scenario))
    if result.replay_html is not None:
        atomic_write(out_dir / "replay.html", result.replay_html)
    cycles = result.metrics["gait"]["cycles"]
    angles = figures.cycle_angles(result.log, cycles)
    for name, draw in (("joint_angles.png", lambda p: figures.joint_angles_figure(angles, p)),
                       ("hat_control.png", lambda p: figures.hat_control_figure(result.log, cycles, p))):
        with _atomic(out_dir / name, "wb") as f:
            draw(f)


def write_sweep_outputs(results, summary, out_dir: Path, parameter_label):
    """sweep.csv, sweep.json, Figures 6 and 7 and, if recorded, per-level replays.
    Returns the summary as written."""
    from biped_drake import sweep

    out_dir = Path(out_dir)
    rows = [row for r in results for row in r.get("rows", [])]
    json_text = json.dumps(summary, indent=2)
    atomic_write(out_dir / "sweep.csv", sweep.sweep_csv(results))
    atomic_write(out_dir / "sweep.json", json_text)
    for name, draw in (("stride_vs_hip_extensor.png", figures.stride_figure),
                       ("step_vs_hip_extensor.png", figures.step_figure)):
        with _atomic(out_dir / name, "wb") as f:
            draw(summary, rows, f, parameter_label)
    for r in results:
        if r.get("replay_html"):
            level_dir = out_dir / f"level_{r['level']:g}"
            level_dir.mkdir(exist_ok=True)
            atomic_write(level_dir / "replay.html", r["replay_html"])
    return summary
