"""Open-loop block activation patterns (Skelly & Chizeck 2001, Figure 2).

Each actuator's moment is a sum of blocks (start %, end %, level N·m) over one gait
cycle of `period` seconds, repeated. A leg DOF's pattern is given for the right leg in
its own phase; the left leg plays the same pattern `left_phase_offset` of a cycle later.
Lumbar DOFs play their pattern in the right leg's phase.
"""

import dataclasses
import functools

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

from biped_drake import model


@dataclasses.dataclass(frozen=True)
class BlockTable:
    """The whole schedule as one piecewise-constant table over the cycle phase.

    Row i holds every output's level on [edges[i], edges[i+1]) (fractions of a cycle).
    """

    edges: np.ndarray  # (rows + 1,), from 0 to 1
    levels: np.ndarray  # (rows, 2n) N·m, the n flexors then the n extensors
    period: float  # s


def _joint_blocks(blocks, shift):
    """[(start, end, level)] in cycle fractions, shifted and split at the wrap."""
    out = []
    for b in blocks:
        start = (b.start_percent / 100.0 + shift) % 1.0
        end = (b.end_percent / 100.0 + shift) % 1.0
        if b.end_percent - b.start_percent >= 100.0:
            out.append((0.0, 1.0, b.level))
        elif start <= end:
            out.append((start, end, b.level))
        else:
            out.extend([(start, 1.0, b.level), (0.0, end, b.level)])
    return [blk for blk in out if blk[1] > blk[0]]


def block_table(config, joint_names):
    """Builds the table of `config` (an ActuationConfig) for `joint_names`."""
    columns = []
    for side in ("flexor", "extensor"):
        for joint in joint_names:
            shift = config.left_phase_offset if joint.startswith("left_") else 0.0
            pattern = config.dofs[model.generic_dof(joint)]
            columns.append(_joint_blocks(getattr(pattern, side), shift))
    edges = np.unique(np.concatenate([[0.0, 1.0]] + [[s, e] for col in columns for s, e, _ in col]))
    mids = 0.5 * (edges[:-1] + edges[1:])
    levels = np.zeros((len(mids), len(columns)))
    for j, col in enumerate(columns):
        for start, end, level in col:
            levels[(mids >= start) & (mids < end), j] += level
    return BlockTable(edges, levels, float(config.period))


def activation_at(t, table: BlockTable):
    """Every actuator's moment (N·m) at time t (s) on the schedule's own clock."""
    return table.levels[table_row(t / table.period, table)]


def table_row(phase, table: BlockTable):
    """The row of `table` that plays at `phase` (a fraction of the cycle, wrapped into [0, 1))."""
    row = np.searchsorted(table.edges, phase % 1.0, side="right") - 1
    return min(int(row), len(table.levels) - 1)


class ActivationSchedule(LeafSystem):
    """The schedule's clock -> flexor and extensor moments of every actuated DOF.

    .. pydrake_system::

        name: ActivationSchedule
        input_ports:
        - state
        - phase (driven only)
        output_ports:
        - activation
        - phase

    ``state`` (the plant's [q; v]) is declared so that a feedback controller can take
    this system's place on the same ports; the open-loop schedule does not read it.
    ``activation``: 2n moments (N·m, >= 0), the n flexors then the n extensors.
    ``phase``: the right leg's phase of the pattern, a fraction of the cycle in [0, 1)
    (the left leg plays it `left_phase_offset` later).

    On its own clock (`driven=False`) the phase is t / period: the moments change only at
    block edges, so they are held as discrete state that one periodic event per edge sets,
    and no Python runs on the plant steps in between. A plant step at the very time of an
    edge still sees the moments before it. Driven (`driven=True`, a controller that owns
    the clock), the ``phase`` input is read at every plant step (`step` s) and the row it
    falls in is held until the next: a controller may then speed the cycle up, slow it
    down or reset it at a gait event.
    """

    def __init__(self, plant, table: BlockTable, driven=False):
        super().__init__()
        self._table = table
        self.DeclareVectorInputPort("state", plant.num_positions() + plant.num_velocities())
        levels = self.DeclareDiscreteState(table.levels[0])
        self.DeclareStateOutputPort("activation", levels)
        if driven:
            self._phase_in = self.DeclareVectorInputPort("phase", 1)
            self._phase = self.DeclareDiscreteState(1)
            self.DeclarePeriodicDiscreteUpdateEvent(plant.time_step(), 0.0, self._follow)
            self.DeclareStateOutputPort("phase", self._phase)
            return
        for row, edge in enumerate(table.edges[:-1]):
            self.DeclarePeriodicDiscreteUpdateEvent(
                table.period, edge * table.period, functools.partial(self._enter_row, row)
            )
        self.DeclareVectorOutputPort("phase", 1, self._calc_phase, prerequisites_of_calc={self.time_ticket()})

    def _enter_row(self, row, context, discrete_state):
        discrete_state.get_mutable_vector(0).set_value(self._table.levels[row])
        return EventStatus.Succeeded()

    def _calc_phase(self, context, output):
        output.SetAtIndex(0, (context.get_time() / self._table.period) % 1.0)

    def _follow(self, context, discrete_state):
        phase = self._phase_in.Eval(context)[0] % 1.0
        discrete_state.get_mutable_vector(0).set_value(self._table.levels[table_row(phase, self._table)])
        discrete_state.get_mutable_vector(1).SetAtIndex(0, phase)
        return EventStatus.Succeeded()
