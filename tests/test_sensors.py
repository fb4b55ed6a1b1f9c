"""What a controller senses: the delayed, noisy state and the centre of mass."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from biped_drake.sensors import Kinematics, StateSensor, noise_sd, step_noise


class Clock(LeafSystem):
    """Every entry of a state-sized vector is the time."""

    def __init__(self, size):
        super().__init__()
        self.DeclareVectorOutputPort("t", size, lambda context, out: out.SetFromVector(
            np.full(size, context.get_time())))


def sensed_after(plant, t, **kwargs):
    builder = DiagramBuilder()
    nx = plant.num_positions() + plant.num_velocities()
    clock = builder.AddSystem(Clock(nx))
    sensor = builder.AddSystem(StateSensor(plant, np.full(nx, -1.0), **kwargs))
    builder.Connect(clock.get_output_port(), sensor.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(t)
    return sensor.get_output_port().Eval(sensor.GetMyContextFromRoot(simulator.get_context()))


def test_no_delay_no_noise_is_the_state(plant):
    np.testing.assert_array_equal(sensed_after(plant, 0.0105), 0.0105)


def test_a_delay_of_d_steps(plant):
    """The plant fixture steps 1 ms: 5 steps of delay see the state 5 ms old, and the
    initial state before the walk has lasted that long."""
    np.testing.assert_allclose(sensed_after(plant, 0.020, delay_steps=5), 0.015, atol=1e-12)
    np.testing.assert_array_equal(sensed_after(plant, 0.003, delay_steps=5), -1.0)


def test_noise_is_the_same_for_the_same_seed_and_none_on_the_quaternion(plant):
    sd = noise_sd(plant, 0.01, 0.1)
    names = plant.GetPositionNames(add_model_instance_prefix=False)
    assert all(sd[i] == 0.0 for i, n in enumerate(names) if n.startswith("pelvis_q"))
    assert sd[names.index("right_knee_q")] == 0.01 and sd[plant.num_positions()] == 0.1
    a = sensed_after(plant, 0.010, sd=sd, seed=3)
    np.testing.assert_array_equal(a, sensed_after(plant, 0.010, sd=sd, seed=3))
    np.testing.assert_allclose(a - 0.010, step_noise(10, seed=3, sd=sd), atol=1e-12)
    assert not np.array_equal(a, sensed_after(plant, 0.010, sd=sd, seed=4))
    noise = np.array([step_noise(k, seed=0, sd=np.ones(3)) for k in range(4000)])
    np.testing.assert_allclose(noise.std(axis=0), 1.0, atol=0.05)  # unit normal


def test_the_kinematics_are_the_plants_at_the_given_state(plant):
    context = plant.CreateDefaultContext()
    plant.GetJointByName("right_knee").set_angle(context, 0.4)
    plant.GetJointByName("right_knee").set_angular_rate(context, 1.2)
    kinematics = Kinematics(plant)
    system_context = kinematics.CreateDefaultContext()
    kinematics.get_input_port().FixValue(system_context, plant.GetPositionsAndVelocities(context))
    np.testing.assert_allclose(kinematics.GetOutputPort("center_of_mass").Eval(system_context), np.concatenate([
        plant.CalcCenterOfMassPositionInWorld(context), plant.CalcCenterOfMassTranslationalVelocityInWorld(context)]))
    shank = plant.GetBodyByName("right_shank")
    X = kinematics.GetOutputPort("body_poses").Eval(system_context)[shank.index()]
    np.testing.assert_array_equal(X.GetAsMatrix4(), shank.EvalPoseInWorld(context).GetAsMatrix4())
    V = kinematics.GetOutputPort("body_spatial_velocities").Eval(system_context)[shank.index()]
    np.testing.assert_array_equal(V.get_coeffs(), shank.EvalSpatialVelocityInWorld(context).get_coeffs())
    assert np.linalg.norm(V.rotational()) > 1.0  # the knee's 1.2 rad/s, not a stale zero
    # A new state on the same system context is seen, not the last one's poses.
    plant.GetJointByName("right_knee").set_angle(context, 0.0)
    kinematics.get_input_port().FixValue(system_context, plant.GetPositionsAndVelocities(context))
    X0 = kinematics.GetOutputPort("body_poses").Eval(system_context)[shank.index()]
    np.testing.assert_array_equal(X0.GetAsMatrix4(), shank.EvalPoseInWorld(context).GetAsMatrix4())


def test_a_controllers_kinematics_come_from_the_delayed_state(walker, scenario):
    """With a sensor delay the body poses a controller reads are as late as its state."""
    import dataclasses

    from biped_drake.diagram import build_diagram

    s = dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, sensor_delay=0.02))
    w = build_diagram(s, controller=PoseReader)
    kinematics = w.diagram.GetSubsystemByName("kinematics")
    sensor = w.diagram.GetSubsystemByName("state_sensor")
    assert kinematics.get_input_port().get_name() == "state"
    connected = {(w.diagram.connection_map()[k]) for k in w.diagram.connection_map()
                 if k[0] is kinematics}
    assert connected == {(sensor, sensor.get_output_port().get_index())}


def test_a_reset_fills_the_delay_with_the_new_state(walker, scenario):
    """A Gym reset puts the walk at a perturbed state: the delayed sensor must show it."""
    import dataclasses

    from biped_drake.diagram import build_diagram

    s = dataclasses.replace(scenario, controller=dataclasses.replace(scenario.controller, sensor_delay=0.02))
    w = build_diagram(s, controller=StateReader)
    context = w.diagram.CreateDefaultContext()
    x0 = walker.initial_state.copy()
    x0[walker.q_index[walker.index("right_knee")]] += 0.1
    w.set_initial_state(context, x0)
    sensor = w.diagram.GetSubsystemByName("state_sensor")
    np.testing.assert_array_equal(sensor.get_output_port().Eval(sensor.GetMyContextFromRoot(context)), x0)


class StateReader(LeafSystem):
    """Reads the (sensed) state; plays the schedule."""

    def __init__(self, walker):
        super().__init__()
        self.DeclareVectorInputPort("state", walker.plant.num_positions() + walker.plant.num_velocities())
        ff = self.DeclareVectorInputPort("feedforward_activation", 2 * walker.n)
        self.DeclareVectorOutputPort("activation", 2 * walker.n, lambda c, o: o.SetFromVector(ff.Eval(c)))


class PoseReader(StateReader):
    """StateReader that also reads the body poses."""

    def __init__(self, walker):
        super().__init__(walker)
        self.DeclareAbstractInputPort("body_poses", walker.plant.get_body_poses_output_port().Allocate())
