import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from biped_drake.activation import ActivationSchedule, activation_at, block_table
from biped_drake.config import ActuationConfig, ActuatorPattern, Block

JOINTS = ("right_knee", "left_knee")


@pytest.fixture(scope="module")
def config():
    pattern = ActuatorPattern(
        4.0, 4.0, flexor=[Block(10, 30, 50.0), Block(20, 40, 5.0)], extensor=[Block(90, 10, 7.0)]
    )
    return ActuationConfig(period=2.0, left_phase_offset=0.5, dofs={"knee": pattern})


@pytest.mark.parametrize(
    "t, right_flexor, right_extensor",
    [(0.0, 0, 7), (0.1, 0, 7), (0.3, 50, 0), (0.5, 55, 0), (0.7, 5, 0), (1.5, 0, 0), (1.9, 0, 7), (2.3, 50, 0)],
)
def test_right_leg_blocks_and_wrap(config, t, right_flexor, right_extensor):
    a = activation_at(t, block_table(config, JOINTS))
    # Order: flexors (right, left), then extensors (right, left).
    assert a[0] == right_flexor and a[2] == right_extensor


def test_left_leg_lags_by_offset(config):
    table = block_table(config, JOINTS)
    for t in np.linspace(0, 4, 81):
        a = activation_at(t + 1.0, table)  # half of the 2 s period later
        b = activation_at(t, table)
        assert a[1] == b[0] and a[3] == b[2]


def test_leaf_system(plant, config):
    table = block_table(config, JOINTS)
    system = ActivationSchedule(plant, table)
    assert system.GetInputPort("state").size() == 39
    simulator = Simulator(system)
    context = simulator.get_context()
    simulator.AdvanceTo(0.5)  # the 50 + 5 N·m overlap of the right flexor
    np.testing.assert_array_equal(system.GetOutputPort("activation").Eval(context), [55, 0, 0, 0])
    # Between edges the held moments equal the table's.
    for t in (0.7, 1.3, 1.95, 2.5, 6.95):
        simulator.AdvanceTo(t)
        np.testing.assert_array_equal(system.GetOutputPort("activation").Eval(context), activation_at(t, table))


def test_leaf_system_follows_every_edge_of_three_periods(plant, config):
    """Just after each block edge, over three periods, the held moments are the new row's."""
    table = block_table(config, JOINTS)
    simulator = Simulator(ActivationSchedule(plant, table))
    edge_times = [k * table.period + e * table.period for k in range(3) for e in table.edges[:-1]]
    for t in edge_times:
        simulator.AdvanceTo(t + 1e-9)
        value = simulator.get_system().GetOutputPort("activation").Eval(simulator.get_context())
        np.testing.assert_array_equal(value, activation_at(t + 1e-6, table))


def test_the_phase_on_its_own_clock(plant, config):
    simulator = Simulator(ActivationSchedule(plant, block_table(config, JOINTS)))
    simulator.AdvanceTo(2.5)  # a quarter into the second 2 s cycle
    phase = simulator.get_system().GetOutputPort("phase").Eval(simulator.get_context())
    np.testing.assert_allclose(phase, [0.25])


@pytest.mark.parametrize("phase", [0.25, 1.25, -0.75])
def test_a_driven_schedule_plays_the_row_of_its_phase(plant, config, phase):
    """Driven, the schedule plays the row its `phase` input falls in (wrapped into a
    cycle), whatever the time: at 25 % the right flexor's two blocks overlap, 50 + 5 N·m."""
    table = block_table(config, JOINTS)
    system = ActivationSchedule(plant, table, driven=True)
    simulator = Simulator(system)
    system.GetInputPort("phase").FixValue(simulator.get_mutable_context(), [phase])
    simulator.AdvanceTo(1.5)  # on its own clock, 75 %: every block off
    context = simulator.get_context()
    np.testing.assert_array_equal(system.GetOutputPort("activation").Eval(context), [55, 0, 0, 0])
    np.testing.assert_allclose(system.GetOutputPort("phase").Eval(context), [0.25])
