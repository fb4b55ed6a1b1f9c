import dataclasses
import math

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import VectorLogSink

from biped_drake import anthropometry, diagram, gait_cycles, gait_metrics, model, run
from biped_drake.config import LogConfig
from biped_drake.contact import FootContactForces
from biped_drake.gait_phase import (
    DEFAULT_UPDATE_PERIOD,
    PHASE_MAX_PERCENT,
    ContactThresholds,
    GaitPhaseEstimator,
    contact_update,
    phase_percent,
    starts_loaded,
    track_gait,
)

TH = ContactThresholds()  # 20 N on, 5 N off, held 25 ms
HYSTERESIS = ContactThresholds(min_duration_s=0.0)  # the thresholds alone
NAN = math.nan
OUTPUTS = ("contact", "phase", "heel_strikes", "last_heel_strike_time", "last_toe_off_time", "stride_length",
           "step_length", "cycle_time")

# A hand-made walk: (t s, right Fz N, left Fz N, right ankle x m, left ankle x m), each
# sample held until the next (at least 0.1 s, far beyond min_duration_s). Rows marked
# "dither" stay between 5 and 20 N: no event.
WALK = [
    (0.0, 0.0, 400.0, 0.00, 0.30),  # left loaded from the start: not a strike
    (0.5, 300.0, 400.0, 0.20, 0.30),  # right strike 1: step 0.20 - 0.30 = -0.10
    (0.6, 300.0, 3.0, 0.20, 0.35),  # left toe-off
    (1.0, 300.0, 19.0, 0.20, 0.60),  # dither: left stays off
    (1.1, 300.0, 6.0, 0.20, 0.70),  # dither
    (1.4, 300.0, 100.0, 0.20, 0.95),  # left strike 1: step 0.95 - 0.20 = 0.75
    (1.5, 2.0, 100.0, 0.25, 0.95),  # right toe-off
    (1.8, 19.0, 6.0, 0.60, 0.95),  # dither on both: right stays off, left stays on
    (1.9, 6.0, 100.0, 0.80, 0.95),  # dither
    (2.3, 50.0, 100.0, 1.05, 0.95),  # right strike 2: stride 1.05 - 0.20 = 0.85, cycle 1.8, step 0.10
    (2.4, 50.0, 4.0, 1.05, 1.00),  # left toe-off
    (3.2, 50.0, 60.0, 1.05, 1.80),  # left strike 2: stride 1.80 - 0.95 = 0.85, cycle 1.8, step 0.75
]
# The outputs at times after the samples before them, worked out from the comments above
# (phase: 100·(t − last strike)/cycle time, the nominal 1.85 s before a measured one);
# every check time is at least min_duration_s after the last event, which is then known.
EXPECTED = {
    0.3: {
        "contact": [0, 1], "phase": [0, 0], "heel_strikes": [0, 0],
        "last_heel_strike_time": [0, 0], "last_toe_off_time": [0, 0],
        "stride_length": [0, 0], "step_length": [0, 0], "cycle_time": [1.85, 1.85],
    },
    1.2: {
        "contact": [1, 0], "phase": [100 * 0.7 / 1.85, 0], "heel_strikes": [1, 0],
        "last_heel_strike_time": [0.5, 0], "last_toe_off_time": [0, 0.6],
        "stride_length": [0, 0], "step_length": [-0.10, 0], "cycle_time": [1.85, 1.85],
    },
    2.0: {
        "contact": [0, 1], "phase": [100 * 1.5 / 1.85, 100 * 0.6 / 1.85], "heel_strikes": [1, 1],
        "last_heel_strike_time": [0.5, 1.4], "last_toe_off_time": [1.5, 0.6],
        "stride_length": [0, 0], "step_length": [-0.10, 0.75], "cycle_time": [1.85, 1.85],
    },
    2.35: {
        "contact": [1, 1], "phase": [100 * 0.05 / 1.8, 100 * 0.95 / 1.85], "heel_strikes": [2, 1],
        "last_heel_strike_time": [2.3, 1.4], "last_toe_off_time": [1.5, 0.6],
        "stride_length": [0.85, 0], "step_length": [0.10, 0.75], "cycle_time": [1.8, 1.85],
    },
    3.5: {
        "contact": [1, 1], "phase": [100 * 1.2 / 1.8, 100 * 0.3 / 1.8], "heel_strikes": [2, 2],
        "last_heel_strike_time": [2.3, 3.2], "last_toe_off_time": [1.5, 2.4],
        "stride_length": [0.85, 0.85], "step_length": [0.10, 0.75], "cycle_time": [1.8, 1.8],
    },
}


# ---- the pure functions ------------------------------------------------------------------


@pytest.mark.parametrize(
    "loaded, fz, expected",
    [
        (False, 25.0, True),  # rises above on_N
        (False, 20.0, False),  # on_N itself is not above it
        (False, 12.0, False),  # between the thresholds, off stays off
        (True, 12.0, True),  # ... and on stays on
        (True, 5.0, True),  # off_N itself is not below it
        (True, 4.9, False),  # falls below off_N
        (True, 300.0, True),
    ],
)
def test_contact_update_hysteresis_branches(loaded, fz, expected):
    """With no debounce a change is confirmed at the sample that begins it."""
    loaded_after, pending, onset = contact_update(loaded, NAN, fz, 1.5, HYSTERESIS)
    assert loaded_after == expected and math.isnan(pending)
    assert onset == 1.5 if expected != loaded else math.isnan(onset)


@pytest.mark.parametrize(
    "loaded, pending, fz, t, expected",
    [
        (False, NAN, 25.0, 1.0, (False, 1.0, NAN)),  # a strike's condition begins: pending
        (False, 1.0, 25.0, 1.02, (False, 1.0, NAN)),  # held 20 ms < 25 ms: still pending
        (False, 1.0, 25.0, 1.025, (True, NAN, 1.0)),  # held 25 ms: contact, dated at 1.0
        (False, 1.0, 19.0, 1.02, (False, NAN, NAN)),  # not above on_N any more: no change
        (True, NAN, 4.0, 2.0, (True, 2.0, NAN)),  # a toe-off's condition begins
        (True, 2.0, 6.0, 2.01, (True, NAN, NAN)),  # back above off_N: the lift is forgotten
        (True, 2.0, 0.0, 2.03, (False, NAN, 2.0)),  # held 30 ms: the toe-off, at 2.0
        (True, NAN, 300.0, 3.0, (True, NAN, NAN)),  # loaded and loaded: nothing pending
    ],
)
def test_contact_update_debounce_branches(loaded, pending, fz, t, expected):
    got = contact_update(loaded, pending, fz, t, TH)
    assert got[0] == expected[0]
    np.testing.assert_array_equal(got[1:], expected[1:])  # NaN equals NaN here


def test_a_run_of_exactly_min_duration_counts_on_a_float_grid():
    """Five 5 ms intervals are 25 ms even where k·0.005 − j·0.005 is 0.0249999..."""
    t = np.arange(0, 2001) * 0.005
    starts = range(0, 1995, 7)
    assert sum(t[j + 5] - t[j] < 0.025 for j in starts) > 100  # the grid's rounding
    for j in starts:
        loaded, pending = False, NAN
        for k in range(j, j + 6):
            loaded, pending, onset = contact_update(loaded, pending, 100.0, float(t[k]), TH)
        assert loaded and onset == t[j], j


def test_thresholds():
    with pytest.raises(ValueError):
        ContactThresholds(on_N=5.0, off_N=20.0)
    for bad in (-0.01, math.inf, math.nan):
        with pytest.raises(ValueError, match="min_duration_s"):
            ContactThresholds(min_duration_s=bad)
    with pytest.raises(dataclasses.FrozenInstanceError):
        TH.on_N = 30.0
    assert (TH.on_N, TH.off_N, TH.min_duration_s) == (20.0, 5.0, 0.025)
    assert starts_loaded(25.0, TH) and not starts_loaded(20.0, TH)


@pytest.mark.parametrize("start", [0.0, 30.0])
def test_dithering_between_the_thresholds_never_toggles(start):
    f = np.r_[start, np.tile([6.0, 19.0], 50)]
    t = 0.005 * np.arange(len(f))
    loaded, pending = starts_loaded(start, TH), NAN
    flags = []
    for tk, fz in zip(t, f):
        loaded, pending, _ = contact_update(loaded, pending, fz, tk, TH)
        flags.append(loaded)
    np.testing.assert_array_equal(flags, np.full(len(f), start > 20.0))
    np.testing.assert_array_equal(gait_cycles.in_contact(t, f), flags)
    strikes, offs = gait_cycles.contact_events(t, f)
    assert len(strikes) == 0 and len(offs) == 0


def test_strike_and_toe_off_indices_without_debounce():
    f = np.array([30, 10, 4, 19, 21, 6, 19, 3, 25.0])
    t = np.arange(len(f), dtype=float)
    # 30: loaded from the first sample (no strike); 4 < 5: off at 2; 19 < 20 stays off;
    # 21: strike at 4; 6, 19 stay on; 3: off at 7; 25: strike at 8.
    np.testing.assert_array_equal(gait_cycles.in_contact(t, f, HYSTERESIS), [1, 1, 0, 0, 1, 1, 1, 0, 1])
    strikes, offs = gait_cycles.contact_events(t, f, HYSTERESIS)
    np.testing.assert_array_equal(strikes, [4, 8])
    np.testing.assert_array_equal(offs, [2, 7])
    # Other thresholds: with off_N = 4, 4 N is not below it, so the foot stays on until
    # the 3 N at 7.
    strikes, offs = gait_cycles.contact_events(t, f, ContactThresholds(on_N=18.0, off_N=4.0, min_duration_s=0.0))
    np.testing.assert_array_equal(strikes, [8])
    np.testing.assert_array_equal(offs, [7])


def scuffed_foot(h):
    """One foot's vertical force sampled every h s, as the default walk shows it (see
    ContactThresholds): swing, a one-sample 1.2 kN toe scuff, swing, a strike at 1.0 s,
    a two-sample lift to 0 N at 1.13 s, stance until the toe-off at 2.0 s, then a
    one-sample scuff 65 ms later. -> (t, force_z, the strike's index, the toe-off's)."""
    t = np.arange(0, round(2.5 / h) + 1) * h
    f = np.where((t >= 1.0 - 1e-9) & (t < 2.0 - 1e-9), 700.0, 0.0)
    k = np.searchsorted
    f[k(t, 0.5 - 1e-9)] = 1200.0  # the scuff in swing
    lift = k(t, 1.13 - 1e-9)
    f[lift : lift + 2] = 0.0
    f[k(t, 2.065 - 1e-9)] = 1200.0  # the scuff after the toe-off
    return t, f, k(t, 1.0 - 1e-9), k(t, 2.0 - 1e-9)


@pytest.mark.parametrize("h", [0.0025, 0.005])
def test_the_debounce_ignores_a_scuff_and_a_lift(h):
    t, f, strike, off = scuffed_foot(h)
    raw_strikes, _ = gait_cycles.contact_events(t, f, HYSTERESIS)
    assert len(raw_strikes) == 4  # the scuffs, the strike and the end of the lift
    strikes, offs = gait_cycles.contact_events(t, f)
    np.testing.assert_array_equal(strikes, [strike])  # dated at its onset, not 25 ms later
    np.testing.assert_array_equal(offs, [off])
    k = np.arange(len(t))
    np.testing.assert_array_equal(gait_cycles.in_contact(t, f), (k >= strike) & (k < off))
    # The same through the estimator's record: one strike, at its onset; the flag rises
    # once the contact has held 25 ms.
    force_z = np.column_stack([f, np.zeros_like(f)])
    ankle_x = np.column_stack([0.1 * t, np.zeros_like(t)])
    out = track_gait(t, force_z, ankle_x)
    np.testing.assert_array_equal(out["heel_strikes"][-1], [1, 0])
    assert out["last_heel_strike_time"][-1, 0] == t[strike]
    assert out["last_toe_off_time"][-1, 0] == t[off]
    assert out["step_length"][-1, 0] == pytest.approx(0.1 * t[strike])  # the ankles at the onset
    confirmed = strike + round(TH.min_duration_s / h)
    np.testing.assert_array_equal(np.flatnonzero(np.diff(out["contact"][:, 0])) + 1,
                                  [confirmed, off + round(TH.min_duration_s / h)])


def test_a_contact_one_sample_short_of_min_duration_is_ignored():
    h = 0.005
    t = np.arange(0, 101) * h
    n = round(TH.min_duration_s / h)  # samples after the first that make 25 ms
    for length, counted in ((n, False), (n + 1, True)):
        f = np.zeros_like(t)
        f[40 : 40 + length] = 500.0
        strikes, _ = gait_cycles.contact_events(t, f)
        np.testing.assert_array_equal(strikes, [40] if counted else [])


def held_walk(h):
    """WALK sampled every h s from 0 to 3.5 s, each row held until the next:
    (t, force_z, ankle_x)."""
    t_walk, force_walk, x_walk = walk_arrays()
    t = np.arange(0, round(3.5 / h) + 1) * h
    held = np.searchsorted(t_walk, t + 1e-9) - 1  # the walk's sample in force at each time
    return t, force_walk[held], x_walk[held]


def walk_arrays():
    t, fr, fl, xr, xl = (np.array(c) for c in zip(*WALK))
    return t, np.column_stack([fr, fl]), np.column_stack([xr, xl])


def test_track_gait_on_the_hand_made_walk():
    t, force_z, ankle_x = held_walk(0.005)
    out = track_gait(t, force_z, ankle_x)
    for t_check, expected in EXPECTED.items():
        k = np.searchsorted(t, t_check - 1e-9) - 1  # the last sample before t_check
        for name, value in expected.items():
            got = out[name][k]
            if name == "phase":
                got = phase_percent(t_check, heel_strikes=out["heel_strikes"][k],
                                    last_heel_strike_time=out["last_heel_strike_time"][k],
                                    cycle_time=out["cycle_time"][k])
            np.testing.assert_allclose(got, value, atol=1e-9, err_msg=f"{name} at {t_check} s")
    # Right after a strike is known the phase is small; much later it waits just under 100.
    np.testing.assert_allclose(out["phase"][-1], [100 * 1.2 / 1.8, 100 * 0.3 / 1.8])
    last = {name: out[name][-1] for name in ("heel_strikes", "last_heel_strike_time", "cycle_time")}
    late = phase_percent(9.0, **last)
    np.testing.assert_array_equal(late, [PHASE_MAX_PERCENT, PHASE_MAX_PERCENT])
    assert 99.999 < PHASE_MAX_PERCENT < 100.0 and PHASE_MAX_PERCENT / 100.0 < 1.0


def test_track_gait_agrees_with_the_array_functions():
    h = 0.005
    t, force_z, ankle_x = held_walk(h)
    # A one-sample scuff in the right swing and a two-sample lift of the left stance.
    force_z[np.searchsorted(t, 1.7 - 1e-9), 0] = 900.0
    force_z[np.searchsorted(t, 2.0 - 1e-9) + np.arange(2), 1] = 0.0
    out = track_gait(t, force_z, ankle_x)
    delay = round(TH.min_duration_s / h)  # samples from an event to the one confirming it
    for foot in range(2):
        other = 1 - foot
        strikes, offs = gait_cycles.contact_events(t, force_z[:, foot])
        assert len(strikes) == 2
        contact = gait_cycles.in_contact(t, force_z[:, foot])
        np.testing.assert_array_equal(np.flatnonzero(np.diff(out["contact"][:, foot])),
                                      np.flatnonzero(np.diff(contact)) + delay)
        np.testing.assert_array_equal(out["heel_strikes"][strikes + delay, foot], [1, 2])
        np.testing.assert_array_equal(out["last_heel_strike_time"][strikes + delay, foot], t[strikes])
        np.testing.assert_array_equal(out["last_toe_off_time"][offs + delay, foot], t[offs])
        np.testing.assert_allclose(out["step_length"][strikes + delay, foot],
                                   gait_cycles.step_lengths(strikes, ankle_x[:, foot], ankle_x[:, other]))
        for _, b, cycle, length in gait_cycles.strides(t, strikes, ankle_x[:, foot]):
            assert out["cycle_time"][b + delay, foot] == pytest.approx(cycle, abs=1e-12)
            assert out["stride_length"][b + delay, foot] == pytest.approx(length, abs=1e-12)


# ---- the LeafSystem ----------------------------------------------------------------------


def state_with_ankles(plant, context, right_x, left_x):
    """The plant's [q; v] with the right and left ankles at world x right_x, left_x (m): the
    pelvis halfway between, each hip flexed by asin(offset / L), L the hip-ankle distance."""
    for name in ("right_hip_flexion", "left_hip_flexion"):
        plant.GetJointByName(name).set_angle(context, 0.0)
    plant.SetFreeBodyPose(context, plant.GetBodyByName("pelvis"), RigidTransform())
    hip = plant.GetJointByName("right_hip_flexion").frame_on_parent().CalcPoseInWorld(context).translation()
    ankle = plant.GetBodyByName("right_foot").EvalPoseInWorld(context).translation()
    L = hip[2] - ankle[2]  # straight legs: the ankle is right under the hip
    middle, half = 0.5 * (right_x + left_x), 0.5 * (right_x - left_x)
    plant.SetFreeBodyPose(context, plant.GetBodyByName("pelvis"), RigidTransform([middle, 0.0, 0.0]))
    plant.GetJointByName("right_hip_flexion").set_angle(context, math.asin(half / L))  # forward +
    plant.GetJointByName("left_hip_flexion").set_angle(context, math.asin(-half / L))
    return plant.GetPositionsAndVelocities(context)


def test_state_with_ankles_places_the_ankles(plant):
    context = plant.CreateDefaultContext()
    state_with_ankles(plant, context, 1.05, 0.95)
    assert plant.GetBodyByName("right_foot").EvalPoseInWorld(context).translation()[0] == pytest.approx(1.05)
    assert plant.GetBodyByName("left_foot").EvalPoseInWorld(context).translation()[0] == pytest.approx(0.95)


def test_ports_and_defaults(plant):
    system = GaitPhaseEstimator(plant)
    inputs = [system.get_input_port(i).get_name() for i in range(system.num_input_ports())]
    assert inputs == ["foot_forces", "state"]
    assert system.GetInputPort("foot_forces").size() == 6
    assert system.GetInputPort("state").size() == plant.num_positions() + plant.num_velocities()
    assert [system.get_output_port(i).get_name() for i in range(system.num_output_ports())] == list(OUTPUTS)
    for name in OUTPUTS:
        assert system.GetOutputPort(name).size() == 2
        for port in ("foot_forces", "state"):  # a controller may close the loop through it
            assert not system.HasDirectFeedthrough(system.GetInputPort(port).get_index(),
                                                   system.GetOutputPort(name).get_index())
    # By default it samples as the shipped scenario's log does.
    assert system.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == DEFAULT_UPDATE_PERIOD
    assert DEFAULT_UPDATE_PERIOD == 1.0 / LogConfig().sample_rate == 0.005
    context = system.CreateDefaultContext()
    for name, value in EXPECTED[0.3].items():
        if name != "contact":  # not initialized: both feet start out of contact
            np.testing.assert_array_equal(system.GetOutputPort(name).Eval(context), value)
    np.testing.assert_array_equal(system.GetOutputPort("contact").Eval(context), [0, 0])


def test_arguments():
    continuous = MultibodyPlant(0.0)
    model.add_biped(continuous)
    continuous.Finalize()
    assert GaitPhaseEstimator(continuous).GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == 0.005
    with pytest.raises(ValueError, match="update_period"):
        GaitPhaseEstimator(continuous, update_period=0.0)
    system = GaitPhaseEstimator(continuous, update_period=0.01, nominal_cycle_time=1.2,
                                thresholds=ContactThresholds(on_N=50.0, off_N=10.0))
    assert system.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == 0.01
    context = system.CreateDefaultContext()
    np.testing.assert_array_equal(system.GetOutputPort("cycle_time").Eval(context), [1.2, 1.2])
    with pytest.raises(ValueError):
        GaitPhaseEstimator(continuous, update_period=0.01, nominal_cycle_time=0.0)


@pytest.mark.parametrize("forces, contact", [([0, 0, 30, 0, 0, 0], [1, 0]), ([0, 0, 0, 0, 0, 30], [0, 1]),
                                             ([0, 0, 12, 0, 0, 21], [0, 1])])
def test_initial_contact_from_the_initial_forces(plant, forces, contact):
    """Loaded at initialization is contact, not a strike."""
    system = GaitPhaseEstimator(plant)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    standing = plant.GetPositionsAndVelocities(plant.CreateDefaultContext())
    system.GetInputPort("state").FixValue(context, standing)
    system.GetInputPort("foot_forces").FixValue(context, np.array(forces, float))
    simulator.AdvanceTo(0.1)
    np.testing.assert_array_equal(system.GetOutputPort("contact").Eval(context), contact)
    np.testing.assert_array_equal(system.GetOutputPort("heel_strikes").Eval(context), [0, 0])


def drive(plant, system, samples, check_times):
    """Simulates `system` with its inputs held at each sample from its time on; returns
    {t: {output: value}} at `check_times`. The inputs change half an update period before a
    sample's time, so the update at that time is the first to see them."""
    h = system.GetUniquePeriodicDiscreteUpdateAttribute().period_sec()
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    plant_context = plant.CreateDefaultContext()
    events = sorted([(t, 0, row) for t, *row in samples] + [(t, 1, None) for t in check_times])
    seen = {}
    for t, kind, row in events:
        if kind == 0:
            if t > 0:
                simulator.AdvanceTo(t - 0.5 * h)
            fr, fl, xr, xl = row
            system.GetInputPort("foot_forces").FixValue(context, np.array([0.0, 0.0, fr, 0.0, 0.0, fl]))
            system.GetInputPort("state").FixValue(context, state_with_ankles(plant, plant_context, xr, xl))
            if t == 0:
                simulator.Initialize()
        else:
            simulator.AdvanceTo(t)
            seen[t] = {name: system.GetOutputPort(name).Eval(context).copy() for name in OUTPUTS}
    return seen


def test_leaf_system_on_the_hand_made_walk(plant):
    system = GaitPhaseEstimator(plant)  # updates every 5 ms
    seen = drive(plant, system, WALK, list(EXPECTED) + [9.0])
    for t_check, expected in EXPECTED.items():
        for name, value in expected.items():
            # Events are timed at the first update that sees them, on the 5 ms grid.
            np.testing.assert_allclose(seen[t_check][name], value, atol=1e-9, err_msg=f"{name} at {t_check}")
    np.testing.assert_array_equal(seen[9.0]["phase"], [PHASE_MAX_PERCENT, PHASE_MAX_PERCENT])


def test_leaf_system_left_against_right(plant):
    """The same walk with the feet swapped swaps every output."""
    system = GaitPhaseEstimator(plant, update_period=0.01)
    mirrored = [(t, fl, fr, xl, xr) for t, fr, fl, xr, xl in WALK]
    seen = drive(plant, system, mirrored, [3.5])
    for name, value in EXPECTED[3.5].items():
        np.testing.assert_allclose(seen[3.5][name], value[::-1], atol=1e-9, err_msg=name)


def test_leaf_system_agrees_with_the_array_functions(plant):
    """The walk sampled every 10 ms, with a scuff and a lift, through the system and
    through gait_cycles.py and track_gait."""
    h = 0.01
    system = GaitPhaseEstimator(plant, update_period=h)
    t = np.arange(0, 351) * h
    _, force_z, ankle_x = held_walk(h)
    force_z[np.searchsorted(t, 1.7 - 1e-9), 0] = 900.0  # a one-sample scuff of the right swing
    force_z[np.searchsorted(t, 2.0 - 1e-9) + np.arange(2), 1] = 0.0  # a two-sample lift of the left
    samples = [(tk, *f, *x) for tk, f, x in zip(t, force_z, ankle_x)]
    end = t[-1] + 0.5 * h  # after the update that sees the last sample
    seen = drive(plant, system, samples, [end])[end]
    offline = track_gait(t, force_z, ankle_x)
    for name in OUTPUTS:
        if name != "phase":
            np.testing.assert_allclose(seen[name], offline[name][-1], atol=1e-9, err_msg=name)
    for foot, other in ((0, 1), (1, 0)):
        strikes, offs = gait_cycles.contact_events(t, force_z[:, foot])
        assert len(strikes) == 2
        *_, cycle, stride = gait_cycles.strides(t, strikes, ankle_x[:, foot])[-1]
        assert seen["heel_strikes"][foot] == len(strikes)
        assert seen["last_heel_strike_time"][foot] == pytest.approx(t[strikes[-1]], abs=1e-9)
        assert seen["last_toe_off_time"][foot] == pytest.approx(t[offs[-1]], abs=1e-9)
        assert seen["cycle_time"][foot] == pytest.approx(cycle, abs=1e-9)
        assert seen["stride_length"][foot] == pytest.approx(stride, abs=1e-9)
        step = gait_cycles.step_lengths(strikes, ankle_x[:, foot], ankle_x[:, other])[-1]
        assert seen["step_length"][foot] == pytest.approx(step, abs=1e-9)
        assert seen["contact"][foot] == gait_cycles.in_contact(t, force_z[:, foot])[-1]


# ---- real walks --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def walk_log(scenario):
    result = run.simulate(dataclasses.replace(scenario, duration=4.0))
    assert not result.metrics["fell"]
    return result.log


def test_leaf_system_replays_a_real_walk_like_track_gait(plant, walk_log, scenario):
    """A 4 s default walk's log (foot forces and state every 5 ms) fed sample by sample
    through the system at its default update period, against `track_gait` on the same
    samples with the ankles from `model.replay_points`: the system's outputs at each
    sample time are the record after the sample before it."""
    log = walk_log
    t = log["t"]
    force_z = np.column_stack([log["right_foot_force"][:, 2], log["left_foot_force"][:, 2]])
    _, origins = model.replay_points(log["q"])
    ankle_x = np.column_stack([origins[name][:, 0] for name in model.FOOT_NAMES])
    nominal = scenario.actuation.period
    offline = track_gait(t, force_z, ankle_x, nominal_cycle_time=nominal)

    system = GaitPhaseEstimator(plant, nominal_cycle_time=nominal)
    assert system.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == 1.0 / scenario.log.sample_rate
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    x = np.hstack([log["q"], log["v"]])
    forces = np.hstack([log["right_foot_force"], log["left_foot_force"]])
    online = {name: np.zeros((len(t), 2)) for name in OUTPUTS}
    for k in range(len(t)):
        if k > 0:
            simulator.AdvanceTo(t[k])  # the update at t[k] comes with the next step
            for name in OUTPUTS:
                online[name][k] = system.GetOutputPort(name).Eval(context)
        system.GetInputPort("foot_forces").FixValue(context, forces[k])
        system.GetInputPort("state").FixValue(context, x[k])
        if k == 0:
            simulator.Initialize()
    for name in OUTPUTS:
        expected = offline[name][:-1]
        if name == "phase":
            expected = phase_percent(t[1:, None], heel_strikes=offline["heel_strikes"][:-1],
                                     last_heel_strike_time=offline["last_heel_strike_time"][:-1],
                                     cycle_time=offline["cycle_time"][:-1])
        np.testing.assert_allclose(online[name][1:], expected, atol=1e-6, err_msg=name)
    # Both legs' cycles are the schedule's period: no scuff or lift counts.
    for foot in range(2):
        strikes, _ = gait_cycles.contact_events(t, force_z[:, foot])
        assert len(strikes) >= 2
        np.testing.assert_allclose(np.diff(t[strikes]), nominal, atol=0.06)
        assert online["cycle_time"][-1, foot] == pytest.approx(t[strikes[-1]] - t[strikes[-2]])


def test_analysis_measures_the_estimators_strides(walk_log):
    """gait_metrics.analyze's strikes, strides, steps and cycle times are the estimator's
    record at each confirmed strike, on the same log."""
    log = walk_log
    t = log["t"]
    g = gait_metrics.analyze(log, anthropometry.BODY_MASS_KG * 9.81, skip_cycles=0)
    force_z = np.column_stack([log["right_foot_force"][:, 2], log["left_foot_force"][:, 2]])
    _, origins = model.replay_points(log["q"])
    ankle_x = np.column_stack([origins[name][:, 0] for name in model.FOOT_NAMES])
    offline = track_gait(t, force_z, ankle_x)
    for foot, side, prefix in ((0, "right", ""), (1, "left", "left_")):
        confirmed = np.flatnonzero(np.diff(offline["heel_strikes"][:, foot]) > 0) + 1  # rows of new strikes
        assert len(confirmed) >= 2
        measured = confirmed[1:]  # cycles end at the second strike on
        record = {name: offline[name][:, foot] for name in ("cycle_time", "stride_length", "step_length")}
        np.testing.assert_allclose(g[f"{prefix}cycle_time_s"], record["cycle_time"][measured], atol=1e-12)
        np.testing.assert_allclose(g[f"{prefix}stride_length_m"], record["stride_length"][measured],
                                   atol=1e-12)
        np.testing.assert_allclose(g[f"{side}_step_length_m"], record["step_length"][confirmed], atol=1e-12)
        if foot == 0:  # the cycles run between the right strikes, dated at their onsets
            strike_times = offline["last_heel_strike_time"][confirmed, 0]
            np.testing.assert_array_equal(t[[a for a, _ in g["cycles"]]], strike_times[:-1])
            np.testing.assert_array_equal(t[[b for _, b in g["cycles"]]], strike_times[1:])


def test_the_estimator_in_a_diagram_sees_what_the_log_sees(scenario):
    """The estimator and VectorLogSinks at the log's rate in one simulation (the body
    dropped 3 cm with no joint moments: its feet bounce and scuff as it falls): the
    logged outputs at each sample time are track_gait's record after the sample before."""
    builder = DiagramBuilder()
    plant, _, _ = diagram.make_plant(scenario, builder)
    feet = builder.AddSystem(FootContactForces(plant))
    builder.Connect(plant.get_contact_results_output_port(), feet.GetInputPort("contact_results"))
    h = 1.0 / scenario.log.sample_rate
    estimator = builder.AddSystem(GaitPhaseEstimator(plant, update_period=h))
    builder.Connect(feet.GetOutputPort("foot_forces"), estimator.GetInputPort("foot_forces"))
    builder.Connect(plant.get_state_output_port(), estimator.GetInputPort("state"))
    sources = {"foot_forces": feet.GetOutputPort("foot_forces"), "state": plant.get_state_output_port()}
    sources.update({name: estimator.GetOutputPort(name) for name in OUTPUTS})
    loggers = {}
    for name, port in sources.items():
        loggers[name] = builder.AddSystem(VectorLogSink(port.size(), h))
        builder.Connect(port, loggers[name].get_input_port())
    simulator = Simulator(builder.Build())
    root = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(root)
    x0, _ = diagram.initial_state(plant, scenario)
    plant.SetPositionsAndVelocities(plant_context, x0)
    pelvis = plant.GetBodyByName("pelvis")
    X = plant.GetFreeBodyPose(plant_context, pelvis)
    plant.SetFreeBodyPose(plant_context, pelvis, RigidTransform(X.rotation(), X.translation() + [0, 0, 0.03]))
    simulator.Initialize()
    simulator.AdvanceTo(1.0)
    logged = {name: logger.FindLog(root) for name, logger in loggers.items()}
    t = logged["state"].sample_times()
    data = {name: log.data().T for name, log in logged.items()}
    force_z = data["foot_forces"][:, [2, 5]]
    raw = [len(gait_cycles.contact_events(t, force_z[:, foot], HYSTERESIS)[0]) for foot in range(2)]
    _, origins = model.replay_points(data["state"][:, : plant.num_positions()])
    ankle_x = np.column_stack([origins[name][:, 0] for name in model.FOOT_NAMES])
    offline = track_gait(t, force_z, ankle_x)
    assert np.all(offline["heel_strikes"][-1] >= 1)
    assert sum(raw) > offline["heel_strikes"][-1].sum() + 4  # the bounces the debounce ignores
    for name in OUTPUTS:
        expected = offline[name][:-1]
        if name == "phase":
            expected = phase_percent(t[1:, None], heel_strikes=offline["heel_strikes"][:-1],
                                     last_heel_strike_time=offline["last_heel_strike_time"][:-1],
                                     cycle_time=offline["cycle_time"][:-1])
        np.testing.assert_allclose(data[name][1:], expected, atol=1e-9, err_msg=name)
