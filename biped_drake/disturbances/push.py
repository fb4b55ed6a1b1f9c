"""The push: a force on a body for a while, started at a time or at a gait event.

`Push` is the scenario's `!Push` item and its checks; `Push.add_to_diagram` adds all the
scenario's pushes as one `PushDisturbance` system named "push", whose spatial forces the
package's `add_to_diagram` multiplexes into the plant. `push_arrows` and
`draw_push_arrows` show the pushes in a Meshcat replay.
"""

import dataclasses
from typing import List, Optional

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import Cylinder, MeshcatCone, Rgba
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import model
from biped_drake.errors import ConfigError, require

# s: a push acts on the plant steps at t with start <= t < start + duration; plant step
# times k·h carry rounding errors, so both edges are moved back by far less than a step
# and far more than the rounding, and a 0.1 s push acts on exactly 0.1/h steps.
TIME_TOLERANCE = 1e-9
ARROW_SCALE = 0.002  # m/N: a 300 N push is drawn 0.6 m long
ARROW_RGBA = Rgba(0.9, 0.1, 0.1, 1.0)


@dataclasses.dataclass
class Push:
    """A force on a body for a while, started at a time or at a gait event."""

    body: str = "pelvis"  # segment name
    force: List[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # N, world, at the body origin
    duration: float = 0.1  # s
    start_time: Optional[float] = None  # s; or, instead, a gait event:
    cycle: Optional[int] = None  # the leg's heel strike that starts its cycle, counted from 1
    percent: float = 0.0  # % of that cycle, by the leg's gait phase
    leg: str = "right"

    def check(self, where):
        """Raises ConfigError naming the first field of this push (at `where`) out of bounds."""
        require(self.body in model.SEGMENT_NAMES,
                f"{where}.body: unknown body {self.body!r}; known: {', '.join(model.SEGMENT_NAMES)}")
        require(len(self.force) == 3, f"{where}.force needs 3 components (N, world), got {len(self.force)}")
        require(any(self.force), f"{where}.force is zero: a push needs a force (N, world)")
        require(self.duration > 0, f"{where}.duration must be > 0 s, got {self.duration}")
        require((self.start_time is None) != (self.cycle is None),
                f"{where}: give either start_time (s) or cycle and percent (a gait event), not both or neither")
        require(self.start_time is None or self.start_time >= 0,
                f"{where}.start_time must be >= 0 s, got {self.start_time}")
        require(self.cycle is None or self.cycle >= 1, f"{where}.cycle must be >= 1, got {self.cycle}")
        require(0 <= self.percent < 100, f"{where}.percent must be in [0, 100), got {self.percent}")
        require(self.leg in model.SIDES, f"{where}.leg must be 'right' or 'left', got {self.leg!r}")

    @staticmethod
    def add_to_diagram(builder, plant, pushes, ports):
        """Adds `pushes` to `builder` as one PushDisturbance named "push" and returns it;
        a push at a gait event reads `ports`' "heel_strikes" and "phase"."""
        push = builder.AddNamedSystem("push", PushDisturbance(plant, pushes))
        if push.needs_gait_phase:
            if "heel_strikes" not in ports or "phase" not in ports:
                raise ConfigError("disturbances: a push at a gait event (cycle, percent) needs the gait phase "
                                  "estimator's heel_strikes and phase outputs")
            builder.Connect(ports["heel_strikes"], push.GetInputPort("heel_strikes"))
            builder.Connect(ports["phase"], push.GetInputPort("phase"))
        return push


@dataclasses.dataclass(frozen=True)
class PushTable:
    """The pushes as arrays, one row per push."""

    forces: np.ndarray  # (n, 3) N, world
    durations: np.ndarray  # (n,) s
    start_times: np.ndarray  # (n,) s; inf for a push started by a gait event
    legs: np.ndarray  # (n,) int: 0 right, 1 left (model.SIDES)
    cycles: np.ndarray  # (n,) the heel strike that starts the cycle, from 1; 0 for a time start
    percents: np.ndarray  # (n,) % of that cycle

    @staticmethod
    def from_config(pushes):
        return PushTable(
            forces=np.array([p.force for p in pushes], float).reshape(-1, 3),
            durations=np.array([p.duration for p in pushes], float),
            start_times=np.array([np.inf if p.start_time is None else p.start_time for p in pushes], float),
            legs=np.array([model.SIDES.index(p.leg) for p in pushes], int),
            cycles=np.array([0 if p.cycle is None else p.cycle for p in pushes], int),
            percents=np.array([p.percent for p in pushes], float),
        )


def gait_event_reached(heel_strikes, phase, table: PushTable):
    """Per push, whether its leg has reached its gait event: the leg's heel-strike count
    is past `cycle`, or equals it with the phase (%) at `percent` or beyond. A leg that
    strikes again before its phase reaches `percent` still triggers the push."""
    count, pct = np.asarray(heel_strikes)[table.legs], np.asarray(phase)[table.legs]
    return (table.cycles > 0) & ((count > table.cycles) | ((count == table.cycles) & (pct >= table.percents)))


def push_start_time(t, starts, reached):
    """The pushes' start times (s): `starts` (inf: not started yet), with the ones not yet
    started whose gait event is `reached` starting at t."""
    return np.where(np.isinf(starts) & reached, t, starts)


def push_active(t, starts, durations):
    """Per push, whether it acts at time t (s): start <= t < start + duration."""
    return (t >= starts - TIME_TOLERANCE) & (t < starts + durations - TIME_TOLERANCE)


def push_force_at(t, starts, table: PushTable):
    """The total push force (N, world) at time t on all bodies, for start times `starts`."""
    return table.forces[push_active(t, starts, table.durations)].sum(axis=0)


class PushDisturbance(LeafSystem):
    """Forces on named bodies at their origins, each for its duration from its start.

    .. pydrake_system::

        name: PushDisturbance
        input_ports:
        - heel_strikes
        - phase
        output_ports:
        - spatial_forces
        - push_force

    ``heel_strikes``: 2 counts, the right then the left leg's heel strikes so far.
    ``phase``: 2 numbers, % of each leg's current gait cycle (right, left). Both are read
    only while a push waits for its gait event; time-started pushes need neither
    connected. ``spatial_forces``: an ExternallyAppliedSpatialForce per acting push, for
    the plant's ``applied_spatial_force`` port. ``push_force``: 3 numbers, the total
    push force (N, world).

    The start times are discrete state (s; inf until a gait event starts the push). While
    a push waits, an event at every plant step reads the inputs and, once the event is
    reached, latches the next step as its start: a push triggers once, lasts its duration
    from there, and never again. The outputs read time and state only, not the inputs: a
    gait phase estimated from the plant's contact results would otherwise close an
    algebraic loop through the plant's applied_spatial_force input.
    """

    def __init__(self, plant, pushes):
        super().__init__()
        self._table = PushTable.from_config(pushes)
        self._gait = self._table.cycles > 0
        # One fixed force per push: the output picks the acting ones.
        self._applied = []
        for push in pushes:
            applied = ExternallyAppliedSpatialForce()
            applied.body_index = plant.GetBodyByName(push.body).index()
            applied.p_BoBq_B = np.zeros(3)
            applied.F_Bq_W = SpatialForce(np.zeros(3), np.array(push.force, float))
            self._applied.append(applied)
        self._heel_strikes_port = self.DeclareVectorInputPort("heel_strikes", len(model.SIDES))
        self._phase_port = self.DeclareVectorInputPort("phase", len(model.SIDES))
        self._starts = self.DeclareDiscreteState(self._table.start_times)
        self._period = plant.time_step()
        if self._gait.any():
            self.DeclarePeriodicDiscreteUpdateEvent(self._period, 0.0, self._latch)
        tickets = {self.time_ticket(), self.xd_ticket()}
        self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
            self._calc_spatial_forces, prerequisites_of_calc=tickets,
        )
        self.DeclareVectorOutputPort("push_force", 3, self._calc_push_force, prerequisites_of_calc=tickets)

    @property
    def needs_gait_phase(self):
        """Whether a push waits for a gait event (its inputs must then be connected)."""
        return bool(self._gait.any())

    def start_times(self, context):
        """Each push's start time (s) in this system's `context`; inf for one not started."""
        return context.get_discrete_state(self._starts).get_value().copy()

    def _latch(self, context, discrete_state):
        starts = context.get_discrete_state(self._starts).get_value()
        if not np.isinf(starts[self._gait]).any():
            return EventStatus.DidNothing()
        reached = gait_event_reached(self._heel_strikes_port.Eval(context), self._phase_port.Eval(context),
                                     self._table)
        # The plant step at this time reads the outputs before this update: the push acts from the next.
        discrete_state.set_value(self._starts, push_start_time(context.get_time() + self._period, starts, reached))
        return EventStatus.Succeeded()

    def _calc_spatial_forces(self, context, output):
        starts = context.get_discrete_state(self._starts).get_value()
        active = push_active(context.get_time(), starts, self._table.durations)
        output.set_value([applied for applied, on in zip(self._applied, active) if on])

    def _calc_push_force(self, context, output):
        starts = context.get_discrete_state(self._starts).get_value()
        output.SetFromVector(push_force_at(context.get_time(), starts, self._table))


# ---------------------------------------------------------------- replay


@dataclasses.dataclass
class PushArrows:
    """The push to draw at each replay frame."""

    t: np.ndarray  # (F,) s, the frame times
    push: np.ndarray  # (F,) int: index of the push drawn (in the scenario's pushes), -1 for none
    start: np.ndarray  # (F, 3) m, world: the arrow's tail; its head touches the pushed body's origin
    force: np.ndarray  # (F, 3) N, world
    scale: float  # m/N, the arrow's length per newton


def push_arrows(log, pushes, *, frame_rate, scale=ARROW_SCALE, sdf_path=None) -> PushArrows:
    """Per replay frame (`frame_rate` frames/s over the log), the push acting at the last
    log sample at or before it, from the log's `push_force` (absent: no push) and q.

    The log holds the total push force only: a frame shows the push whose force is
    nearest to it, which is exact while pushes do not overlap."""
    t = np.arange(0.0, log["t"][-1] + 0.5 / frame_rate, 1.0 / frame_rate)
    sample = np.searchsorted(log["t"], t + TIME_TOLERANCE, side="right") - 1
    force = np.asarray(log["push_force"])[sample] if "push_force" in log else np.zeros((len(t), 3))
    on = np.linalg.norm(force, axis=1) > 0
    which = np.full(len(t), -1)
    start = np.zeros((len(t), 3))
    if on.any():
        forces = np.array([p.force for p in pushes], float)
        which[on] = np.argmin(np.linalg.norm(force[on, None, :] - forces[None], axis=2), axis=1)
        _, origins = model.replay_points(np.asarray(log["q"])[sample[on]], sdf_path)
        bodies = [pushes[i].body for i in which[on]]
        tips = np.array([origins[body][k] for k, body in enumerate(bodies)])
        start[on] = tips - scale * force[on]
    return PushArrows(t, which, start, force, scale)


def draw_push_arrows(meshcat, arrows: PushArrows, *, path="/disturbances/push", rgba=ARROW_RGBA):
    """Draws an arrow per push at `path`/<index>, visible in the recording only while
    that push acts. Call while `meshcat` records (between StartRecording and
    StopRecording): Meshcat keeps timed values only then."""
    radius = 0.015
    for i in np.unique(arrows.push[arrows.push >= 0]):
        frames = np.flatnonzero(arrows.push == i)
        length = arrows.scale * np.linalg.norm(arrows.force[frames[0]])
        head = min(0.1, 0.5 * length)
        arrow = f"{path}/{i}"
        meshcat.SetObject(f"{arrow}/shaft", Cylinder(radius, length - head), rgba)
        meshcat.SetTransform(f"{arrow}/shaft", RigidTransform([0.0, 0.0, 0.5 * (length - head)]))
        # The cone's apex is at its origin and it opens along +z: turned over, at the tip.
        meshcat.SetObject(f"{arrow}/head", MeshcatCone(head, 2.5 * radius, 2.5 * radius), rgba)
        meshcat.SetTransform(f"{arrow}/head", RigidTransform(RotationMatrix.MakeXRotation(np.pi), [0.0, 0.0, length]))
        meshcat.SetProperty(arrow, "visible", False)
        shown = arrows.push == i
        changes = np.flatnonzero(np.diff(np.r_[False, shown]))
        for k in np.union1d([0], changes):
            meshcat.SetProperty(arrow, "visible", bool(shown[k]), arrows.t[k])
        for k in frames:
            X_WA = RigidTransform(RotationMatrix.MakeFromOneVector(arrows.force[k], 2), arrows.start[k])
            meshcat.SetTransform(arrow, X_WA, arrows.t[k])
