"""What a controller senses: the state, late and noisy if the scenario says so, and the
kinematics of that state (body poses and velocities, the whole-body centre of mass).

A controller's `state` input comes through a `StateSensor`: `controller.sensor_delay`
(a whole number of plant steps; reflex models use 5-20 ms neural delays) and
`controller.sensor_noise` (normal, of a given SD per position and velocity entry, none on
the pelvis quaternion, which must stay a unit quaternion). The noise of plant step k is
drawn from a generator seeded by (seed, k), so the same scenario senses the same noise.
"""

import numpy as np
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem


def step_noise(step, *, seed, sd):
    """(len(sd),) the normal noise of plant step `step`: SD `sd` per entry, the same for
    the same (seed, step)."""
    return np.asarray(sd) * np.random.default_rng([int(seed), int(step)]).standard_normal(len(sd))


def noise_sd(plant, position, velocity):
    """(nq + nv,) the noise SD of each state entry: `position` on q but the pelvis
    quaternion, `velocity` on v."""
    names = plant.GetPositionNames(add_model_instance_prefix=False)
    q_sd = np.array([0.0 if name.startswith("pelvis_q") else position for name in names])
    return np.concatenate([q_sd, np.full(plant.num_velocities(), velocity)])


class StateSensor(LeafSystem):
    """The plant's state as a controller senses it.

    .. pydrake_system::

        name: StateSensor
        input_ports:
        - state
        output_ports:
        - sensed_state

    ``sensed_state`` = [q; v] of `delay_steps` plant steps ago (the initial state before
    the walk has lasted that long), plus `step_noise` of the step it was sampled at.
    """

    def __init__(self, plant, initial_state, *, delay_steps=0, sd=None, seed=0):
        super().__init__()
        nx = plant.num_positions() + plant.num_velocities()
        self._h = plant.time_step()
        self._nx, self._seed = nx, seed
        self._sd = np.zeros(nx) if sd is None else np.asarray(sd, float)
        self._state = self.DeclareVectorInputPort("state", nx)
        if delay_steps == 0:
            self.DeclareVectorOutputPort("sensed_state", nx, self._calc_now,
                                         prerequisites_of_calc={self._state.ticket(), self.time_ticket()})
            return
        # A buffer of the last samples, oldest first: each plant step shifts one in.
        self._buffer = self.DeclareDiscreteState(BasicVector(np.tile(initial_state, delay_steps)))
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._sample)
        self.DeclareVectorOutputPort("sensed_state", nx, self._calc_delayed,
                                     prerequisites_of_calc={self.xd_ticket()})

    def fill(self, context, x):
        """Sets the delay's buffer to the state `x` (a reset: the walk starts at `x`)."""
        if self._nx and hasattr(self, "_buffer"):
            context.get_mutable_discrete_state(self._buffer).set_value(np.tile(x, len(
                context.get_discrete_state(self._buffer).get_value()) // self._nx))

    def _noisy(self, x, t):
        if not self._sd.any():
            return x
        return x + step_noise(round(t / self._h), seed=self._seed, sd=self._sd)

    def _calc_now(self, context, output):
        output.SetFromVector(self._noisy(self._state.Eval(context), context.get_time()))

    def _sample(self, context, discrete_state):
        buffer = context.get_discrete_state(self._buffer).get_value()
        sample = self._noisy(self._state.Eval(context), context.get_time())
        discrete_state.get_mutable_vector(self._buffer).set_value(np.concatenate([buffer[self._nx:], sample]))
        return EventStatus.Succeeded()

    def _calc_delayed(self, context, output):
        output.SetFromVector(context.get_discrete_state(self._buffer).get_value()[: self._nx])


class Kinematics(LeafSystem):
    """The body's kinematics from a state, for controllers: what they would otherwise get
    from a plant context of their own, computed from the state they sense (so a delayed or
    noisy state gives delayed, noisy poses).

    .. pydrake_system::

        name: Kinematics
        input_ports:
        - state
        output_ports:
        - body_poses
        - body_spatial_velocities
        - center_of_mass

    ``body_poses``, ``body_spatial_velocities``: as the plant's ports of those names
    (lists by BodyIndex, world). ``center_of_mass``: [position (m); velocity (m/s)],
    world, payloads included.
    """

    def __init__(self, plant):
        super().__init__()
        self._plant = plant
        self._context = plant.CreateDefaultContext()  # this system's own: a controller needs none
        self._bodies = [plant.get_body(BodyIndex(i)) for i in range(plant.num_bodies())]
        self._x = None  # the state the context holds now
        self._state = self.DeclareVectorInputPort("state", plant.num_positions() + plant.num_velocities())
        depends = {self._state.ticket()}
        poses = plant.get_body_poses_output_port().Allocate()
        velocities = plant.get_body_spatial_velocities_output_port().Allocate()
        self.DeclareAbstractOutputPort("body_poses", poses.Clone, self._calc_poses, prerequisites_of_calc=depends)
        self.DeclareAbstractOutputPort("body_spatial_velocities", velocities.Clone, self._calc_velocities,
                                       prerequisites_of_calc=depends)
        self.DeclareVectorOutputPort("center_of_mass", 6, self._calc_com, prerequisites_of_calc=depends)

    def _plant_context(self, context):
        x = self._state.Eval(context)
        if self._x is None or not np.array_equal(x, self._x):
            self._plant.SetPositionsAndVelocities(self._context, x)
            self._x = x.copy()
        return self._context

    def _calc_poses(self, context, output):
        ctx = self._plant_context(context)
        output.set_value([body.EvalPoseInWorld(ctx) for body in self._bodies])

    def _calc_velocities(self, context, output):
        ctx = self._plant_context(context)
        output.set_value([body.EvalSpatialVelocityInWorld(ctx) for body in self._bodies])

    def _calc_com(self, context, output):
        ctx = self._plant_context(context)
        output.SetFromVector(np.concatenate([
            self._plant.CalcCenterOfMassPositionInWorld(ctx),
            self._plant.CalcCenterOfMassTranslationalVelocityInWorld(ctx),
        ]))
