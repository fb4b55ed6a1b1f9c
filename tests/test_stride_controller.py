"""The stride controller (biped_drake/controllers/stride/): its pure functions by hand
values, the LeafSystem by its ports and events, its params' errors, and a short closed loop."""

import dataclasses
import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from biped_drake import control, run, stride_analysis
from biped_drake.activation import BlockTable, block_table
from biped_drake.config import ConfigError, load_scenario_text
from biped_drake.controllers import stride
from biped_drake.diagram import actuated_joints, build_diagram

PERIOD = 1.85
GAINS = dict(kp=20.0, ki=100.0, level_range=(95.0, 225.0))


def test_pi_update_by_hand():
    # Σe = 0.05 + 0.1 = 0.15; level = 165 + 20·0.1 + 100·0.15 = 182.
    level, summed = stride.pi_update(level_ff=165.0, error=0.1, integral=0.05, **GAINS)
    assert level == pytest.approx(182.0) and summed == pytest.approx(0.15)
    # A negative error: Σe = 0.05 − 0.2 = −0.15; level = 165 − 4 − 15 = 146.
    level, summed = stride.pi_update(level_ff=165.0, error=-0.2, integral=0.05, **GAINS)
    assert level == pytest.approx(146.0) and summed == pytest.approx(-0.15)


@pytest.mark.parametrize("level_ff, error, integral, level, summed", [
    # 220 + 20·0.2 + 100·0.2 = 244 > 225: Σe grows only to (225 − 220 − 4)/100 = 0.01.
    (220.0, 0.2, 0.0, 225.0, 0.01),
    # Already past the limit (220 + 100·0.1 = 230): Σe does not grow, nor shrink back.
    (220.0, 0.2, 0.1, 225.0, 0.1),
    # The low side: 110 − 20·0.3 − 100·0.3 = 74 < 95: Σe only to (95 − 110 + 6)/100 = −0.09.
    (110.0, -0.3, 0.0, 95.0, -0.09),
    # 100 − 6 = 94: the P term alone is past the limit, so Σe stays.
    (100.0, -0.3, 0.0, 95.0, 0.0),
    # An error back from the limit is summed in full: 220 − 2 + 100·(0.1 − 0.1) = 218.
    (220.0, -0.1, 0.1, 218.0, 0.0),
])
def test_pi_update_clips_without_winding_up(level_ff, error, integral, level, summed):
    got_level, got_summed = stride.pi_update(level_ff=level_ff, error=error, integral=integral, **GAINS)
    assert got_level == pytest.approx(level) and got_summed == pytest.approx(summed)


def test_pi_update_leaves_a_saturated_level_at_once():
    """Ten cycles 0.2 m short at the top of the range, then one 0.05 m long: with
    anti-windup the level comes off the limit in that cycle (Σe would be 2 m without it)."""
    level, summed = 0.0, 0.0
    for _ in range(10):
        level, summed = stride.pi_update(level_ff=220.0, error=0.2, integral=summed, kp=0.0, ki=100.0,
                                         level_range=(95.0, 225.0))
        assert level == 225.0
    assert summed == pytest.approx(0.05)
    level, summed = stride.pi_update(level_ff=220.0, error=-0.05, integral=summed, kp=0.0, ki=100.0,
                                     level_range=(95.0, 225.0))
    assert level == pytest.approx(220.0) and summed == pytest.approx(0.0)


def _delay_plant(d, *, target=1.45, ki=stride.StrideParams().ki, minmod=True):
    """The module docstring's plant, s_{k+1} = s_ol + g·(level_k − 165) + d_k, under the
    law with kp = 0 (the default ki): the errors e_k, one per cycle of d (m)."""
    g, params = stride.STRIDE_PER_LEVEL, stride.StrideParams()
    level_ff = stride.feedforward_level(target, params)
    level, summed, last, errors = level_ff, 0.0, 0.0, []
    for dk in d:
        e = target - (stride.OPEN_LOOP_STRIDE + g * (level - stride.OPEN_LOOP_LEVEL) + dk)
        errors.append(e)
        taken = stride.law_error(e, last, split=False) if minmod else e
        level, summed = stride.pi_update(level_ff=level_ff, error=taken, integral=summed, kp=0.0, ki=ki,
                                         level_range=(95.0, 225.0))
        last = e
    return np.array(errors)


def test_the_loop_on_a_one_cycle_delay_plant():
    """A model error d = −0.1 m: minmod passes nothing in the first cycle (no error before
    it), then the error shrinks by 1 − g·ki each cycle, as the law without it did from the
    first."""
    b = stride.STRIDE_PER_LEVEL * stride.StrideParams().ki
    np.testing.assert_allclose(_delay_plant([-0.1] * 7), 0.1 * np.r_[1.0, (1 - b) ** np.arange(6)], rtol=1e-9)
    np.testing.assert_allclose(_delay_plant([-0.1] * 6, minmod=False), 0.1 * (1 - b) ** np.arange(6), rtol=1e-9)


def test_a_one_cycle_push_is_not_summed():
    """A push's cycle 0.5 m short of 1.20 m, then none: the law without minmod comes back
    with an error of −b·0.5 m (an overshoot: 210 N·m) and decays by 1 − b; with it nothing
    is summed."""
    b = stride.STRIDE_PER_LEVEL * stride.StrideParams().ki
    d = [0.0, -0.5, 0.0, 0.0, 0.0]
    np.testing.assert_allclose(_delay_plant(d, target=1.20), [0.0, 0.5, 0.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(_delay_plant(d, target=1.20, minmod=False),
                               [0.0, 0.5, -0.5 * b, -0.5 * b * (1 - b), -0.5 * b * (1 - b) ** 2], atol=1e-12)


@pytest.mark.parametrize("error, last, split, taken", [
    (0.1, 0.0, False, 0.0),     # a first far cycle: nothing before it to confirm it
    (0.1, 0.3, False, 0.1),     # the same sign: the smaller, here this one
    (0.3, 0.1, False, 0.1),     # ... here the last one
    (-0.04, -0.02, False, -0.02),
    (0.1, -0.05, False, 0.0),   # signs differ: nothing
    (0.1, 0.3, True, 0.0),      # a split cycle: nothing
])
def test_law_error_by_hand(error, last, split, taken):
    assert stride.law_error(error, last, split=split) == pytest.approx(taken)


def test_feedforward_level_is_the_sweeps_line():
    params = stride.StrideParams()
    assert stride.feedforward_level(1.316, params) == pytest.approx(165.0)
    assert stride.feedforward_level(1.45, params) == pytest.approx(165.0 + 0.134 / 0.0039)
    assert stride.feedforward_level(1.20, params) == pytest.approx(165.0 - 0.116 / 0.0039)


@pytest.mark.parametrize("t, expected", [(-1.0, 1.20), (0.0, 1.20), (34.99, 1.20), (35.0, 1.45), (69.9, 1.45),
                                         (70.0, 1.30), (1e4, 1.30)])
def test_target_at(t, expected):
    assert stride.target_at(t, ((0.0, 1.20), (35.0, 1.45), (70.0, 1.30))) == expected


def test_target_before_the_first_time_is_the_first():
    assert stride.target_at(5.0, ((10.0, 1.4), (20.0, 1.2))) == 1.4
    assert stride.target_at(15.0, ((10.0, 1.4), (20.0, 1.2))) == 1.4


def test_a_cycle_split_by_a_miscounted_strike_is_summed():
    params = stride.StrideParams()  # at least 0.5 m and 1 s
    assert stride.complete_cycle(carried_stride=0.0, carried_time=0.0, stride=1.3, cycle_time=1.85,
                                 params=params) == (1.3, 0.0, 0.0)
    # A foot that touches again 1.08 s after its strike, 0.2 m on, then strikes 0.77 s later.
    piece = stride.complete_cycle(carried_stride=0.0, carried_time=0.0, stride=0.2, cycle_time=1.08, params=params)
    assert piece == (None, 0.2, 1.08)
    whole = stride.complete_cycle(carried_stride=0.2, carried_time=1.08, stride=1.317, cycle_time=0.77, params=params)
    assert whole[0] == pytest.approx(1.517) and whole[1:] == (0.0, 0.0)
    # A long piece over too short a time is carried too.
    assert stride.complete_cycle(carried_stride=0.0, carried_time=0.0, stride=0.9, cycle_time=0.6,
                                 params=params) == (None, 0.9, 0.6)
    # A toe scuff 0.015 m back is a piece like any other.
    assert stride.complete_cycle(carried_stride=0.0, carried_time=0.0, stride=-0.015, cycle_time=0.14,
                                 params=params) == (None, -0.015, 0.14)
    # A step 0.55 m back (walking backward) is none: the carry starts again.
    assert stride.complete_cycle(carried_stride=0.45, carried_time=2.0, stride=-0.55, cycle_time=1.2,
                                 params=params) == (None, 0.0, 0.0)


@pytest.mark.parametrize("level, piece, piece_time, expected", [
    (134.0, 0.31, 1.34, 165.0),   # a cycle's time for 0.31 m: slowed down, at least 165 N·m
    (199.0, 0.33, 1.08, 199.0),   # ... already above it
    (134.0, -0.015, 0.14, 134.0),  # a scuff soon after the strike: the level as it was
    (134.0, 0.1, 0.56, 134.0),
    (134.0, -0.55, 1.2, 225.0),   # a step backward: the top of the range
    (134.0, -0.15, 1.2, 165.0),   # 0.15 m back is not (backward_stride 0.2 m), but slow
])
def test_split_level_by_hand(level, piece, piece_time, expected):
    assert stride.split_level(level, piece, piece_time, stride.StrideParams()) == pytest.approx(expected)


def test_split_level_within_the_range():
    params = stride.stride_params(level_range=[100.0, 160.0], recovery_level=165.0)
    assert stride.split_level(134.0, 0.3, 1.3, params) == 160.0
    assert stride.split_level(134.0, -0.5, 1.3, params) == 160.0
    assert stride.split_level(134.0, 0.3, 1.3, stride.stride_params(recovery_level=0.0)) == 134.0


def test_push_entries_by_name(scenario):
    joints = actuated_joints(scenario)
    right, left = stride.push_indices(joints)
    fields = control.activation_view(joints).get_fields()
    assert fields[right] == "right_hip_flexion_extensor" and fields[left] == "left_hip_flexion_extensor"
    assert right == len(joints) + joints.index("right_hip_flexion")


def test_push_rows_of_the_shipped_table(scenario):
    """The push (33-50 %) for the right leg and, shifted by half a cycle, 83-100 % for the
    left: the rows there, and only those, carry the block (the table also holds rows of
    zero width where the shifted left edges round differently)."""
    joints = actuated_joints(scenario)
    table = block_table(scenario.actuation, joints)
    block = scenario.actuation.dofs["hip_flexion"].extensor[2]
    assert (block.start_percent, block.end_percent) == pytest.approx((100 / 3, 50.0))
    rows = stride.push_rows(table, start_percent=block.start_percent, end_percent=block.end_percent,
                            left_phase_offset=0.5)
    mids, widths = 0.5 * (table.edges[:-1] + table.edges[1:]), np.diff(table.edges)
    for leg, (lo, hi) in enumerate([(1 / 3, 1 / 2), (5 / 6, 1.0)]):
        assert np.all((mids[rows[:, leg]] > lo - 1e-12) & (mids[rows[:, leg]] < hi + 1e-12))
        assert widths[rows[:, leg]].sum() == pytest.approx(1 / 6)
        outside = ~rows[:, leg] & (widths > 1e-9)
        assert np.all((mids[outside] < lo) | (mids[outside] > hi))
    # The table's own levels in those rows are the push's 165 N·m.
    right, left = stride.push_indices(joints)
    assert np.all(table.levels[rows[:, 0], right] == 165.0) and np.all(table.levels[rows[:, 1], left] == 165.0)


def test_push_rows_wrap_through_the_cycle_end():
    table = BlockTable(np.array([0.0, 0.05, 0.45, 0.55, 0.95, 1.0]), np.zeros((5, 2)), PERIOD)
    # Right 45-55 % (row 2); the left one shifted by half a cycle to 95-105 %: rows 4 and 0.
    rows = stride.push_rows(table, start_percent=45.0, end_percent=55.0, left_phase_offset=0.5)
    assert rows[:, 0].tolist() == [False, False, True, False, False]
    assert rows[:, 1].tolist() == [True, False, False, False, True]


@pytest.mark.parametrize("fraction, active", [(0.1, [False, False]), (0.4, [True, False]), (0.6, [False, False]),
                                              (0.9, [False, True]), (1.4, [True, False]), (10.9, [False, True])])
def test_push_active_by_the_schedules_phase(scenario, fraction, active):
    table = block_table(scenario.actuation, actuated_joints(scenario))
    rows = stride.push_rows(table, start_percent=100 / 3, end_percent=50.0, left_phase_offset=0.5)
    assert stride.push_active(fraction * PERIOD, table, rows).tolist() == active


def test_modulate_replaces_the_push_level_only():
    ff = np.arange(26, dtype=float) + 100.0
    indices = np.array([16, 22])
    out = stride.modulate(ff, level=180.0, push_level=ff[16], active=[True, False], indices=indices)
    expected = ff.copy()
    expected[16] = 180.0
    np.testing.assert_array_equal(out, expected)
    out = stride.modulate(ff, level=10.0, push_level=ff[22], active=[False, True], indices=indices)
    expected = ff.copy()
    expected[22] = 10.0
    np.testing.assert_array_equal(out, expected)
    np.testing.assert_array_equal(stride.modulate(ff, level=0.0, push_level=1.0, active=[False, False],
                                                  indices=indices), ff)


# The LeafSystem.


def _controller(walker, **params):
    system = stride.make(walker, **params)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    n = 2 * walker.n
    ff = np.linspace(1.0, 2.0, n) * 100.0  # every entry different
    system.GetInputPort("feedforward_activation").FixValue(context, ff)
    return system, simulator, context, ff


def _fix_strike(system, context, count, stride_m, cycle_s):
    system.GetInputPort("heel_strikes").FixValue(context, [count, 0.0])
    system.GetInputPort("stride_length").FixValue(context, [stride_m, 0.0])
    system.GetInputPort("cycle_time").FixValue(context, [cycle_s, PERIOD])


def test_ports_by_name(walker, scenario):
    system = stride.make(walker)
    n = 2 * len(actuated_joints(scenario))
    sizes = {system.get_input_port(i).get_name(): system.get_input_port(i).size()
             for i in range(system.num_input_ports())}
    assert sizes == {"feedforward_activation": n, "heel_strikes": 2, "stride_length": 2, "cycle_time": 2}
    assert system.GetOutputPort("activation").size() == n and system.GetOutputPort("push_level").size() == 1
    # Every input is one the builder connects.
    assert set(sizes) <= set(control.CONTROLLER_INPUTS)
    context = system.CreateDefaultContext()
    level0 = stride.feedforward_level(1.20, stride.StrideParams())  # the default schedule's first target
    assert system.GetOutputPort("push_level").Eval(context)[0] == pytest.approx(level0)


def test_output_is_the_feedforward_except_in_the_push_block(walker, plant, scenario):
    system, simulator, context, ff = _controller(walker, targets=[[0.0, 1.40]])
    _fix_strike(system, context, 0.0, 0.0, PERIOD)
    table = block_table(scenario.actuation, actuated_joints(scenario))
    rows = stride.push_rows(table, start_percent=100 / 3, end_percent=50.0, left_phase_offset=0.5)
    indices = stride.push_indices(actuated_joints(scenario))
    level = stride.feedforward_level(1.40, stride.StrideParams())
    seen = np.zeros(2, dtype=int)
    # Off the block edges (multiples of 1.85/6 s), over two cycles.
    for t in np.arange(0.013, 2 * PERIOD, 0.037):
        simulator.AdvanceTo(t)
        out = system.GetOutputPort("activation").Eval(context)
        active = stride.push_active(t, table, rows)
        # The push's own 165 N·m in the feed-forward is replaced by the level.
        expected = ff.copy()
        expected[indices[active]] += level - 165.0
        np.testing.assert_allclose(out, expected, rtol=1e-15, err_msg=f"t = {t}")
        seen += active
    assert (seen > 10).all()  # both legs' blocks were visited


def test_the_level_changes_at_a_right_strike_only(walker, plant, scenario):
    system, simulator, context, _ = _controller(walker, targets=[[0.0, 1.20], [4.0, 1.45]], kp=20.0,
                                                ki=100.0)
    params = stride.stride_params(targets=[[0.0, 1.20], [4.0, 1.45]])
    level = system.GetOutputPort("push_level")
    level0 = stride.feedforward_level(1.20, params)
    # The estimator's first strike has no stride: nothing to correct.
    _fix_strike(system, context, 1.0, 0.0, PERIOD)
    simulator.AdvanceTo(0.5)
    assert level.Eval(context)[0] == pytest.approx(level0)
    # The left leg striking changes nothing.
    system.GetInputPort("heel_strikes").FixValue(context, [1.0, 5.0])
    simulator.AdvanceTo(1.0)
    assert level.Eval(context)[0] == pytest.approx(level0)
    # A right strike with a 1.10 m stride against 1.20 m: e = 0.1, but no error before it
    # (minmod): the level stays.
    _fix_strike(system, context, 2.0, 1.10, PERIOD)
    simulator.AdvanceTo(1.5)
    assert level.Eval(context)[0] == pytest.approx(level0)
    # Then 1.12 m: e = 0.08, minmod(0.08, 0.1) = 0.08; level = ff + 20·0.08 + 100·0.08.
    _fix_strike(system, context, 3.0, 1.12, PERIOD)
    simulator.AdvanceTo(2.0)
    assert level.Eval(context)[0] == pytest.approx(level0 + 9.6)
    # A scuff, 0.02 m in 0.15 s: a piece of a cycle, the level holds.
    _fix_strike(system, context, 4.0, 0.02, 0.15)
    simulator.AdvanceTo(2.5)
    assert level.Eval(context)[0] == pytest.approx(level0 + 9.6)
    # Another piece, 0.2 m more over 1.1 s: the walker slowed down, the level at least 165.
    _fix_strike(system, context, 5.0, 0.2, 1.1)
    simulator.AdvanceTo(3.0)
    assert level.Eval(context)[0] == pytest.approx(165.0)
    # The rest of that cycle, after the target became 1.45 m: 0.22 + 0.99 = 1.21 m, a split
    # cycle, summed not at all (Σe stays 0.08); the feed-forward is 1.45 m's.
    simulator.AdvanceTo(4.2)
    _fix_strike(system, context, 6.0, 0.99, 0.77)
    simulator.AdvanceTo(4.5)
    assert level.Eval(context)[0] == pytest.approx(stride.feedforward_level(1.45, params) + 8.0)
    # The next cycle 1.40 m: e = 0.05 against a last error counted 0 (split): nothing summed.
    _fix_strike(system, context, 7.0, 1.40, PERIOD)
    simulator.AdvanceTo(5.0)
    assert level.Eval(context)[0] == pytest.approx(stride.feedforward_level(1.45, params) + 8.0)
    # A step 0.55 m back: the top of the range.
    _fix_strike(system, context, 8.0, -0.55, 1.2)
    simulator.AdvanceTo(5.5)
    assert level.Eval(context)[0] == pytest.approx(225.0)


# Params.


@pytest.mark.parametrize("params, needle", [
    ({"kp": -1.0}, "controller.params.kp must be a finite number >= 0, got -1.0"),
    ({"ki": math.nan}, "controller.params.ki must be a finite number >= 0"),
    ({"ki": "high"}, "controller.params.ki must be a finite number >= 0"),
    ({"stride_per_level": 0.0}, "controller.params.stride_per_level must be > 0"),
    ({"targets": [1.2, 1.3]}, r"controller.params.targets must be \[\[time s, stride m\], ...\]"),
    ({"targets": []}, "controller.params.targets must be"),
    ({"targets": [[0, 1.2, 3]]}, "controller.params.targets must be"),
    ({"targets": [[0, 1.2], [0, 1.3]]}, "controller.params.targets needs times >= 0 s, increasing"),
    ({"targets": [[-1, 1.2]]}, "controller.params.targets needs times >= 0 s"),
    ({"targets": [[0, -1.2]]}, "strides > 0 m"),
    ({"level_range": [-10.0, 200.0]}, r"controller.params.level_range must be \[lo, hi\] N·m with 0 <= lo < hi"),
    ({"level_range": [200.0, 100.0]}, "controller.params.level_range"),
    ({"level_range": [100.0]}, "controller.params.level_range"),
    ({"recovery_level": -1.0}, "controller.params.recovery_level must be a finite number >= 0"),
    ({"backward_stride": math.inf}, "controller.params.backward_stride must be a finite number >= 0"),
    ({"kq": 1.0}, "controller.params.kq: not a stride controller param; known: targets, kp, ki"),
])
def test_bad_params_are_one_line_errors(params, needle):
    with pytest.raises(ConfigError, match=needle) as e:
        stride.stride_params(**params)
    assert "\n" not in str(e.value)


def test_named_in_a_scenario_with_params(scenario):
    assert control.resolve_factory("stride") is stride.make
    s = load_scenario_text("duration: 1.0\ncontroller: {factory: stride, params: {ki: 50, targets: [[0, 1.3]]}}\n")
    w = build_diagram(s)
    assert isinstance(w.controller, stride.StrideController)
    context = w.controller.CreateDefaultContext()
    level = stride.feedforward_level(1.3, stride.StrideParams())
    assert w.controller.GetOutputPort("push_level").Eval(context)[0] == pytest.approx(level)
    bad = load_scenario_text("controller: {factory: stride, params: {kp: -3}}\n")
    with pytest.raises(ConfigError, match="controller.params.kp"):
        build_diagram(bad)


# Tracking metrics.


def _cycles(strides, target=1.2, start=0.0):
    starts = start + PERIOD * np.arange(len(strides))
    return {"start_s": starts, "end_s": starts + PERIOD, "stride_m": np.array(strides),
            "target_m": np.full(len(strides), target)}


def test_segment_tracking_by_hand():
    cycles = _cycles([1.10, 1.15, 1.19, 1.21, 1.20, 1.45, 1.40, 1.45])  # targets change at 5·1.85 s
    cycles["target_m"][5:] = 1.45
    out = stride_analysis.segment_tracking(cycles, ((0.0, 1.2), (5 * PERIOD, 1.45)), tolerance=0.03)
    # 1.10 and 1.15 are more than 3 % off 1.20; 1.19 is the 3rd cycle; then 1.21 and 1.20.
    assert out[0]["settle_cycles"] == 3 and out[0]["cycles"] == 5
    assert out[0]["mae"] == pytest.approx((0.01 / 1.2 + 0.0) / 2) and out[0]["max_error"] == pytest.approx(0.01 / 1.2)
    assert out[1]["settle_cycles"] == 1 and out[1]["mae"] == pytest.approx((0.05 / 1.45 + 0.0) / 2)


def test_push_recovery_by_hand():
    cycles = _cycles([1.20, 1.20, 1.30, 1.15, 1.18, 1.21, 1.20])
    # The push in the 3rd cycle (1.30, 8 % long), then 1.15 (4 % short), then within 3 %.
    out = stride_analysis.target_recovery(cycles, 2.2 * PERIOD, tolerance=0.03)
    assert out["push_cycle_error"] == pytest.approx(0.1 / 1.2)
    assert out["recovered_cycles"] == 2
    assert stride_analysis.target_recovery(_cycles([1.2, 1.3, 1.0]), 1.2 * PERIOD)["recovered_cycles"] is None


# The closed loop.


def test_the_loop_brings_the_stride_to_a_target_its_model_misses(scenario):
    """20 s toward 1.45 m with a feed-forward line 0.084 m off (stride_0 = 1.40 m instead of
    the sweep's 1.316 m): the line alone gives 178 N·m, about 1.37 m; the integral must
    find the rest. The last strides are near 1.45 m, closer than the open loop's 1.32 m."""
    params = {"targets": [[0.0, 1.45]], "open_loop_stride": 1.40}
    s = dataclasses.replace(scenario, duration=20.0,
                            controller=dataclasses.replace(scenario.controller, factory="stride", params=params))
    result = run.simulate(s)
    assert not result.metrics["fell"]
    cycles = stride_analysis.logged_cycles(result.log, s, stride.stride_params(**params))
    last = cycles["stride_m"][-3:]
    assert len(cycles["stride_m"]) >= 8
    assert np.all(np.abs(last - 1.45) < abs(stride.OPEN_LOOP_STRIDE - 1.45))
    assert np.abs(last.mean() - 1.45) < 0.03  # the line alone would stay about 0.08 m short
    assert cycles["level_N_m"][-1] > stride.feedforward_level(1.45, stride.stride_params(**params)) + 10.0
