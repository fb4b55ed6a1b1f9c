"""The one builder: a scenario -> the walking model as a Drake systems diagram.

    ActivationSchedule (or a user controller) --activation--> StiffnessFromMomentActuator
    plant state --> every system's "state" input
    StiffnessFromMomentActuator + PassiveJointMoments (+ D·ω) --Adder--> plant applied_generalized_force
    HatPdController --spatial_forces--> plant applied_spatial_force

The summation is explicit: one Adder of the actuator and passive moments feeds the
plant's `applied_generalized_force` port, whose values Drake's discrete solver treats
explicitly within each step. The implicit parts sit inside the plant: the joint position
limits where the passive exponentials saturate, and with `numerics.implicit_damping` a
joint damping D whose +D·ω third Adder input cancels it in continuous time
(`stepping.py`).
"""

import dataclasses

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Adder, MatrixGain, VectorLogSink

from biped_drake import model, stepping
from biped_drake.activation import ActivationSchedule, block_table
from biped_drake.actuators import ActuatorParams, StiffnessFromMomentActuator
from biped_drake.config import ConfigError, Scenario
from biped_drake.contact import FootContactForces, add_ground_and_contact
from biped_drake.hat_control import HatGains, HatPdController
from biped_drake.passive import MeanPassiveInverse, PassiveJointMoments, PassiveParams, joint_range

# Log name -> (system, output port): the signals that log.npz holds besides the state.
LOGGED_OUTPUTS = {
    "activation": ("controller", "activation"),
    "passive_moment": ("passive", "generalized_force"),
    "actuator_moment": ("actuator", "generalized_force"),
    "hat_wrench": ("hat_controller", "wrench"),
    "foot_forces": ("foot_forces", "foot_forces"),
}


@dataclasses.dataclass
class WalkingDiagram:
    diagram: object
    plant: MultibodyPlant
    scene_graph: object
    controller: LeafSystem
    actuator: StiffnessFromMomentActuator
    passive: PassiveJointMoments
    hat_controller: HatPdController
    foot_forces: FootContactForces
    state_logger: VectorLogSink
    loggers: dict  # log name -> VectorLogSink
    initial_state: np.ndarray  # the plant's [q; v] at t = 0


def make_plant(scenario: Scenario, builder, joint_damping=None):
    """The body, the ground and contact in a finalized discrete plant; joint_damping:
    {joint: N·m·s/rad} for the plant's joints (see `stepping.py`)."""
    plant, scene_graph = AddMultibodyPlant(scenario.plant, builder)
    instance = model.add_biped(plant)
    add_ground_and_contact(plant, scene_graph, instance, scenario.contact, scenario.plant.contact_model)
    passive = PassiveParams.from_config(scenario.passive)
    lower, upper = joint_range(passive)
    for name, lo, hi in zip(passive.joint_names, lower, upper):
        plant.GetJointByName(name).set_position_limits([lo], [hi])
    for name, damping in (joint_damping or {}).items():
        plant.GetJointByName(name).set_default_damping(damping)
    plant.Finalize()
    return plant, scene_graph, passive


def initial_state(plant, scenario: Scenario):
    """([q; v], a plant context holding it): the scenario's posture and speed, with the
    lowest foot point `foot_penetration` below z = 0."""
    init = scenario.initial_state
    context = plant.CreateDefaultContext()
    for name, angle in init.joint_angles.items():
        plant.GetJointByName(name).set_angle(context, angle)
    pelvis = plant.GetBodyByName("pelvis")
    plant.SetFreeBodyPose(context, pelvis, RigidTransform())
    lowest = min(
        model.ellipsoid_lowest_point(plant.GetBodyByName(foot).EvalPoseInWorld(context) @ X_FG, axes)[2]
        for foot, (X_FG, axes) in model.foot_ellipsoids().items()
    )
    plant.SetFreeBodyPose(context, pelvis, RigidTransform([0.0, 0.0, -lowest - init.foot_penetration]))
    # Every segment moves forward at the same speed: the pelvis translates, joints rest.
    plant.SetFreeBodySpatialVelocity(
        context, pelvis, SpatialVelocity(np.zeros(3), np.array([init.forward_speed, 0.0, 0.0]))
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
    +D·ω for the plant's joint damping `damping` (stepping.py), into one Adder that feeds
    the plant's applied_generalized_force."""
    adder = builder.AddSystem(Adder(len(sources) + bool(damping), plant.num_velocities()))
    for i, source in enumerate(sources):
        builder.Connect(source, adder.get_input_port(i))
    if damping:
        compensation = builder.AddSystem(MatrixGain(stepping.compensation_gain(plant, damping)))
        builder.Connect(plant.get_state_output_port(), compensation.get_input_port())
        builder.Connect(compensation.get_output_port(), adder.get_input_port(len(sources)))
    builder.Connect(adder.get_output_port(), plant.get_applied_generalized_force_input_port())


def _actuator_params(scenario: Scenario, joints):
    """The actuators' constants, with J0 from the body alone: the walking plant cannot be
    finalized yet, since its joint damping depends on these."""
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


def build_diagram(scenario: Scenario, controller: LeafSystem = None, meshcat=None) -> WalkingDiagram:
    """Wires the plant and the four systems. `controller`, if given, replaces the
    ActivationSchedule: a LeafSystem with input "state" and output "activation" of the
    same size (flexors then extensors of `actuated_joints(scenario)`, N·m)."""
    builder = DiagramBuilder()
    joints = actuated_joints(scenario)
    table = block_table(scenario.actuation, joints)
    actuator_params = _actuator_params(scenario, joints)
    damping = stepping.plant_damping(
        scenario.numerics, PassiveParams.from_config(scenario.passive), actuator_params, table.levels
    )
    plant, scene_graph, passive_params = make_plant(scenario, builder, damping)
    x0, context0 = initial_state(plant, scenario)

    if controller is None:
        controller = ActivationSchedule(plant, table)
    expected = 2 * len(joints)
    if controller.GetOutputPort("activation").size() != expected:
        raise ConfigError(f"controller's activation output must have {expected} entries (2 per actuated DOF)")
    builder.AddSystem(controller)

    inverse = MeanPassiveInverse(PassiveParams.from_config(scenario.passive, joint_names=joints))
    actuator = builder.AddSystem(StiffnessFromMomentActuator(plant, actuator_params, inverse))
    passive = builder.AddSystem(PassiveJointMoments(plant, passive_params))
    y_ref = plant.CalcCenterOfMassPositionInWorld(context0)[1]
    hat = builder.AddSystem(
        HatPdController(
            plant, HatGains.from_config(scenario.hat_controller), scenario.hat_controller.reference_rpy, y_ref
        )
    )
    feet = builder.AddSystem(FootContactForces(plant))

    state = plant.get_state_output_port()
    for system in (controller, actuator, passive, hat):
        builder.Connect(state, system.GetInputPort("state"))
    builder.Connect(controller.GetOutputPort("activation"), actuator.GetInputPort("activation"))
    connect_joint_moments(
        builder, plant, [actuator.GetOutputPort("generalized_force"), passive.GetOutputPort("generalized_force")],
        damping,
    )
    builder.Connect(hat.GetOutputPort("spatial_forces"), plant.get_applied_spatial_force_input_port())
    builder.Connect(plant.get_contact_results_output_port(), feet.GetInputPort("contact_results"))

    period = 1.0 / scenario.log.sample_rate
    systems = {"controller": controller, "passive": passive, "actuator": actuator, "hat_controller": hat,
               "foot_forces": feet}
    loggers = {}
    for name, (system, port) in LOGGED_OUTPUTS.items():
        if name not in scenario.log.outputs:
            continue
        source = systems[system].GetOutputPort(port)
        loggers[name] = builder.AddSystem(VectorLogSink(source.size(), period))
        builder.Connect(source, loggers[name].get_input_port())
    state_logger = builder.AddSystem(VectorLogSink(state.size(), period))
    builder.Connect(state, state_logger.get_input_port())

    if meshcat is not None:
        MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat, MeshcatVisualizerParams(publish_period=1.0 / scenario.log.replay_rate)
        )
    diagram = builder.Build()
    return WalkingDiagram(diagram, plant, scene_graph, controller, actuator, passive, hat, feet, state_logger,
                          loggers, x0)

