import dataclasses

import numpy as np
import pytest
from pydrake.systems.framework import LeafSystem

from biped_drake import control, model, run
from biped_drake.config import LOG_OUTPUTS, LOG_OUTPUTS_NEEDED, ConfigError
from biped_drake.diagram import LOGGED_OUTPUTS, actuated_joints, build_diagram
from biped_drake.passive import MeanPassiveInverse, PassiveParams


@pytest.fixture(scope="module")
def short(scenario):
    return dataclasses.replace(scenario, duration=1.0)


@pytest.fixture(scope="module")
def result(short):
    return run.simulate(short)


def test_log_is_finite_with_expected_shapes(result, short):
    log = result.log
    n = int(round(short.duration * short.log.sample_rate)) + 1  # samples at 0, 1/rate, ..., duration
    assert log["t"].shape == (n,)
    assert log["q"].shape == (n, 20) and log["v"].shape == (n, 19)
    n_act = len(actuated_joints(short))
    assert log["activation"].shape == (n, 2 * n_act)
    for key in ("passive_moment", "actuator_moment"):
        assert log[key].shape == (n, 19)
    assert log["hat_wrench"].shape == (n, 6)
    assert log["right_foot_force"].shape == (n, 3)
    for key, value in log.items():
        if value.dtype.kind == "f":
            assert np.all(np.isfinite(value)), key
    assert list(log["position_names"][7:]) == [f"{j}_q" for j in model.JOINT_NAMES]
    assert np.all(log["hat_wrench"][:, 5] == 0)  # no vertical force
    assert not result.metrics["fell"]


def test_lean_log_keeps_the_state_and_what_the_metrics_read(result, short):
    lean = dataclasses.replace(short, log=dataclasses.replace(short.log, outputs=list(LOG_OUTPUTS_NEEDED)))
    lean_result = run.simulate(lean)
    # A push's force and the actuators' caps reached are logged whenever they exist.
    assert set(LOGGED_OUTPUTS) == set(LOG_OUTPUTS) | {"push_force", "actuator_capped"}
    for key in ("activation", "passive_moment", "actuator_moment"):
        assert key not in lean_result.log
    for key in ("q", "v", "hat_wrench", "right_foot_force", "left_foot_force"):
        np.testing.assert_array_equal(lean_result.log[key], result.log[key])
    assert lean_result.metrics["gait"]["summary"] == result.metrics["gait"]["summary"]


def test_same_scenario_same_log(result, short):
    again = run.simulate(short)
    for key in result.log:
        np.testing.assert_array_equal(again.log[key], result.log[key])


@control.controller_factory
class KneeCoContraction(LeafSystem):
    """A tiny feedback controller built from the plant by names only: co-contraction that
    rises with the right knee's angle, on top of the schedule's activation."""

    def __init__(self, walker):
        super().__init__()
        self._view = walker.StateView
        n = walker.n
        self._state = self.DeclareVectorInputPort("state", walker.plant.num_multibody_states())
        self._feedforward = self.DeclareVectorInputPort("feedforward_activation", 2 * n)
        self._contact = self.DeclareVectorInputPort("contact", 2)
        self.DeclareVectorOutputPort("activation", 2 * n, self._calc)

    def _calc(self, context, output):
        x = self._view(self._state.Eval(context))
        output.SetFromVector(self._feedforward.Eval(context) + 50.0 + 10.0 * abs(x.right_knee_q))


def test_a_factory_controller_modulates_the_schedule(short):
    seen = {}

    def factory(walker):
        seen["finalized"] = walker.plant.is_finalized()
        return KneeCoContraction(walker)

    w = build_diagram(short, controller=factory)
    assert seen["finalized"] and w.controller is not w.schedule
    result = run.simulate(short, controller=factory)
    feedforward = run.simulate(short).log["activation"]
    extra = result.log["activation"] - feedforward
    assert np.all(extra >= 50.0) and np.ptp(extra[:, 0]) > 0  # on top of the pattern, reacting to the knee


def test_state_view_names_the_plant_coordinates(plant):
    StateView = control.state_view(plant)
    x = StateView(plant.GetPositionsAndVelocities(plant.CreateDefaultContext()))
    assert x.pelvis_qw == 1.0 and x.right_knee_q == 0.0
    context = plant.CreateDefaultContext()
    plant.GetJointByName("left_ankle").set_angular_rate(context, 0.7)
    assert StateView(plant.GetPositionsAndVelocities(context)).left_ankle_w == 0.7


class Ports(LeafSystem):
    def __init__(self, inputs, activation):
        super().__init__()
        for name, size in inputs.items():
            self.DeclareVectorInputPort(name, size)
        self.DeclareVectorOutputPort("activation", activation, lambda context, output: None)


@pytest.mark.parametrize("inputs, activation, needle", [
    ({"state": 39, "wind": 3}, 26, "controller input 'wind'"),
    ({"state": 12}, 26, "port 'state' has 12 entries, needs 39"),
    ({"phase": 3}, 26, "port 'phase' has 3 entries, needs 2"),
    ({}, 25, "port 'activation' has 25 entries, needs 26"),
])
def test_controller_ports_are_checked_by_name(short, inputs, activation, needle):
    with pytest.raises(ConfigError, match=needle):
        build_diagram(short, controller=Ports(inputs, activation))


def test_named_controller_from_the_scenario(short):
    s = dataclasses.replace(short, controller=dataclasses.replace(short.controller,
                                                                  factory="test_diagram:KneeCoContraction"))
    assert isinstance(build_diagram(s).controller, KneeCoContraction)
    for factory, needle in (("no_such_module:make", "cannot import"), ("test_diagram:nothing", "no function"),
                            ("justaname", "package.module:function")):
        bad = dataclasses.replace(short, controller=dataclasses.replace(short.controller, factory=factory))
        with pytest.raises(ConfigError, match=needle):
            build_diagram(bad)

    def raises(walker):
        raise ValueError("bad gain")

    with pytest.raises(ConfigError, match="factory raises failed: ValueError: bad gain"):
        build_diagram(short, controller=raises)


def test_equilibrium_point_round_trip(scenario):
    """Set-point and stiffness -> moments -> the actuator's own θ_ref inverse and K = c·M."""
    joints = ("right_knee", "right_ankle", "lumbar_extension")
    pp = PassiveParams.from_config(scenario.passive, joint_names=joints)
    theta, k = np.array([0.4, -0.1, 0.05]), np.array([300.0, 120.0, 2000.0])
    c_f, c_e = np.array([4.0, 4.0, 3.0]), np.array([4.0, 2.0, 4.0])
    ep = control.equilibrium_point_moments(theta_ref=theta, stiffness=k, flexor_c=c_f, extensor_c=c_e, passive=pp)
    assert not ep.clamped.any()
    np.testing.assert_allclose(MeanPassiveInverse(pp)(ep.extensor_moment - ep.flexor_moment), theta, atol=1e-9)
    np.testing.assert_allclose(c_f * ep.flexor_moment + c_e * ep.extensor_moment, k, rtol=1e-12)
    weak = control.equilibrium_point_moments(theta_ref=np.array([2.3, -0.1, 0.05]),
                                             stiffness=np.array([1.0, 120, 2000]), flexor_c=c_f, extensor_c=c_e,
                                             passive=pp)
    assert weak.clamped.tolist() == [True, False, False] and weak.flexor_moment.min() >= 0


@pytest.mark.parametrize("compliant_side", ["segments", "ground"])
def test_hydroelastic_feet_carry_the_weight(scenario, compliant_side):
    from biped_drake.config import load_scenario

    s = load_scenario()
    s.duration = 0.3
    s.plant.contact_model = "hydroelastic_with_fallback"
    s.contact.hydroelastic_compliant_side = compliant_side
    log = run.simulate(s).log
    weight = 75.0 * 9.81
    total_z = log["right_foot_force"][-20:, 2] + log["left_foot_force"][-20:, 2]
    assert np.all(total_z > 0.3 * weight) and np.all(np.isfinite(log["q"]))


def test_foot_contact_forces_carry_the_weight_on_the_right_foot(scenario, plant):
    """FootContactForces: the vertical foot forces average the body weight over a gait
    cycle (no vertical HAT force, the centre of mass returns to its height), they push
    up, and each foot's force is its own (the right one is unloaded in its swing)."""
    import dataclasses

    from biped_drake import run
    from biped_drake.contact import FootContactForces

    system = FootContactForces(plant)
    assert system.GetInputPort("contact_results") and system.GetOutputPort("foot_forces").size() == 6
    log = run.simulate(dataclasses.replace(scenario, duration=4.0)).log
    t = log["t"]
    period = scenario.actuation.period
    cycle = (t >= period) & (t < 2 * period)  # the second cycle, past the start transient
    right, left = log["right_foot_force"][:, 2], log["left_foot_force"][:, 2]
    weight = plant.CalcTotalMass(plant.CreateDefaultContext()) * 9.81
    assert np.mean(right[cycle] + left[cycle]) == pytest.approx(weight, rel=0.03)
    assert min(right.min(), left.min()) > -1e-9  # the ground pushes, never pulls
    swing = (t >= period + 0.75 * period) & (t < period + 0.95 * period)  # right swing, before its strike
    assert np.all(right[swing] < 1e-6) and np.mean(left[swing]) > 0.8 * weight


@pytest.mark.parametrize("contact_model", ["point", "hydroelastic_with_fallback"])
def test_legs_that_collide_push_on_each_other_not_on_the_feet_forces(scenario, contact_model):
    """The body 1.5 m up, both hips adducted 0.08 rad: its feet overlap by 68.8 mm
    (tests/test_model.py). With contact.legs_collide they are in contact, with it off they
    pass through each other; either way the ground's force on each foot is 0."""
    import copy

    from pydrake.math import RigidTransform
    from pydrake.systems.framework import DiagramBuilder

    from biped_drake.contact import FootContactForces
    from biped_drake.diagram import make_plant

    s = copy.deepcopy(scenario)
    s.plant.contact_model = contact_model
    for collide in (False, True):
        s.contact.legs_collide = collide
        builder = DiagramBuilder()
        plant, _, _ = make_plant(s, builder)
        feet = builder.AddSystem(FootContactForces(plant))
        builder.Connect(plant.get_contact_results_output_port(), feet.GetInputPort("contact_results"))
        diagram = builder.Build()
        context = diagram.CreateDefaultContext()
        plant_context = plant.GetMyMutableContextFromRoot(context)
        for side in ("right", "left"):
            plant.GetJointByName(f"{side}_hip_adduction").set_angle(plant_context, 0.08)
        plant.SetFreeBodyPose(plant_context, plant.GetBodyByName("pelvis"), RigidTransform([0.0, 0.0, 1.5]))
        results = plant.get_contact_results_output_port().Eval(plant_context)
        assert (results.num_point_pair_contacts() + results.num_hydroelastic_contacts() > 0) is collide
        np.testing.assert_array_equal(feet.GetOutputPort("foot_forces").Eval(feet.GetMyContextFromRoot(context)),
                                      np.zeros(6))


class ExtraCoContraction(LeafSystem):
    """The schedule plus a co-contraction read from an input the builder does not know
    (`extra`), with the right knee's angle as a second output (`knee_angle`)."""

    def __init__(self, walker):
        super().__init__()
        self._view = walker.StateView
        n = walker.n
        self._state = self.DeclareVectorInputPort("state", walker.plant.num_multibody_states())
        self._feedforward = self.DeclareVectorInputPort("feedforward_activation", 2 * n)
        self._extra = self.DeclareVectorInputPort("extra", 1)
        self.DeclareVectorOutputPort("activation", 2 * n, self._calc)
        self.DeclareVectorOutputPort("knee_angle", 1, self._calc_knee)

    def _calc(self, context, output):
        output.SetFromVector(self._feedforward.Eval(context) + self._extra.Eval(context)[0])

    def _calc_knee(self, context, output):
        output.SetFromVector([self._view(self._state.Eval(context)).right_knee_q])


def test_exported_controller_ports_become_the_diagrams(short):
    w = build_diagram(short, controller=ExtraCoContraction, export_ports=("extra", "knee_angle"))
    assert w.diagram.num_input_ports() == 1 and w.diagram.num_output_ports() == 1
    context = w.diagram.CreateDefaultContext()
    w.plant.SetPositionsAndVelocities(w.plant.GetMyMutableContextFromRoot(context), w.initial_state)
    w.diagram.GetInputPort("extra").FixValue(context, [30.0])
    activation = w.controller.GetOutputPort("activation").Eval(w.controller.GetMyContextFromRoot(context))
    feedforward = w.schedule.GetOutputPort("activation").Eval(w.schedule.GetMyContextFromRoot(context))
    np.testing.assert_array_equal(activation, feedforward + 30.0)
    knee = w.plant.GetJointByName("right_knee").get_angle(w.plant.GetMyContextFromRoot(context))
    assert w.diagram.GetOutputPort("knee_angle").Eval(context)[0] == knee
    for export, needle in ((("wind",), "no port 'wind' to export"), ((), "controller input 'extra'")):
        with pytest.raises(ConfigError, match=needle):
            build_diagram(short, controller=ExtraCoContraction, export_ports=export)
    with pytest.raises(ConfigError, match="needs a controller"):
        build_diagram(short, export_ports=("extra",))


# ---------------------------------------------------------------- the controller API's newer parts


class ClockShift(LeafSystem):
    """Plays the schedule half a cycle ahead: it drives the schedule's clock."""

    def __init__(self, walker, update_rate=None):
        super().__init__()
        self._period = walker.table.period
        self._feedforward = self.DeclareVectorInputPort("feedforward_activation", 2 * walker.n)
        self.DeclareVectorOutputPort("activation", 2 * walker.n,
                                     lambda context, out: out.SetFromVector(self._feedforward.Eval(context)))
        self.DeclareVectorOutputPort("schedule_phase", 1, self._phase, prerequisites_of_calc={self.time_ticket()})

    def _phase(self, context, output):
        output.SetAtIndex(0, context.get_time() / self._period + 0.5)


def test_a_controller_owns_the_schedules_clock(short):
    """Within a plant step of every block edge, the activation is the table's half a cycle on."""
    from biped_drake.activation import activation_at

    s = dataclasses.replace(short, duration=1.0)
    result = run.simulate(s, controller=ClockShift)
    table = build_diagram(s).schedule._table
    t = result.log["t"]
    edges = np.concatenate([(table.edges + k) * table.period for k in range(-1, 2)])
    away = np.min(np.abs(t[:, None] + 0.5 * table.period - edges[None]), axis=1) > 2 * s.plant.time_step
    for k in np.flatnonzero(away)[::10]:
        np.testing.assert_array_equal(result.log["activation"][k], activation_at(t[k] + 0.5 * table.period, table))


class Ramp(LeafSystem):
    """The schedule plus 100 N·m per second on every actuator: an output that changes at every step."""

    def __init__(self, walker):
        super().__init__()
        self._feedforward = self.DeclareVectorInputPort("feedforward_activation", 2 * walker.n)
        self.DeclareVectorOutputPort("activation", 2 * walker.n, lambda context, out: out.SetFromVector(
            self._feedforward.Eval(context) + 100.0 * context.get_time()))


def test_an_update_period_holds_the_controllers_output(short):
    s = dataclasses.replace(short, duration=0.3, controller=dataclasses.replace(short.controller, update_period=0.05))
    result = run.simulate(s, controller=Ramp)
    extra = result.log["activation"] - run.simulate(dataclasses.replace(s, duration=0.3)).log["activation"]
    t = result.log["t"]
    # Held from each multiple of 50 ms (a sample at a multiple sees the value held before
    # it), from the controller's own first output at t = 0.
    held = np.maximum(np.ceil(t / 0.05 - 1e-9) - 1.0, 0.0) * 0.05
    np.testing.assert_allclose(extra[:, 0], 100.0 * held, atol=1e-9)


class Kinematics(LeafSystem):
    """Reads the body poses, their velocities and the centre of mass; outputs the schedule."""

    seen = {}

    def __init__(self, walker):
        super().__init__()
        from pydrake.common.value import AbstractValue
        from pydrake.math import RigidTransform
        from pydrake.multibody.math import SpatialVelocity

        self._hat = walker.plant.GetBodyByName("hat").index()
        self._poses = self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self._velocities = self.DeclareAbstractInputPort("body_spatial_velocities",
                                                         AbstractValue.Make([SpatialVelocity()]))
        self._com = self.DeclareVectorInputPort("center_of_mass", 6)
        self._feedforward = self.DeclareVectorInputPort("feedforward_activation", 2 * walker.n)
        self.DeclareVectorOutputPort("activation", 2 * walker.n, self._calc)

    def _calc(self, context, output):
        Kinematics.seen.update(hat_z=self._poses.Eval(context)[int(self._hat)].translation()[2],
                               hat_w=self._velocities.Eval(context)[int(self._hat)].rotational(),
                               com=self._com.Eval(context).copy())
        output.SetFromVector(self._feedforward.Eval(context))


def test_kinematic_inputs_are_the_plants(short, walker):
    w = build_diagram(short, controller=Kinematics)
    context = w.diagram.CreateDefaultContext()
    w.plant.SetPositionsAndVelocities(w.plant.GetMyMutableContextFromRoot(context), w.initial_state)
    w.controller.GetOutputPort("activation").Eval(w.controller.GetMyContextFromRoot(context))
    plant_context = w.plant.GetMyContextFromRoot(context)
    hat = w.plant.GetBodyByName("hat")
    assert Kinematics.seen["hat_z"] == hat.EvalPoseInWorld(plant_context).translation()[2]
    np.testing.assert_array_equal(Kinematics.seen["hat_w"], hat.EvalSpatialVelocityInWorld(plant_context).rotational())
    np.testing.assert_allclose(Kinematics.seen["com"][:3], walker.initial_com)


def test_a_vector_port_where_the_builder_gives_an_abstract_one(short):
    with pytest.raises(ConfigError, match="'body_poses' must be an abstract"):
        build_diagram(short, controller=Ports({"body_poses": 3}, 26))


def test_a_capped_actuator_is_reported(short):
    capped = dataclasses.replace(short.actuation, max_moment={"hip_flexion": 150.0})
    result = run.simulate(dataclasses.replace(short, duration=1.85, actuation=capped))
    # The schedule asks 165 N·m of the hip flexors and extensors over parts of its cycle:
    # each is reported for the fraction of the samples at which it asked more than 150.
    log, reported = result.log, result.metrics["actuators_capped"]
    assert set(reported) == {f"{side}_hip_flexion_{m}" for side in ("right", "left") for m in ("flexor", "extensor")}
    names = list(build_diagram(short).walker.ActivationView.get_fields())
    for name, fraction in reported.items():
        assert fraction == np.mean(log["activation"][:, names.index(name)] > 150.0) > 0.3
    assert run.simulate(dataclasses.replace(short, duration=0.2)).metrics["actuators_capped"] == {}


def test_a_factory_marked_by_assignment_and_a_bad_params_schema(tmp_path, monkeypatch):
    (tmp_path / "assigned_ctl.py").write_text(
        "import dataclasses\nfrom biped_drake.control import controller_factory\n\n"
        "@dataclasses.dataclass\nclass P:\n    gain: float = 1.0\n\n"
        "def _make(walker, **params):\n    pass\n\n"
        "make = controller_factory(params=P)(_make)\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert control.params_schema("assigned_ctl:make").__name__ == "P"
    with pytest.raises(TypeError, match="must be a dataclass"):
        control.controller_factory(params=dict)
    with pytest.raises(TypeError, match="a default for every field"):
        control.controller_factory(params=dataclasses.make_dataclass("Q", [("gain", float)]))
    with pytest.raises(TypeError, match=r"its fields' types are strings \(gain\): drop `from __future__"):
        control.controller_factory(params=dataclasses.make_dataclass("R", [("gain", "float", 1.0)]))
