"""Gait events and phase while the walk runs, from the feet's vertical contact forces.

The one definition of the events, shared with the offline analysis (`gait.py`):

- A foot is in contact once its vertical contact force rises above `on_N` and until it
  falls below `off_N` (hysteresis, `contact_update`). The first sample only sets the
  starting state: a foot loaded from the start has not struck.
- A heel strike is the sample at which contact begins; a toe-off the one at which it ends.
- Stride length of a foot: how far its ankle (the foot body's frame origin) moved along
  world x between two successive heel strikes of that foot (m). Cycle time of a leg: the
  time between them (s). Step length at a foot's heel strike: that foot's ankle x minus
  the other foot's (m).

Every per-foot quantity is a pair ordered as `model.FOOT_NAMES`: right, then left.

The events depend on the sampling: a touch or a lift that lasts one plant step counts. In
the default 10 s walk sampled at its 2.5 ms step (measured when this was written), the
right swing foot's toe scuffs the floor for one step every other stride and the left
stance foot lifts for a step or two after some strikes; each is a strike by this
definition (7 of 18 strikes), and a 5 ms log sees some of them. With `update_period`
equal to the log's period the GaitPhaseEstimator samples what the log samples, and then
agrees with `gait.py` on the log sample for sample.
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import model

# The largest float below 100: where the phase waits when a cycle outlasts the last one,
# so that phase / 100 stays below 1 (a `% 1.0` of it never wraps to 0 before the strike).
PHASE_MAX_PERCENT = float(np.nextafter(100.0, 0.0))

_Z = 2  # the vertical (world z) component of an xyz force


@dataclasses.dataclass(frozen=True)
class ContactThresholds:
    """Hysteresis thresholds on a foot's vertical contact force."""

    on_N: float = 20.0  # N: contact begins when the force rises above this
    off_N: float = 5.0  # N: contact ends when the force falls below this

    def __post_init__(self):
        if not 0.0 <= self.off_N <= self.on_N:
            raise ValueError(f"need 0 <= off_N <= on_N, got off_N={self.off_N}, on_N={self.on_N}")


def contact_update(loaded, fz, thresholds: ContactThresholds):
    """The contact flag after one sample: `loaded` the flag before it, `fz` the vertical
    force (N). Elementwise on arrays (then `loaded` a bool array).

    `contact_update(False, fz0, thresholds)` is the starting flag of a first sample fz0.
    """
    return (fz > thresholds.on_N) | (loaded & (fz >= thresholds.off_N))


@dataclasses.dataclass(frozen=True)
class GaitEvents:
    """What the estimator holds per foot: each field a (2,) array, right then left.

    The names of the fields that are also GaitPhaseEstimator output ports are its port
    names. Times of events not yet seen are 0 (`heel_strikes` tells them apart).
    """

    contact: np.ndarray  # 1.0 in contact, 0.0 not
    heel_strikes: np.ndarray  # count since the start
    last_heel_strike_time: np.ndarray  # s
    last_toe_off_time: np.ndarray  # s
    strike_ankle_x: np.ndarray  # m, world x of the ankle at the last heel strike
    stride_length: np.ndarray  # m, 0 before the second heel strike
    step_length: np.ndarray  # m, 0 before the first heel strike
    cycle_time: np.ndarray  # s, the nominal one before the second heel strike


def initial_gait_events(*, loaded, nominal_cycle_time):
    """The record before any event: `loaded` the (2,) starting contact flags; the cycle
    time (s) starts at `nominal_cycle_time`."""
    zero = np.zeros(len(model.FOOT_NAMES))
    return GaitEvents(
        contact=np.asarray(loaded, dtype=float),
        heel_strikes=zero,
        last_heel_strike_time=zero,
        last_toe_off_time=zero,
        strike_ankle_x=zero,
        stride_length=zero,
        step_length=zero,
        cycle_time=np.full_like(zero, nominal_cycle_time),
    )


def gait_update(previous: GaitEvents, *, t, loaded, ankle_x) -> GaitEvents:
    """The record after the sample at time t (s) whose contact flags (`contact_update`'s,
    (2,) bool) are `loaded`, with the ankles at world x `ankle_x` ((2,), m).

    A foot whose flag rises strikes: its count, strike time and strike ankle x update, its
    step length is its ankle x minus the other foot's, and from its second strike on, its
    stride length and cycle time are the ankle's travel and the time since its last strike.
    A foot whose flag falls has its toe-off time set. Nothing else changes.
    """
    loaded = np.asarray(loaded, dtype=bool)
    ankle_x = np.asarray(ankle_x, dtype=float)
    was = previous.contact > 0.5
    strike = loaded & ~was
    off = was & ~loaded
    measured = strike & (previous.heel_strikes > 0)
    return GaitEvents(
        contact=loaded.astype(float),
        heel_strikes=previous.heel_strikes + strike,
        last_heel_strike_time=np.where(strike, t, previous.last_heel_strike_time),
        last_toe_off_time=np.where(off, t, previous.last_toe_off_time),
        strike_ankle_x=np.where(strike, ankle_x, previous.strike_ankle_x),
        stride_length=np.where(measured, ankle_x - previous.strike_ankle_x, previous.stride_length),
        # The other foot of a pair is the pair reversed.
        step_length=np.where(strike, ankle_x - ankle_x[::-1], previous.step_length),
        cycle_time=np.where(measured, t - previous.last_heel_strike_time, previous.cycle_time),
    )


def phase_percent(t, *, heel_strikes, last_heel_strike_time, cycle_time):
    """Each leg's phase at time t (s), in % of its cycle: 0 at its last heel strike,
    100·(t − t_strike)/cycle_time, held at PHASE_MAX_PERCENT (just under 100) until the next
    strike, and 0 before the first. Arguments as the GaitEvents fields."""
    phase = 100.0 * (t - last_heel_strike_time) / cycle_time
    return np.where(heel_strikes > 0, np.clip(phase, 0.0, PHASE_MAX_PERCENT), 0.0)


def track_gait(t, force_z, ankle_x, *, thresholds=ContactThresholds(), nominal_cycle_time=1.85):
    """GaitPhaseEstimator over a log, sample by sample: t (n,) s, force_z (n, 2) vertical
    foot forces (N), ankle_x (n, 2) ankle world x (m), columns right, left.

    Returns {name: (n, 2) array} for every GaitEvents field and "phase": row k holds the
    record just after sample k (the phase at t[k]). The system's outputs at t[k] are row
    k - 1 (its update at t[k] is seen from the next step on), with the phase at t[k].
    """
    force_z = np.asarray(force_z, dtype=float)
    events = initial_gait_events(
        loaded=contact_update(False, force_z[0], thresholds), nominal_cycle_time=nominal_cycle_time
    )
    rows = []
    for tk, fz, x in zip(t, force_z, ankle_x):
        loaded = contact_update(events.contact > 0.5, fz, thresholds)
        events = gait_update(events, t=tk, loaded=loaded, ankle_x=x)
        rows.append(events)
    out = {f.name: np.array([getattr(e, f.name) for e in rows]) for f in dataclasses.fields(GaitEvents)}
    out["phase"] = phase_percent(
        np.asarray(t, dtype=float)[:, None],
        heel_strikes=out["heel_strikes"],
        last_heel_strike_time=out["last_heel_strike_time"],
        cycle_time=out["cycle_time"],
    )
    return out


# The output ports that are GaitEvents fields, declared in this order around "phase".
_STATE_OUTPUTS = (
    "heel_strikes",
    "last_heel_strike_time",
    "last_toe_off_time",
    "stride_length",
    "step_length",
    "cycle_time",
)


class GaitPhaseEstimator(LeafSystem):
    """Foot forces and the plant state -> contact, heel strikes, gait phase, stride and
    step lengths and cycle times of each leg, by the definitions of this module.

    .. pydrake_system::

        name: GaitPhaseEstimator
        input_ports:
        - foot_forces
        - state
        output_ports:
        - contact
        - phase
        - heel_strikes
        - last_heel_strike_time
        - last_toe_off_time
        - stride_length
        - step_length
        - cycle_time

    Inputs:

    - ``foot_forces``: 6, the right foot's contact force xyz then the left's (N, world):
      `contact.FootContactForces`'s output. Only the z components are read.
    - ``state``: the plant's [q; v]; it gives the ankles' world x (the frame origins of the
      bodies ``right_foot`` and ``left_foot``) at heel strikes.

    Outputs: every one has 2 entries, right then left.

    - ``contact``: 1.0 while the foot is in contact, 0.0 otherwise.
    - ``phase``: % of the leg's current cycle: 0 at its last heel strike, then
      100·(t − last_heel_strike_time)/cycle_time, held just under 100
      (`PHASE_MAX_PERCENT`) until the next strike; 0 before the first strike.
    - ``heel_strikes``: number of heel strikes so far.
    - ``last_heel_strike_time``, ``last_toe_off_time``: s; 0 before the first such event.
    - ``stride_length``: m, the ankle's x travel over the leg's last complete cycle; 0
      before one is complete.
    - ``step_length``: m, at the foot's last heel strike its ankle x minus the other
      foot's; 0 before its first strike.
    - ``cycle_time``: s, the duration of the leg's last complete cycle;
      `nominal_cycle_time` before one is complete.

    The inputs are sampled by one periodic discrete update every `update_period` s (by
    default the plant's time step), starting at t = 0; an event is timed at the update that
    sees it. The outputs come from the state and time only (no direct feedthrough), so a
    controller can feed them back into the plant without an algebraic loop; they show an
    update from the next step on, like any discrete state. At initialization (the
    Simulator's `Initialize`) the contact flags are set from the initial forces (above
    `on_N`: in contact) without counting a strike, as the offline functions treat the first
    sample; a context that is not initialized starts with both feet out of contact.
    """

    def __init__(self, plant, *, thresholds=ContactThresholds(), nominal_cycle_time=1.85, update_period=None):
        super().__init__()
        if update_period is None:
            update_period = plant.time_step()
        if not update_period > 0.0:
            raise ValueError("update_period must be positive: pass one for a continuous plant")
        if not nominal_cycle_time > 0.0:
            raise ValueError(f"nominal_cycle_time must be positive, got {nominal_cycle_time}")
        self._thresholds = thresholds
        self._plant = plant
        self._feet = [plant.GetBodyByName(name) for name in model.FOOT_NAMES]
        # A scratch plant context, overwritten from the input whenever it is read (it
        # carries nothing from one update to the next).
        self._plant_context = plant.CreateDefaultContext()
        self._forces_port = self.DeclareVectorInputPort("foot_forces", 3 * len(self._feet))
        # Each foot's xyz in turn: where its vertical component sits in foot_forces.
        self._fz_indices = [3 * k + _Z for k in range(len(self._feet))]
        nx = plant.num_positions() + plant.num_velocities()
        self._state_port = self.DeclareVectorInputPort("state", nx)

        initial = initial_gait_events(loaded=np.zeros(len(self._feet), dtype=bool),
                                      nominal_cycle_time=nominal_cycle_time)
        # One discrete state group per GaitEvents field, so that each output is one group.
        self._groups = {
            f.name: self.DeclareDiscreteState(getattr(initial, f.name))
            for f in dataclasses.fields(GaitEvents)
        }
        self.DeclareStateOutputPort("contact", self._groups["contact"])
        phase_inputs = ("heel_strikes", "last_heel_strike_time", "cycle_time")
        self.DeclareVectorOutputPort(
            "phase", len(self._feet), self._calc_phase,
            prerequisites_of_calc={self.time_ticket()}
            | {self.discrete_state_ticket(self._groups[name]) for name in phase_inputs},
        )
        for name in _STATE_OUTPUTS:
            self.DeclareStateOutputPort(name, self._groups[name])

        self.DeclareInitializationDiscreteUpdateEvent(self._initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(update_period, 0.0, self._update)

    def _initialize(self, context, discrete_state):
        forces = self._forces_port.Eval(context)
        loaded = contact_update(False, forces[self._fz_indices], self._thresholds)
        discrete_state.set_value(self._groups["contact"], loaded.astype(float))
        return EventStatus.Succeeded()

    def _update(self, context, discrete_state):
        # This runs at every update: Python scalars, as numpy calls on 2-vectors cost more.
        was = [w > 0.5 for w in context.get_discrete_state().get_value(self._groups["contact"]).tolist()]
        forces = self._forces_port.Eval(context).tolist()
        loaded = [contact_update(w, forces[i], self._thresholds) for w, i in zip(was, self._fz_indices)]
        if loaded == was:
            # discrete_state holds the current values on entry: they stay.
            return EventStatus.DidNothing()
        # A contact change (a few per second): only now are the ankles computed.
        plant, ctx = self._plant, self._plant_context
        plant.SetPositionsAndVelocities(ctx, self._state_port.Eval(context))
        ankle_x = [foot.EvalPoseInWorld(ctx).translation()[0] for foot in self._feet]
        previous = GaitEvents(
            **{name: context.get_discrete_state(index).get_value() for name, index in self._groups.items()}
        )
        events = gait_update(previous, t=context.get_time(), loaded=loaded, ankle_x=ankle_x)
        for name, index in self._groups.items():
            discrete_state.set_value(index, getattr(events, name))
        return EventStatus.Succeeded()

    def _calc_phase(self, context, output):
        groups = self._groups
        output.SetFromVector(
            phase_percent(
                context.get_time(),
                heel_strikes=context.get_discrete_state(groups["heel_strikes"]).get_value(),
                last_heel_strike_time=context.get_discrete_state(groups["last_heel_strike_time"]).get_value(),
                cycle_time=context.get_discrete_state(groups["cycle_time"]).get_value(),
            )
        )
