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

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, SceneGraphConfig
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, MatrixGain, VectorLogSink

from biped_drake import control, implicit_damping, model
from biped_drake.activation import ActivationSchedule, block_table
from biped_drake.actuators import ActuatorParams, StiffnessFromMomentActuator
from biped_drake.config import LOG_OUTPUTS, ConfigError, Scenario
from biped_drake.contact import FootContactForces, add_ground_and_contact
from biped_drake.disturbances import add_disturbances, add_payloads, ground_axes, scenario_ground
from biped_drake.gait_phase import GaitPhaseEstimator
from biped_drake.hat_control import HatPdController
from biped_drake.passive import MeanPassiveInverse, PassiveJointMoments, PassiveParams

# Log name -> (system, output port): the signals that log.npz holds besides the state.
LOGGED_OUTPUTS = {
    "activation": ("controller", "activation"),
    "passive_moment": ("passive", "generalized_force"),
    "actuator_moment": ("actuator", "generalized_force"),
    "hat_wrench": ("hat_controller", "wrench"),
    "foot_forces": ("foot_forces", "foot_forces"),
    "push_force": ("push", "push_force"),  # only with a !Push
}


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
    push: object = None  # the PushDisturbance, None without a !Push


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
                           scenario_ground(scenario))
    add_payloads(plant, instance, scenario.disturbances)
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
    R_WG = ground_axes(scenario)  # the plane passes through the origin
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
    Public for controllers that must know what the actuator will make of a moment."""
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
    )


def build_diagram(scenario: Scenario, controller=None, meshcat=None, export_ports=(), log=True) -> WalkingDiagram:
    """Wires the plant, the ActivationSchedule, the StiffnessFromMomentActuator, the
    PassiveJointMoments, the HatPdController, the FootContactForces sensor and the
    GaitPhaseEstimator, with VectorLogSinks on every logged signal.

    controller: a System, a factory `factory(plant, scenario)` called with the finalized
    plant, or None for the scenario's `controller` section (control.build_controller).
    A controller drives the actuator through its `activation` output in place of the
    schedule; its inputs named in `control.CONTROLLER_INPUTS` are connected (the
    schedule's output as `feedforward_activation`, the estimator's outputs by name).
    export_ports: names of the controller's other ports, which become the diagram's own
    input and output ports of the same names (a Gym environment's `action` and
    `observation`, say). log: False leaves the VectorLogSinks out (state_logger None,
    loggers empty), for runs that read no log.
    """
    builder = DiagramBuilder()
    joints = actuated_joints(scenario)
    table = block_table(scenario.actuation, joints)
    actuators = actuator_params(scenario, joints)
    damping = implicit_damping.plant_damping(
        scenario.numerics, PassiveParams.from_config(scenario.passive), actuators, table.levels
    )
    plant, scene_graph, passive_params = make_plant(scenario, builder, damping)
    x0, context0 = initial_state(plant, scenario)

    state = plant.get_state_output_port()
    schedule = builder.AddSystem(ActivationSchedule(plant, table))
    feet = builder.AddSystem(FootContactForces(plant))
    builder.Connect(plant.get_contact_results_output_port(), feet.GetInputPort("contact_results"))
    # Updated at the log's rate, the estimator sees the samples the offline analysis sees.
    gait_phase = builder.AddSystem(GaitPhaseEstimator(plant, nominal_cycle_time=scenario.actuation.period,
                                                      update_period=1.0 / scenario.log.sample_rate))
    builder.Connect(feet.GetOutputPort("foot_forces"), gait_phase.GetInputPort("foot_forces"))
    builder.Connect(state, gait_phase.GetInputPort("state"))
    sources = {"state": state, "feedforward_activation": schedule.GetOutputPort("activation")}
    sources.update({name: gait_phase.GetOutputPort(name) for name in control.CONTROLLER_INPUTS
                    if gait_phase.HasOutputPort(name)})

    user = control.build_controller(controller, plant, scenario)
    if user is None:
        if export_ports:
            raise ConfigError(f"export_ports {', '.join(export_ports)} needs a controller that has them")
        driver = schedule
    else:
        sizes = {name: port.size() for name, port in sources.items()}
        control.check_ports(user, {**sizes, "activation": 2 * len(joints)}, exported=export_ports)
        driver = builder.AddSystem(user)
        for i in range(user.num_input_ports()):
            port = user.get_input_port(i)
            if port.get_name() in export_ports:
                builder.ExportInput(port, port.get_name())
            else:
                builder.Connect(sources[port.get_name()], port)
        for name in export_ports:
            if user.HasOutputPort(name):
                builder.ExportOutput(user.GetOutputPort(name), name)

    inverse = MeanPassiveInverse(PassiveParams.from_config(scenario.passive, joint_names=joints))
    actuator = builder.AddSystem(StiffnessFromMomentActuator(plant, actuators, inverse))
    passive = builder.AddSystem(PassiveJointMoments(plant, passive_params))
    y_ref = plant.CalcCenterOfMassPositionInWorld(context0)[1]
    hat = builder.AddSystem(HatPdController(plant, scenario.hat_controller, y_ref))

    for system in (schedule, actuator, passive, hat):
        builder.Connect(state, system.GetInputPort("state"))
    builder.Connect(driver.GetOutputPort("activation"), actuator.GetInputPort("activation"))
    connect_joint_moments(
        builder, plant, [actuator.GetOutputPort("generalized_force"), passive.GetOutputPort("generalized_force")],
        damping,
    )
    push = add_disturbances(builder, plant, scenario, spatial_forces=[hat.GetOutputPort("spatial_forces")],
                            heel_strikes=gait_phase.GetOutputPort("heel_strikes"),
                            phase=gait_phase.GetOutputPort("phase"))

    period = 1.0 / scenario.log.sample_rate
    systems = {"controller": driver, "passive": passive, "actuator": actuator, "hat_controller": hat,
               "foot_forces": feet, "push": push}
    loggers = {}
    for name, (system, port) in LOGGED_OUTPUTS.items():
        # Signals left out of log.outputs are not logged (a long run stays lean); a push's always is.
        if systems[system] is None or not log or (name in LOG_OUTPUTS and name not in scenario.log.outputs):
            continue
        source = systems[system].GetOutputPort(port)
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
                          state_logger, loggers, x0, ground_axes(scenario)[:, 2], push)

