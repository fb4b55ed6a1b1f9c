"""The one builder: a scenario -> the walking model as a Drake systems diagram.

    ActivationSchedule --activation--> StiffnessFromMomentActuator, or through a controller:
    ActivationSchedule --feedforward_activation--> controller --activation--> actuator
    FootContactForces --foot_forces--> GaitPhaseEstimator --contact, phase, ...--> controller
    plant state --> every system's "state" input
    StiffnessFromMomentActuator + PassiveJointMoments (+ D·ω) --Adder--> plant applied_generalized_force
    HatPdController --spatial_forces--> plant applied_spatial_force

The summation is explicit: one Adder of the actuator and passive moments feeds the
plant's `applied_generalized_force` port, whose values Drake's discrete solver treats
explicitly within each step. The implicit parts sit inside the plant: the joint position
limits where the passive exponentials saturate, and with `numerics.implicit_damping` a
joint damping D whose +D·ω third Adder input cancels it in continuous time
(`implicit_damping.py`).
"""

import dataclasses
import functools

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, SceneGraphConfig
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain, VectorLogSink, ZeroOrderHold

from biped_drake import control, disturbances, implicit_damping, model, strength
from biped_drake.activation import ActivationSchedule, block_table
from biped_drake.actuators import ActuatorParams, StiffnessFromMomentActuator
from biped_drake.config import LOG_OUTPUTS, ConfigError, Scenario
from biped_drake.contact import FootContactForces, add_ground_and_contact, ground_axes
from biped_drake.gait_phase import GaitPhaseEstimator
from biped_drake.hat_control import HatPdController
from biped_drake.passive import PassiveJointMoments, PassiveParams
from biped_drake.sensors import Kinematics, StateSensor, noise_sd
from biped_drake.walker import Walker

# Log names beside the state: config.LOG_OUTPUTS, which log.outputs chooses from, then the
# ones logged whenever they exist (a push's force, the actuators' caps reached).
LOGGED_OUTPUTS = (*LOG_OUTPUTS, "push_force", "actuator_capped")


@dataclasses.dataclass
class WalkingDiagram:
    diagram: object
    plant: MultibodyPlant
    scene_graph: object
    schedule: ActivationSchedule
    controller: object  # the System that drives the actuator: the schedule, or the user's controller
    actuator: StiffnessFromMomentActuator
    passive: PassiveJointMoments
    hat_controller: HatPdController
    foot_forces: FootContactForces
    gait_phase: GaitPhaseEstimator
    state_logger: VectorLogSink  # None when built with log=False
    loggers: dict  # log name -> VectorLogSink
    initial_state: np.ndarray  # the plant's [q; v] at t = 0
    ground_normal: np.ndarray  # (3,) world: the ground plane's normal; the plane passes through the origin
    walker: Walker  # what the controller was built from
    push: object = None  # the PushDisturbance, None without a !Push
    hold: object = None  # the ZeroOrderHold of the controller's output (controller.update_period), or None

    @property
    def plays_schedule(self):
        """Whether the walk's timing is the schedule's: the open loop, or a controller that
        reads its activation or its phase, or drives its clock. A controller that reads
        neither (the SIMBICON controller) keeps its own clock."""
        c = self.controller
        return c is self.schedule or any(c.HasInputPort(n) for n in ("feedforward_activation", "schedule_phase")) \
            or c.HasOutputPort("schedule_phase")

    def set_initial_state(self, root_context, x0=None):
        """Puts the plant at `x0` (default: the scenario's initial state) in `root_context`,
        fills a delayed state sensor with it, and the controller's hold with the
        controller's output there, so the first plant step sees neither empty."""
        x0 = self.initial_state if x0 is None else x0
        self.plant.SetPositionsAndVelocities(self.plant.GetMyMutableContextFromRoot(root_context), x0)
        if self.diagram.HasSubsystemNamed("state_sensor"):
            sensor = self.diagram.GetSubsystemByName("state_sensor")
            sensor.fill(sensor.GetMyMutableContextFromRoot(root_context), x0)
        if self.hold is not None:
            first = self.controller.GetOutputPort("activation").Eval(self.controller.GetMyContextFromRoot(root_context))
            self.hold.SetVectorState(self.hold.GetMyMutableContextFromRoot(root_context), first)


def make_plant(scenario: Scenario, builder, joint_damping=None):
    """The body, the ground and contact in a finalized discrete plant; joint_damping:
    {joint: N·m·s/rad} for the plant's joints (see `implicit_damping.py`)."""
    # SceneGraph's default resolution hint would enrol the ground half space in deformable
    # contact, which Drake then warns it cannot do; every geometry that needs a hint sets it.
    scene_graph_config = SceneGraphConfig()
    scene_graph_config.default_proximity_properties.resolution_hint = None
    plant, scene_graph = AddMultibodyPlant(scenario.plant, scene_graph_config, builder)
    instance = model.add_biped(plant)
    add_ground_and_contact(plant, scene_graph, instance, scenario.contact, scenario.plant.contact_model,
                           scenario.ground)
    disturbances.add_to_plant(plant, instance, scenario.disturbances)
    passive = PassiveParams.from_config(scenario.passive)
    lower, upper = passive.saturation_angles
    for name, lo, hi in zip(passive.joint_names, lower, upper):
        plant.GetJointByName(name).set_position_limits([lo], [hi])
    for name, damping in (joint_damping or {}).items():
        plant.GetJointByName(name).set_default_damping(damping)
    plant.Finalize()
    return plant, scene_graph, passive


def initial_state(plant, scenario: Scenario):
    """([q; v], a plant context holding it): the scenario's posture and speed (along the
    ground's x axis), with the lowest foot point `foot_penetration` below the ground
    plane along its normal."""
    init = scenario.initial_state
    context = plant.CreateDefaultContext()
    for name, angle in init.joint_angles.items():
        plant.GetJointByName(name).set_angle(context, angle)
    pelvis = plant.GetBodyByName("pelvis")
    plant.SetFreeBodyPose(context, pelvis, RigidTransform())
    R_WG = ground_axes(scenario.ground)  # the plane passes through the origin
    up = R_WG[:, 2]
    lowest = min(
        up @ model.ellipsoid_lowest_point(plant.GetBodyByName(foot).EvalPoseInWorld(context) @ X_FG, axes, up)
        for foot, (X_FG, axes) in model.foot_ellipsoids().items()
    )
    # Lifted vertically, so that the pelvis starts above the origin.
    plant.SetFreeBodyPose(context, pelvis, RigidTransform([0.0, 0.0, (-lowest - init.foot_penetration) / up[2]]))
    # Every segment moves forward at the same speed: the pelvis translates, joints rest.
    plant.SetFreeBodySpatialVelocity(
        context, pelvis, SpatialVelocity(np.zeros(3), init.forward_speed * R_WG[:, 0])
    )
    for name, rate in init.joint_velocities.items():
        plant.GetJointByName(name).set_angular_rate(context, rate)
    return plant.GetPositionsAndVelocities(context), context


def actuated_joints(scenario: Scenario):
    try:
        return tuple(model.expand_dofs(list(scenario.actuation.dofs)))
    except ValueError as e:
        raise ConfigError(f"actuation.dofs: {e}") from None


def connect_joint_moments(builder, plant, sources, damping):
    """The one explicit summation: the generalized-force output ports `sources`, plus
    +D·ω for the plant's joint damping `damping` (implicit_damping.py), into one Adder that feeds
    the plant's applied_generalized_force."""
    adder = builder.AddSystem(Adder(len(sources) + bool(damping), plant.num_velocities()))
    for i, source in enumerate(sources):
        builder.Connect(source, adder.get_input_port(i))
    if damping:
        compensation = builder.AddSystem(MatrixGain(implicit_damping.compensation_gain(plant, damping)))
        builder.Connect(plant.get_state_output_port(), compensation.get_input_port())
        builder.Connect(compensation.get_output_port(), adder.get_input_port(len(sources)))
    builder.Connect(adder.get_output_port(), plant.get_applied_generalized_force_input_port())


def actuator_params(scenario: Scenario, joints):
    """The actuators' constants (c_f, c_e, J0, ζ) of `joints`, with J0 from the body alone:
    the walking plant cannot be finalized yet, since its joint damping depends on these.
    A controller finds them in `walker.actuator`."""
    body = MultibodyPlant(0.0)
    model.add_biped(body)
    body.Finalize()
    context = body.CreateDefaultContext()
    patterns = scenario.actuation.dofs
    return ActuatorParams(
        joints,
        np.array([patterns[model.generic_dof(j)].flexor_c for j in joints]),
        np.array([patterns[model.generic_dof(j)].extensor_c for j in joints]),
        np.array([model.distal_inertia(body, context, j) for j in joints]),
        scenario.actuation.damping_ratio,
        strength.actuator_caps(strength.dof_caps(scenario.actuation.strength, scenario.actuation.max_moment), joints),
    )


def _plant_damping(scenario, actuators, table):
    """The implicit joint damping D of each joint (implicit_damping.py), {} without it."""
    return implicit_damping.plant_damping(scenario.numerics, PassiveParams.from_config(scenario.passive), actuators,
                                          table.levels)


def make_walker(scenario: Scenario, builder) -> Walker:
    """The scenario's plant, finalized in `builder` (with its SceneGraph, named
    "scene_graph"), and the Walker that describes it to controllers."""
    joints = actuated_joints(scenario)
    table = block_table(scenario.actuation, joints)
    actuators = actuator_params(scenario, joints)
    plant, _, _ = make_plant(scenario, builder, _plant_damping(scenario, actuators, table))
    x0, _ = initial_state(plant, scenario)
    return Walker(scenario, plant, joints, actuators, PassiveParams.from_config(scenario.passive, joint_names=joints),
                  table, x0, ground_axes(scenario.ground))


def _connect_controller(builder, walker, user, schedule, gait_phase, export_ports):
    """Connects each input of the controller `user` by its name (control.CONTROLLER_INPUTS)
    and its `schedule_phase` output, if it has one, to the schedule's clock; exports the
    ports named in `export_ports`."""
    plant, scenario = walker.plant, walker.scenario

    @functools.cache  # each source is made at most once, however many inputs read it
    def sensed_state():
        spec = scenario.controller
        steps = round(spec.sensor_delay / plant.time_step())
        noise = spec.sensor_noise
        if not steps and not (noise.position or noise.velocity):
            return plant.get_state_output_port()
        sensor = builder.AddNamedSystem("state_sensor", StateSensor(
            plant, walker.initial_state, delay_steps=steps, sd=noise_sd(plant, noise.position, noise.velocity),
            seed=noise.seed))
        builder.Connect(plant.get_state_output_port(), sensor.get_input_port())
        return sensor.get_output_port()

    @functools.cache
    def kinematics():  # of the sensed state: late and noisy as it is
        system = builder.AddNamedSystem("kinematics", Kinematics(plant))
        builder.Connect(sensed_state(), system.get_input_port())
        return system

    def kinematic_source(name):
        # The plant's own ports, where the sensed state is the plant's: the same values, no second computation.
        if name != "center_of_mass" and sensed_state() is plant.get_state_output_port():
            return plant.GetOutputPort(name)
        return kinematics().GetOutputPort(name)

    sources = {  # made only when asked for
        "state": sensed_state,
        "feedforward_activation": lambda: schedule.GetOutputPort("activation"),
        "schedule_phase": lambda: schedule.GetOutputPort("phase"),
        **{name: (lambda name=name: kinematic_source(name))
           for name in ("body_poses", "body_spatial_velocities", "center_of_mass")},
        **{name: (lambda name=name: gait_phase.GetOutputPort(name)) for name in control.CONTROLLER_INPUTS
           if gait_phase.HasOutputPort(name)},
    }
    sizes = {"state": plant.num_positions() + plant.num_velocities(), "feedforward_activation": 2 * walker.n,
             "schedule_phase": 1, "body_poses": None, "body_spatial_velocities": None, "center_of_mass": 6,
             **{name: gait_phase.GetOutputPort(name).size() for name in control.CONTROLLER_INPUTS
                if gait_phase.HasOutputPort(name)}}
    control.check_ports(user, {**sizes, "activation": 2 * walker.n}, exported=export_ports)
    for i in range(user.num_input_ports()):
        port = user.get_input_port(i)
        if port.get_name() in export_ports:
            builder.ExportInput(port, port.get_name())
        else:
            builder.Connect(sources[port.get_name()](), port)
    if user.HasOutputPort("schedule_phase"):
        builder.Connect(user.GetOutputPort("schedule_phase"), schedule.GetInputPort("phase"))
    for name in export_ports:
        if user.HasOutputPort(name):
            builder.ExportOutput(user.GetOutputPort(name), name)


def build_diagram(scenario: Scenario, controller=None, meshcat=None, export_ports=(), log=True) -> WalkingDiagram:
    """Wires the plant, the ActivationSchedule, the StiffnessFromMomentActuator, the
    PassiveJointMoments, the HatPdController, the FootContactForces sensor and the
    GaitPhaseEstimator, with VectorLogSinks on every logged signal.

    controller: a System, a factory `factory(walker)` called with the `Walker`, or None
    for the scenario's `controller` section (control.build_controller). A controller
    drives the actuator through its `activation` output in place of the schedule (held for
    `controller.update_period` if > 0); its inputs named in `control.CONTROLLER_INPUTS` are
    connected, and a `schedule_phase` output drives the schedule's clock.
    export_ports: names of the controller's other ports, which become the diagram's own
    input and output ports of the same names (a Gym environment's `action` and
    `observation`, say). log: False leaves the VectorLogSinks out (state_logger None,
    loggers empty), for runs that read no log.
    """
    builder = DiagramBuilder()
    walker = make_walker(scenario, builder)
    plant, joints, table, actuators = walker.plant, walker.joints, walker.table, walker.actuator
    x0 = walker.initial_state
    scene_graph = builder.GetSubsystemByName("scene_graph")
    passive_params = PassiveParams.from_config(scenario.passive)
    damping = _plant_damping(scenario, actuators, table)

    state = plant.get_state_output_port()
    user = control.build_controller(controller, walker)
    # A controller with a `schedule_phase` output owns the schedule's clock.
    driven = user is not None and user.HasOutputPort("schedule_phase")
    schedule = builder.AddSystem(ActivationSchedule(plant, table, driven=driven))
    feet = builder.AddSystem(FootContactForces(plant))
    builder.Connect(plant.get_contact_results_output_port(), feet.GetInputPort("contact_results"))
    # Updated at the log's rate, the estimator sees the samples the offline analysis sees.
    gait_phase = builder.AddSystem(GaitPhaseEstimator(plant, nominal_cycle_time=scenario.actuation.period,
                                                      update_period=1.0 / scenario.log.sample_rate))
    builder.Connect(feet.GetOutputPort("foot_forces"), gait_phase.GetInputPort("foot_forces"))
    builder.Connect(state, gait_phase.GetInputPort("state"))

    if user is None:
        if export_ports:
            raise ConfigError(f"export_ports {', '.join(export_ports)} needs a controller that has them")
        driver = schedule
    else:
        driver = builder.AddSystem(user)
        _connect_controller(builder, walker, user, schedule, gait_phase, export_ports)
    activation, hold = driver.GetOutputPort("activation"), None
    if user is not None and scenario.controller.update_period > 0:
        hold = builder.AddNamedSystem("controller_hold", ZeroOrderHold(scenario.controller.update_period,
                                                                         2 * len(joints)))
        builder.Connect(activation, hold.get_input_port())
        activation = hold.get_output_port()

    actuator = builder.AddSystem(StiffnessFromMomentActuator(plant, actuators, walker.inverse))
    passive = builder.AddSystem(PassiveJointMoments(plant, passive_params))
    hat = builder.AddSystem(HatPdController(plant, scenario.hat_controller, walker.initial_com[1]))

    for system in (schedule, actuator, passive, hat):
        builder.Connect(state, system.GetInputPort("state"))
    builder.Connect(activation, actuator.GetInputPort("activation"))
    connect_joint_moments(
        builder, plant, [actuator.GetOutputPort("generalized_force"), passive.GetOutputPort("generalized_force")],
        damping,
    )
    push = disturbances.add_to_diagram(
        builder, plant, scenario.disturbances, spatial_forces=[hat.GetOutputPort("spatial_forces")],
        ports={name: gait_phase.GetOutputPort(name) for name in ("heel_strikes", "phase")},
    ).get("push")

    period = 1.0 / scenario.log.sample_rate
    ports = {"activation": activation, "passive_moment": passive.GetOutputPort("generalized_force"),
             "actuator_moment": actuator.GetOutputPort("generalized_force"),
             "hat_wrench": hat.GetOutputPort("wrench"), "foot_forces": feet.GetOutputPort("foot_forces"),
             "push_force": push.GetOutputPort("push_force") if push is not None else None,
             "actuator_capped": (actuator.GetOutputPort("capped") if np.isfinite(actuators.caps).any() else None)}
    loggers = {}
    for name, source in ports.items():
        # Signals left out of log.outputs are not logged (a long run stays lean); a push's always is.
        if source is None or not log or (name in LOG_OUTPUTS and name not in scenario.log.outputs):
            continue
        loggers[name] = builder.AddSystem(VectorLogSink(source.size(), period))
        builder.Connect(source, loggers[name].get_input_port())
    state_logger = builder.AddSystem(VectorLogSink(state.size(), period)) if log else None
    if log:
        builder.Connect(state, state_logger.get_input_port())

    if meshcat is not None:
        MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat, MeshcatVisualizerParams(publish_period=1.0 / scenario.log.replay_rate)
        )
    diagram = builder.Build()
    return WalkingDiagram(diagram, plant, scene_graph, schedule, driver, actuator, passive, hat, feet, gait_phase,
                          state_logger, loggers, x0, walker.up, walker, push, hold)

