"""Gait events and phase while the walk runs, from the feet's vertical contact forces.

The one definition of the events, shared with the offline analysis (`gait_cycles.py`,
`gait_metrics.py`):

- A foot's contact begins once its vertical contact force has stayed above `on_N`, and
  ends once it has stayed below `off_N`, for `min_duration_s` (hysteresis and a debounce,
  `contact_update`). The event is dated at the first sample of that run, not at the
  sample that confirms it, so the debounce delays no event time. The first sample only
  sets the starting state: a foot loaded from the start has not struck.
- A heel strike is the beginning of a contact; a toe-off its end.
- Stride length of a foot: how far its ankle (the foot body's frame origin) moved along
  world x between two successive heel strikes of that foot (m). Cycle time of a leg: the
  time between them (s). Step length at a foot's heel strike: that foot's ankle x minus
  the other foot's (m). Positions are taken at the event's time.

Every per-foot quantity is a pair ordered as `model.FOOT_NAMES`: right, then left.

The events depend on the samples they are computed from. The GaitPhaseEstimator agrees
with `gait_cycles.py` and `gait_metrics.analyze` on the log sample for sample when it samples what
the log samples: `update_period = 1 / scenario.log.sample_rate` (its default is the
default log's period).
"""

import dataclasses
import math

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import model
from biped_drake.config import LogConfig

# The largest float below 100: where the phase waits when a cycle outlasts the last one,
# so that phase / 100 stays below 1 (a `% 1.0` of it never wraps to 0 before the strike).
PHASE_MAX_PERCENT = float(np.nextafter(100.0, 0.0))

# s: sample times are multiples or sums of a period, so a run of 5 samples 5 ms apart may
# last 0.0249999... s; a run is long enough when it falls short of min_duration_s by less.
_TIME_TOLERANCE_S = 1e-9

_Z = 2  # the vertical (world z) component of an xyz force


@dataclasses.dataclass(frozen=True)
class ContactThresholds:
    """When a foot's contact begins and ends, from its vertical contact force."""

    on_N: float = 20.0  # N: contact begins once the force has stayed above this ...
    off_N: float = 5.0  # N: ... and ends once it has stayed below this ...
    # s: ... for this long. Measured on the default walk logged at its 2.5 ms plant step
    # (100 s; every case is in its first 10 s): the right swing foot's toe scuffs the floor
    # for one step (2.5 ms, 0.9-1.5 kN) 65-68 ms after its toe-off, four times, and the
    # left stance foot lifts for one or two steps (<= 5 ms) 127-135 ms after a strike,
    # twice; at the 5 ms log they are runs of one or two samples (<= 5 ms from first to
    # last); with the HAT's forward_kv halved the toe scuffs every stride, again one step,
    # 78-85 ms after toe-off. Real phases last far longer: stance >= 0.98 s, swing >= 0.72 s.
    # 25 ms is 5 times the longest false run, and well below the 65 ms from a toe-off to
    # its scuff: with a debounce longer than that the scuff would break the toe-off's run,
    # and the toe-off would be dated after the scuff.
    min_duration_s: float = 0.025

    def __post_init__(self):
        if not 0.0 <= self.off_N <= self.on_N:
            raise ValueError(f"need 0 <= off_N <= on_N, got off_N={self.off_N}, on_N={self.on_N}")
        if not 0.0 <= self.min_duration_s < math.inf:
            raise ValueError(f"min_duration_s must be finite and >= 0, got {self.min_duration_s}")


def starts_loaded(fz, thresholds: ContactThresholds):
    """The contact flag of a foot at its first sample, whose vertical force is fz (N): in
    contact if it is above `on_N` (no debounce: nothing came before it)."""
    return fz > thresholds.on_N


def contact_update(loaded, pending_since, fz, t, thresholds: ContactThresholds):
    """One foot's contact state after its sample at time t (s) with vertical force fz (N).

    The state is `loaded`, the contact flag, and `pending_since`, when the force began to
    meet the condition for the flag to change (below `off_N` while loaded, above `on_N`
    while not; s), NaN while it does not meet it. The flag changes at the sample where the
    condition has held for `min_duration_s`.

    Returns (loaded, pending_since, onset), Python scalars: onset is, at the sample that
    changes the flag, the time its condition began (the event's time); NaN otherwise.
    Scalars only: the estimator calls this at every update (arrays go foot by foot).
    """
    if (fz < thresholds.off_N) if loaded else (fz > thresholds.on_N):
        since = t if math.isnan(pending_since) else pending_since
        if t - since >= thresholds.min_duration_s - _TIME_TOLERANCE_S:
            return not loaded, math.nan, since
        return loaded, since, math.nan
    return loaded, math.nan, math.nan


@dataclasses.dataclass(frozen=True)
class GaitEvents:
    """What the estimator holds per foot: each field a (2,) array, right then left.

    The names of the fields that are also GaitPhaseEstimator output ports are its port
    names. Times of events not yet seen are 0 (`heel_strikes` tells them apart).
    """

    contact: np.ndarray  # 1.0 in contact, 0.0 not: the flag, which changes once confirmed
    pending_since: np.ndarray  # s, `contact_update`'s: when a pending change began, or NaN
    pending_ankle_x: np.ndarray  # m, world x of the ankle at pending_since
    pending_step_length: np.ndarray  # m, the ankle x minus the other foot's at pending_since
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
        pending_since=np.full_like(zero, np.nan),
        pending_ankle_x=zero,
        pending_step_length=zero,
        heel_strikes=zero,
        last_heel_strike_time=zero,
        last_toe_off_time=zero,
        strike_ankle_x=zero,
        stride_length=zero,
        step_length=zero,
        cycle_time=np.full_like(zero, nominal_cycle_time),
    )


def gait_update(previous: GaitEvents, *, t, force_z, ankle_x, thresholds: ContactThresholds) -> GaitEvents:
    """The record after the sample at time t (s) with vertical foot forces `force_z` ((2,),
    N) and the ankles at world x `ankle_x` ((2,), m).

    Each foot's contact state moves on by `contact_update`. Where a pending change begins,
    the ankle x and the step length (ankle x minus the other foot's) are kept for it. A
    foot whose contact begins strikes at the change's onset time: its count, strike time
    and strike ankle x (the one kept at the onset) update, its step length becomes the one
    kept, and from its second strike on its stride length and cycle time are the ankle's
    travel and the time since its last strike. A foot whose contact ends has its toe-off
    time set to the onset. Nothing else changes. `ankle_x` is read only where a pending
    change begins at t.
    """
    states = zip(previous.contact.tolist(), previous.pending_since.tolist(), np.asarray(force_z).tolist())
    feet = [contact_update(c > 0.5, p, f, t, thresholds) for c, p, f in states]
    loaded = np.array([foot[0] for foot in feet])
    pending_since = np.array([foot[1] for foot in feet])
    onset = np.array([foot[2] for foot in feet])
    ankle_x = np.asarray(ankle_x, dtype=float)
    # A change pending from this sample on, or one that began and was confirmed at it
    # (min_duration_s = 0): the positions are the current ones. The other foot of a pair is
    # the pair reversed.
    begins = (pending_since == t) | (onset == t)
    at_onset_x = np.where(begins, ankle_x, previous.pending_ankle_x)
    at_onset_step = np.where(begins, ankle_x - ankle_x[::-1], previous.pending_step_length)
    changed = ~np.isnan(onset)
    strike = changed & loaded
    off = changed & ~loaded
    measured = strike & (previous.heel_strikes > 0)
    return GaitEvents(
        contact=loaded.astype(float),
        pending_since=pending_since,
        pending_ankle_x=at_onset_x,
        pending_step_length=at_onset_step,
        heel_strikes=previous.heel_strikes + strike,
        last_heel_strike_time=np.where(strike, onset, previous.last_heel_strike_time),
        last_toe_off_time=np.where(off, onset, previous.last_toe_off_time),
        strike_ankle_x=np.where(strike, at_onset_x, previous.strike_ankle_x),
        stride_length=np.where(measured, at_onset_x - previous.strike_ankle_x, previous.stride_length),
        step_length=np.where(strike, at_onset_step, previous.step_length),
        cycle_time=np.where(measured, onset - previous.last_heel_strike_time, previous.cycle_time),
    )


def phase_percent(t, *, heel_strikes, last_heel_strike_time, cycle_time):
    """Each leg's phase at time t (s), in % of its cycle: 0 at its last heel strike,
    100·(t − t_strike)/cycle_time, held at PHASE_MAX_PERCENT (just under 100) until the next
    strike, and 0 before the first. Arguments as the GaitEvents fields. A strike is known
    once confirmed (`min_duration_s` after it), so the phase then drops from its hold to
    100·min_duration_s/cycle_time."""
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
        loaded=[starts_loaded(f, thresholds) for f in force_z[0]], nominal_cycle_time=nominal_cycle_time
    )
    rows = []
    for tk, fz, x in zip(np.asarray(t, dtype=float).tolist(), force_z, ankle_x):
        events = gait_update(events, t=tk, force_z=fz, ankle_x=x, thresholds=thresholds)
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

# s: the default log's sample period, at which the estimator sees the samples that
# `gait_metrics.analyze` sees in a log of the shipped scenario.
DEFAULT_UPDATE_PERIOD = 1.0 / LogConfig().sample_rate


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
      bodies ``right_foot`` and ``left_foot``) at the onsets of contact changes.

    Outputs: every one has 2 entries, right then left.

    - ``contact``: 1.0 while the foot is in contact, 0.0 otherwise; it changes once a
      change is confirmed, `thresholds.min_duration_s` after the event's time.
    - ``phase``: % of the leg's current cycle: 0 at its last heel strike, then
      100·(t − last_heel_strike_time)/cycle_time, held just under 100
      (`PHASE_MAX_PERCENT`) until the next strike is confirmed; 0 before the first strike.
    - ``heel_strikes``: number of heel strikes so far (each counted once confirmed).
    - ``last_heel_strike_time``, ``last_toe_off_time``: s, the events' onsets; 0 before
      the first such event.
    - ``stride_length``: m, the ankle's x travel over the leg's last complete cycle; 0
      before one is complete.
    - ``step_length``: m, at the foot's last heel strike its ankle x minus the other
      foot's; 0 before its first strike.
    - ``cycle_time``: s, the duration of the leg's last complete cycle;
      `nominal_cycle_time` before one is complete.

    The inputs are sampled by one periodic discrete update every `update_period` s,
    starting at t = 0. To agree with `gait_metrics.analyze` on a run's log sample for sample,
    pass the log's period, ``update_period=1.0 / scenario.log.sample_rate``: the update at
    a log sample's time then reads the state and forces that the log records at it. The
    default, DEFAULT_UPDATE_PERIOD, is that of the shipped scenario (5 ms). The outputs
    come from the state and time only (no direct feedthrough), so a controller can feed
    them back into the plant without an algebraic loop; they show an update from the next
    step on, like any discrete state. At initialization (the Simulator's `Initialize`) the
    contact flags are set from the initial forces (`starts_loaded`) without counting a
    strike, as the offline functions treat the first sample; a context that is not
    initialized starts with both feet out of contact.
    """

    def __init__(self, plant, *, thresholds=ContactThresholds(), nominal_cycle_time=1.85,
                 update_period=DEFAULT_UPDATE_PERIOD):
        super().__init__()
        if not update_period > 0.0:
            raise ValueError(f"update_period must be positive, got {update_period}")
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
        loaded = [starts_loaded(forces[i], self._thresholds) for i in self._fz_indices]
        discrete_state.set_value(self._groups["contact"], np.array(loaded, dtype=float))
        return EventStatus.Succeeded()

    def _update(self, context, discrete_state):
        # This runs at every update: Python scalars, as numpy calls on 2-vectors cost more.
        groups, t = self._groups, context.get_time()
        was = context.get_discrete_state(groups["contact"]).get_value().tolist()
        pending = context.get_discrete_state(groups["pending_since"]).get_value().tolist()
        forces = self._forces_port.Eval(context).tolist()
        for w, p, i in zip(was, pending, self._fz_indices):
            loaded, since, _ = contact_update(w > 0.5, p, forces[i], t, self._thresholds)
            if loaded != (w > 0.5) or not (since == p or (math.isnan(since) and math.isnan(p))):
                break
        else:
            # No foot's state changed; discrete_state holds the current values on entry.
            return EventStatus.DidNothing()
        # A pending change began, ended or was confirmed (a few per second): only now are
        # the ankles computed.
        plant, ctx = self._plant, self._plant_context
        plant.SetPositionsAndVelocities(ctx, self._state_port.Eval(context))
        ankle_x = [foot.EvalPoseInWorld(ctx).translation()[0] for foot in self._feet]
        previous = GaitEvents(
            **{name: context.get_discrete_state(index).get_value() for name, index in groups.items()}
        )
        events = gait_update(previous, t=t, force_z=[forces[i] for i in self._fz_indices], ankle_x=ankle_x,
                             thresholds=self._thresholds)
        for name, index in groups.items():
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
