import copy
import dataclasses
import subprocess
import sys
import typing

import numpy as np
import pytest
from pydrake.geometry import Meshcat, MeshcatParams
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from biped_drake import disturbances, model, run
from biped_drake.config import Ground, Payload, Push, Scenario, dump_scenario, load_scenario_text
from biped_drake.contact import ground_pose
from biped_drake.disturbances import push as dist
from biped_drake.diagram import build_diagram, initial_state, make_plant

BODY_MASS = 75.0  # kg: anthropometry.BODY_MASS_KG, Winter's adult


def with_disturbances(scenario, *items, **changes):
    return dataclasses.replace(scenario, disturbances=list(items), **changes)


# ---------------------------------------------------------------- pushes: pure functions


def test_push_window_is_exactly_its_duration():
    starts, durations = np.array([0.5]), np.array([0.1])
    h = 0.0025
    steps = [k * h for k in range(400)]  # the plant's step times, with their rounding
    acting = [t for t in steps if dist.push_active(t, starts, durations)[0]]
    assert len(acting) == 40  # 0.1 s / 2.5 ms
    assert acting[0] == pytest.approx(0.5) and acting[-1] == pytest.approx(0.5975)


def test_overlapping_pushes_add():
    table = dist.PushTable.from_config([
        Push(force=[100.0, 0.0, 0.0], start_time=0.0, duration=1.0),
        Push(force=[0.0, -50.0, 20.0], start_time=0.5, duration=1.0),
    ])
    starts = table.start_times
    np.testing.assert_allclose(dist.push_force_at(0.2, starts, table), [100, 0, 0])
    np.testing.assert_allclose(dist.push_force_at(0.7, starts, table), [100, -50, 20])
    np.testing.assert_allclose(dist.push_force_at(1.2, starts, table), [0, -50, 20])
    np.testing.assert_allclose(dist.push_force_at(1.6, starts, table), [0, 0, 0])


@pytest.mark.parametrize(
    "count, phase, reached",
    [(1, 99.0, False), (2, 39.9, False), (2, 40.0, True), (3, 5.0, True)],  # the event is cycle 2 at 40 %
)
def test_gait_event_reached(count, phase, reached):
    table = dist.PushTable.from_config([Push(force=[1.0, 0, 0], cycle=2, percent=40.0, leg="left")])
    # The right leg's numbers are the opposite case: only the left leg's may count.
    other = (5, 99.0) if not reached else (0, 0.0)
    assert dist.gait_event_reached([other[0], count], [other[1], phase], table)[0] == reached


# ---------------------------------------------------------------- pushes: the system


def test_time_push_system_needs_no_gait_inputs(plant):
    system = dist.PushDisturbance(plant, [Push(body="hat", force=[0.0, 300.0, 0.0], start_time=0.5, duration=0.1)])
    context = system.CreateDefaultContext()
    assert system.GetInputPort("heel_strikes").size() == 2 and system.GetInputPort("phase").size() == 2
    assert system.GetOutputPort("push_force").size() == 3 and not system.needs_gait_phase
    for t, force in [(0.49, 0.0), (0.5, 300.0), (0.599, 300.0), (0.6, 0.0)]:
        context.SetTime(t)
        np.testing.assert_allclose(system.GetOutputPort("push_force").Eval(context), [0, force, 0])
        applied = system.GetOutputPort("spatial_forces").Eval(context)
        assert len(applied) == (force > 0)
    context.SetTime(0.55)
    (applied,) = system.GetOutputPort("spatial_forces").Eval(context)
    assert applied.body_index == plant.GetBodyByName("hat").index()
    np.testing.assert_allclose(applied.p_BoBq_B, 0)  # at the body's origin
    np.testing.assert_allclose(applied.F_Bq_W.get_coeffs(), [0, 0, 0, 0, 300, 0])


@pytest.mark.parametrize("leg", ["right", "left"])
def test_gait_event_triggers_once_and_latches_its_start(plant, leg):
    k = 0 if leg == "right" else 1
    push = Push(body="pelvis", force=[0.0, 0.0, -200.0], cycle=2, percent=40.0, leg=leg, duration=0.05)
    system = dist.PushDisturbance(plant, [push])
    h = plant.time_step()  # 1 ms: the latching event's period
    assert system.needs_gait_phase
    simulator = Simulator(system)
    context = simulator.get_mutable_context()

    def inputs(count, phase):
        counts, phases = np.array([7.0, 7.0]), np.array([90.0, 90.0])  # the other leg: long past its event
        counts[k], phases[k] = count, phase
        system.GetInputPort("heel_strikes").FixValue(context, counts)
        system.GetInputPort("phase").FixValue(context, phases)

    def force():
        return system.GetOutputPort("push_force").Eval(context)[2]

    def start():
        return context.get_discrete_state_vector()[0]

    inputs(2, 30.0)
    simulator.AdvanceTo(0.1)
    assert force() == 0 and np.isinf(start())
    inputs(2, 45.0)  # reached at the step at 0.1 s, which has read the outputs already
    assert force() == 0
    simulator.AdvanceTo(0.1 + h)
    assert start() == pytest.approx(0.1 + h) and force() == -200.0
    inputs(3, 10.0)  # the next cycle: the event is still past
    simulator.AdvanceTo(0.15)
    assert force() == -200.0
    simulator.AdvanceTo(0.1 + h + 0.05)
    assert force() == 0
    simulator.AdvanceTo(0.3)
    assert force() == 0 and start() == pytest.approx(0.1 + h)  # lasted 0.05 s and never triggers again


class ContactPhase(LeafSystem):
    """A stand-in gait phase estimator that, like a real one may, reads the contact
    results (direct feedthrough): right leg in cycle 1 at 50 %."""

    def __init__(self, plant):
        super().__init__()
        results = self.DeclareAbstractInputPort("contact_results", plant.get_contact_results_output_port().Allocate())
        for name, value in (("heel_strikes", [1.0, 0.0]), ("phase", [50.0, 0.0])):
            self.DeclareVectorOutputPort(name, 2, lambda context, output, value=value: output.SetFromVector(value),
                                         prerequisites_of_calc={results.ticket()})


def test_gait_push_from_contact_results_builds_without_algebraic_loop(scenario):
    s = with_disturbances(scenario, Push(body="pelvis", force=[0, 100.0, 0], cycle=1, percent=10.0, duration=0.05))
    builder = DiagramBuilder()
    plant, _, _ = make_plant(s, builder)
    phase = builder.AddSystem(ContactPhase(plant))
    builder.Connect(plant.get_contact_results_output_port(), phase.GetInputPort("contact_results"))
    ports = {name: phase.GetOutputPort(name) for name in ("heel_strikes", "phase")}
    push = disturbances.add_to_diagram(builder, plant, s.disturbances, ports=ports)["push"]
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.01)
    context = push.GetMyContextFromRoot(simulator.get_context())
    h = s.plant.time_step
    assert context.get_discrete_state_vector()[0] == pytest.approx(h)  # reached at 0 s, acts from the next step
    np.testing.assert_allclose(push.GetOutputPort("push_force").Eval(context), [0, 100, 0])


def test_gait_push_in_the_walk_starts_at_its_gait_event(scenario):
    """In the full diagram the GaitPhaseEstimator triggers the push: 30 % into the
    right leg's second counted cycle."""
    import dataclasses

    from biped_drake import run

    s = dataclasses.replace(with_disturbances(scenario, Push(force=[0.0, 80.0, 0.0], cycle=2, percent=30.0,
                                                             duration=0.2)), duration=4.5)
    log = run.simulate(s).log
    t, fy = log["t"], log["push_force"][:, 1]
    start = t[np.argmax(fy > 0)]
    strikes = t[1:][np.diff(log["right_foot_force"][:, 2] > 20.0) & (log["right_foot_force"][1:, 2] > 20.0)]
    assert fy.max() == pytest.approx(80.0) and np.ptp(t[fy > 0]) == pytest.approx(0.2 - 1 / 200.0, abs=0.006)
    # After the second right strike by about 30 % of a cycle.
    assert any(abs(start - (tk + 0.3 * 1.85)) < 0.15 for tk in strikes)


def air_com_velocity(scenario, *, duration):
    """The centre-of-mass velocity (m/s) after `duration` of free flight (joints unactuated)
    from the scenario's initial posture lifted 2 m, with its pushes wired by add_to_diagram."""
    builder = DiagramBuilder()
    plant, _, _ = make_plant(scenario, builder)
    disturbances.add_to_diagram(builder, plant, scenario.disturbances)
    diagram = builder.Build()
    x0, _ = initial_state(plant, scenario)
    x0[plant.GetBodyByName("pelvis").floating_positions_start() + 6] += 2.0  # no contact within 0.2 s
    simulator = Simulator(diagram)
    plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.SetPositionsAndVelocities(plant_context, x0)
    simulator.AdvanceTo(duration)
    return plant.CalcCenterOfMassTranslationalVelocityInWorld(plant_context), plant.CalcTotalMass(plant_context)


@pytest.mark.parametrize("payload_kg, time_step, rtol",
                         [(0.0, 0.0025, 0.05), (15.0, 0.0025, 0.05), (0.0, 0.0005, 0.01)])
def test_push_changes_com_velocity_by_impulse_over_mass(scenario, payload_kg, time_step, rtol):
    """In the air only gravity acts from outside besides the push, and it is the same with
    and without the push: the difference of the centre-of-mass velocities is the push's
    impulse over the total mass. (On the ground the push changes the contact and HAT
    forces themselves, so they would not cancel.) The discrete step conserves momentum to
    O(h) only, as the push swings the limbs: 3.6 % off at 2.5 ms, 0.8 % at 0.5 ms."""
    force = np.array([300.0, -200.0, 100.0])  # N
    base = [Payload(body="hat", mass=payload_kg, offset=[-0.15, 0.0, 0.3])] if payload_kg else []
    plant_config = copy.deepcopy(scenario.plant)
    plant_config.time_step = time_step
    still = with_disturbances(scenario, *base, plant=plant_config)
    pushed = with_disturbances(scenario, *base, Push(body="pelvis", force=list(force), start_time=0.05, duration=0.1),
                               plant=plant_config)
    v0, mass = air_com_velocity(still, duration=0.2)
    v1, _ = air_com_velocity(pushed, duration=0.2)
    assert mass == pytest.approx(BODY_MASS + payload_kg)
    expected = force * 0.1 / (BODY_MASS + payload_kg)  # impulse / mass, m/s
    print(f"payload {payload_kg} kg, h {time_step} s: dv {v1 - v0} m/s, impulse/mass {expected} m/s")
    np.testing.assert_allclose(v1 - v0, expected, rtol=rtol)


# ---------------------------------------------------------------- payloads


def test_payload_adds_its_mass_at_its_offset(scenario):
    payload = Payload(body="hat", mass=12.0, offset=[-0.2, 0.05, 0.3])
    builder = DiagramBuilder()
    plain, _, _ = make_plant(scenario, builder)
    builder = DiagramBuilder()
    loaded, _, _ = make_plant(with_disturbances(scenario, payload), builder)
    c0, c1 = plain.CreateDefaultContext(), loaded.CreateDefaultContext()
    assert loaded.num_positions() == plain.num_positions()  # a weld: no new coordinate
    assert loaded.CalcTotalMass(c1) == pytest.approx(BODY_MASS + 12.0)
    # By hand: the new centre of mass is (M c + m p) / (M + m), p the offset from the HAT's origin.
    p_W = plain.GetBodyByName("hat").EvalPoseInWorld(c0).multiply(np.array(payload.offset))
    c = plain.CalcCenterOfMassPositionInWorld(c0)
    np.testing.assert_allclose(loaded.CalcCenterOfMassPositionInWorld(c1), (BODY_MASS * c + 12.0 * p_W) / 87.0,
                               atol=1e-12)
    # The segment itself keeps its inertia.
    assert loaded.GetBodyByName("hat").default_mass() == plain.GetBodyByName("hat").default_mass()
    body = loaded.GetBodyByName("hat_payload_0")
    assert not loaded.GetCollisionGeometriesForBody(body)


# ---------------------------------------------------------------- ground


@pytest.mark.parametrize(
    "pitch, roll, normal",
    [
        (10.0, 0.0, [-np.sin(np.radians(10)), 0.0, np.cos(np.radians(10))]),  # rises along +x
        (0.0, 10.0, [0.0, np.sin(np.radians(10)), np.cos(np.radians(10))]),  # rises toward -y
        (-20.0, 0.0, [np.sin(np.radians(20)), 0.0, np.cos(np.radians(20))]),  # downhill
    ],
)
def test_ground_pose(pitch, roll, normal):
    R = ground_pose(Ground(pitch_deg=pitch, roll_deg=roll)).rotation().matrix()
    np.testing.assert_allclose(R[:, 2], normal, atol=1e-12)
    # A point one metre along the ground's x axis is tan(pitch) higher.
    assert R[2, 0] / R[0, 0] == pytest.approx(np.tan(np.radians(pitch)))


def test_sloped_ground_geometry_friction_and_initial_contact(scenario):
    ground = Ground(pitch_deg=8.0, roll_deg=-5.0, friction=0.5)
    s = dataclasses.replace(scenario, ground=ground)
    builder = DiagramBuilder()
    plant, scene_graph, _ = make_plant(s, builder)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    x0, _ = initial_state(plant, s)
    plant.SetPositionsAndVelocities(plant.GetMyMutableContextFromRoot(context), x0)
    inspector = scene_graph.model_inspector()
    (ground_id,) = plant.GetCollisionGeometriesForBody(plant.world_body())
    X_WG = ground_pose(ground)
    assert inspector.GetPoseInFrame(ground_id).IsNearlyEqualTo(X_WG, 1e-12)
    foot_id = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("right_foot"))[0]
    for geometry in (ground_id, foot_id):
        friction = inspector.GetProximityProperties(geometry).GetProperty("material", "coulomb_friction")
        assert friction.static_friction() == friction.dynamic_friction() == 0.5
    # The feet start on the plane: every contact's normal is the ground's, and the deepest
    # point is foot_penetration below the plane.
    query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context))
    pairs = [p for p in query.ComputePointPairPenetration() if ground_id in (p.id_A, p.id_B)]
    assert pairs
    n = X_WG.rotation().matrix()[:, 2]
    for pair in pairs:
        sign = 1.0 if pair.id_B == ground_id else -1.0  # nhat_BA_W points from B into A
        np.testing.assert_allclose(sign * pair.nhat_BA_W, n, atol=1e-9)
    assert max(p.depth for p in pairs) == pytest.approx(s.initial_state.foot_penetration, abs=1e-9)


def test_fall_rule_measures_height_above_the_slope(scenario):
    """3 m down a 10° slope the pelvis is 0.52 m lower, under 60 % of its start height
    (0.92 m), yet just as high above the ground: no fall."""
    s = dataclasses.replace(scenario, ground=Ground(pitch_deg=-10.0))
    w = build_diagram(s)
    root = w.diagram.CreateDefaultContext()
    context = w.plant.GetMyMutableContextFromRoot(root)
    x = w.initial_state.copy()
    start = w.plant.GetBodyByName("pelvis").floating_positions_start() + 4
    x[start:start + 3] += 3.0 * ground_pose(Ground(pitch_deg=-10.0)).rotation().matrix()[:, 0]
    assert x[start + 2] < 0.6 * w.initial_state[start + 2]
    w.plant.SetPositionsAndVelocities(context, x)
    fall = {}
    run.fall_monitor(w, s, fall)(root)
    assert not fall
    x[start + 2] -= 0.5  # now 0.5 m into the slope
    w.plant.SetPositionsAndVelocities(context, x)
    run.fall_monitor(w, s, fall)(root)
    assert "pelvis" in fall["reason"]


# ---------------------------------------------------------------- walking with each kind


@pytest.mark.parametrize(
    "changes",
    [
        {"disturbances": [Push(body="pelvis", force=[0.0, 150.0, 0.0], start_time=1.0, duration=0.1)]},
        {"disturbances": [Payload(body="hat", mass=10.0, offset=[-0.15, 0.0, 0.2])]},
        {"ground": Ground(pitch_deg=3.0, friction=0.7)},
    ],
    ids=["push", "payload", "ground"],
)
def test_walks_two_seconds(scenario, changes):
    result = run.simulate(dataclasses.replace(scenario, duration=2.0, **changes))
    log = result.log
    for key, value in log.items():
        if value.dtype.kind == "f":
            assert np.all(np.isfinite(value)), key
    print(changes, result.metrics["fell"], result.metrics["fall_reason"])
    assert result.metrics["simulated_s"] == pytest.approx(2.0) and not result.metrics["fell"]
    if any(isinstance(d, Push) for d in changes.get("disturbances", [])):
        acting = np.flatnonzero(log["push_force"][:, 1])
        assert len(acting) == 20 and log["t"][acting[0]] == pytest.approx(1.0)  # 0.1 s at 200 Hz
        np.testing.assert_allclose(log["push_force"][acting], [[0, 150, 0]] * 20)
    else:
        assert "push_force" not in log


def test_gait_metrics_measure_heights_above_the_slope(scenario):
    """5 s up a 4° slope the feet are 0.2 m above z = 0: measured along world z the walk
    would fly, measured along the logged ground normal it walks on its feet."""
    ground = Ground(pitch_deg=4.0)
    result = run.simulate(dataclasses.replace(scenario, ground=ground, duration=5.0))
    log, s = result.log, result.metrics["gait"]["summary"]
    normal = ground_pose(ground).rotation().matrix()[:, 2]
    np.testing.assert_allclose(log["ground_normal"], normal)
    low, _ = model.replay_points(log["q"], up=normal)
    assert np.min(np.minimum(low["right_foot"][:, 2], low["left_foot"][:, 2])[log["t"] > 4.0]) > 0.05
    assert not result.metrics["fell"]
    assert s["flight_fraction_after_3s"] == 0.0
    assert -0.005 < s["lowest_non_foot_point_m"] < 0.3


def test_disturbances_and_ground_round_trip_through_yaml(scenario):
    text = """
ground: {pitch_deg: -4, roll_deg: 2, friction: 0.6}
disturbances:
  - !Payload {body: pelvis, mass: 5, offset: [0, 0, 0.1]}
  - !Push {body: hat, force: [0, 120, 0], duration: 0.2, cycle: 3, percent: 25, leg: left}
"""
    s = load_scenario_text(text)
    assert [type(d) for d in s.disturbances] == [Payload, Push]
    assert s.disturbances[1].leg == "left" and s.ground == Ground(pitch_deg=-4.0, roll_deg=2.0, friction=0.6)
    again = load_scenario_text(dump_scenario(s))
    assert again.disturbances == s.disturbances and again.ground == s.ground


def test_the_ground_defaults_flat_keeping_contact_friction():
    assert Scenario().ground == Ground() == Ground(pitch_deg=0.0, roll_deg=0.0, friction=None)


def test_every_kind_is_registered_once_for_scenarios_and_trials():
    """The registry is the one list of kinds: the scenario's and a suite trial's
    `disturbances` take exactly its tags, and each kind checks its own items."""
    from biped_drake import evaluate

    for schema in (Scenario, evaluate.Trial):
        (union,) = typing.get_args(typing.get_type_hints(schema)["disturbances"])
        assert typing.get_args(union) == disturbances.KINDS
    for kind in disturbances.KINDS:
        assert dataclasses.is_dataclass(kind) and callable(kind.check)
        assert hasattr(kind, "add_to_plant") or hasattr(kind, "add_to_diagram")


# ---------------------------------------------------------------- bad input


BAD = {
    "unknown body": ("- !Push {body: head, force: [100, 0, 0], start_time: 1}", "unknown body 'head'"),
    "zero force": ("- !Push {body: pelvis, force: [0, 0, 0], start_time: 1}", "force is zero"),
    "negative payload": ("- !Payload {body: hat, mass: -5}", "mass must be > 0"),
    "a !Ground item": ("- !Ground {pitch_deg: 3}", "bad.yaml:2: disturbances[0]: !Ground is no longer a disturbance"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_disturbance_is_one_line_exit_2(tmp_path, case):
    item, needle = BAD[case]
    config = tmp_path / "bad.yaml"
    config.write_text(f"disturbances:\n  {item}\n")
    result = subprocess.run(
        [sys.executable, "-m", "biped_drake.cli", "walk", "--config", str(config), "--duration", "1",
         "--no-replay", "--quiet", "--out", str(tmp_path / "out")],
        capture_output=True, text=True, check=False,
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("biped-drake: error:") and needle in lines[0], result.stderr


# ---------------------------------------------------------------- replay


def synthetic_log():
    """1 s at 100 Hz, the pelvis at x = 0.5 t, a 200 N push along +y from 0.3 to 0.5 s."""
    t = np.arange(101) * 0.01
    q = np.zeros((len(t), 20))
    q[:, 0] = 1.0  # the pelvis quaternion's w
    q[:, 4], q[:, 6] = 0.5 * t, 0.9
    force = np.zeros((len(t), 3))
    force[(t >= 0.3 - 1e-9) & (t < 0.5 - 1e-9), 1] = 200.0
    return {"t": t, "q": q, "push_force": force}


PUSHES = [Push(body="hat", force=[-80.0, 0, 0], start_time=0.0, duration=0.01),
          Push(body="pelvis", force=[0, 200.0, 0], start_time=0.3, duration=0.2)]


def test_push_arrows_from_the_log():
    arrows = dist.push_arrows(synthetic_log(), PUSHES, frame_rate=10.0, scale=0.002)
    np.testing.assert_allclose(arrows.t, np.arange(11) * 0.1, atol=1e-12)
    assert list(arrows.push) == [-1, -1, -1, 1, 1, -1, -1, -1, -1, -1, -1]
    # At 0.3 s the pelvis origin is at (0.15, 0, 0.9); the arrow ends there, 0.4 m long along +y.
    np.testing.assert_allclose(arrows.start[3], [0.15, -0.4, 0.9], atol=1e-12)
    np.testing.assert_allclose(arrows.force[4], [0, 200, 0])
    no_push = dist.push_arrows({k: v for k, v in synthetic_log().items() if k != "push_force"}, [], frame_rate=10.0)
    assert np.all(no_push.push == -1)


class RecordingMeshcat:
    """Records the calls draw_push_arrows makes."""

    def __init__(self):
        self.objects, self.transforms, self.visible = {}, [], []

    def SetObject(self, path, shape, rgba):
        self.objects[path] = shape

    def SetTransform(self, path, X, time_in_recording=None):
        self.transforms.append((path, X, time_in_recording))

    def SetProperty(self, path, name, value, time_in_recording=None):
        assert name == "visible"
        self.visible.append((path, value, time_in_recording))


def test_draw_push_arrows_visible_only_while_acting():
    arrows = dist.push_arrows(synthetic_log(), PUSHES, frame_rate=10.0)
    meshcat = RecordingMeshcat()
    dist.draw_push_arrows(meshcat, arrows, path="/push")
    assert set(meshcat.objects) == {"/push/1/shaft", "/push/1/head"}
    timed = [(v, t) for path, v, t in meshcat.visible if t is not None]
    assert timed == [(False, 0.0), (True, pytest.approx(0.3)), (False, pytest.approx(0.5))]
    moves = [(X, t) for path, X, t in meshcat.transforms if path == "/push/1"]
    assert [t for _, t in moves] == pytest.approx([0.3, 0.4])
    np.testing.assert_allclose(moves[0][0].translation(), arrows.start[3])
    np.testing.assert_allclose(moves[0][0].rotation().matrix()[:, 2], [0, 1, 0], atol=1e-12)  # along the force
    real = Meshcat(MeshcatParams(host="localhost"))
    real.StartRecording(frames_per_second=10.0, set_visualizations_while_recording=False)
    dist.draw_push_arrows(real, arrows)
    real.StopRecording()
    real.PublishRecording()
    assert real.HasPath("/disturbances/push/1/head")
