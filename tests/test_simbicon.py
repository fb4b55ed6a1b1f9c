"""The SIMBICON controller (controllers/simbicon/): its laws against hand values, the
LeafSystem's output
against PD moments worked out by hand, bad params as one-line errors, and a short walk
with no hand on the HAT."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from biped_drake import control, run
from biped_drake.actuators import actuator_moment
from biped_drake.config import ConfigError, load_scenario
from biped_drake.controllers import simbicon
from biped_drake.diagram import initial_state
from biped_drake.sensors import Kinematics

SCENARIO = Path(__file__).parent.parent / "scripts" / "hand_free" / "simbicon.yaml"


# ---------------------------------------------------------------- the step


def step(stance=0, since=0.0, lifted=False, *, t, contact):
    return simbicon.step_update(stance, since, lifted, t=t, swing_contact=contact, step_time_min=0.3,
                                step_time_max=0.7)


def test_a_step_ends_at_the_swing_foots_touchdown_after_the_shortest_step():
    assert step(t=0.2, contact=False) == (0, 0.0, True)  # lifted, too early to land
    assert step(lifted=True, t=0.25, contact=True) == (0, 0.0, True)  # touched before step_time_min
    assert step(lifted=True, t=0.3, contact=True) == (1, 0.3, False)  # the legs swap


def test_a_foot_that_never_lifted_does_not_end_the_step():
    """At the start both feet carry weight: the trailing foot's contact is no touchdown."""
    assert step(t=0.5, contact=True) == (0, 0.0, False)


def test_the_longest_step_ends_whatever_the_foot_does():
    assert step(stance=1, since=1.0, t=1.7, contact=False) == (0, 1.7, False)
    assert step(stance=1, since=1.0, t=1.69, contact=False) == (1, 1.0, True)


# ---------------------------------------------------------------- the laws


def test_foot_placement_is_simbicons_linear_law():
    assert simbicon.foot_placement(0.1, 0.5, 0.2, 0.04, 1.0) == pytest.approx(0.1 + 0.02 + 0.2)


def test_beyond_band_is_the_velocitys_part_past_the_band():
    assert simbicon.beyond_band(0.5, 0.3) == pytest.approx(0.2)
    assert simbicon.beyond_band(-0.5, 0.3) == pytest.approx(-0.2)
    assert simbicon.beyond_band(0.29, 0.3) == 0.0 and simbicon.beyond_band(-0.3, 0.3) == 0.0
    assert simbicon.beyond_band(0.4, 0.0) == 0.4


def _thigh_direction(flexion, adduction, side, roll, pitch):
    """The swing thigh's downward unit vector in world, from model.py's axes: the pelvis
    turned by roll about x, then pitch about y; the hip by flexion about -y, then
    adduction about +x (right) or -x (left)."""
    mirror = 1.0 if side == 0 else -1.0
    R_WP = RollPitchYaw(roll, pitch, 0.0).ToRotationMatrix().matrix()
    c, s = np.cos(-flexion), np.sin(-flexion)
    R_flex = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    c, s = np.cos(mirror * adduction), np.sin(mirror * adduction)
    R_add = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    return R_WP @ R_flex @ R_add @ np.array([0.0, 0.0, -1.0])


@pytest.mark.parametrize("side", [0, 1])
def test_swing_hip_angles_point_the_thigh_as_asked_in_the_world(side):
    # Sagittally alone: the thigh 0.3 rad forward of vertical from a pelvis pitched 0.1.
    flexion, adduction = simbicon.swing_hip_angles(0.3, 0.0, swing=side, pelvis_pitch=0.1, pelvis_roll=0.0)
    assert (flexion, adduction) == pytest.approx((0.4, 0.0))
    down = _thigh_direction(flexion, adduction, side, 0.0, 0.1)
    assert np.arctan2(down[0], -down[2]) == pytest.approx(0.3)
    # Sideways alone: 0.05 rad toward +y from a pelvis rolled 0.02 rad.
    flexion, adduction = simbicon.swing_hip_angles(0.0, 0.05, swing=side, pelvis_pitch=0.0, pelvis_roll=0.02)
    assert adduction == pytest.approx(0.03 if side == 0 else -0.03)
    down = _thigh_direction(flexion, adduction, side, 0.02, 0.0)
    assert np.arctan2(down[1], -down[2]) == pytest.approx(0.05)


def test_a_hips_joint_moments_are_its_moments_parts_along_their_axes():
    """Axes flexion x, adduction y and a rotation axis tilted to (0.6, 0, 0.8), joint moments
    (-11, -22, 5): the moment M on the thigh has M·axis = each joint's moment, so M_x = -11,
    M_y = -22 and 0.6·(-11) + 0.8·M_z = 5, M_z = 14.5 (A·τ would give (-8, -22, 4))."""
    axes = np.column_stack([[1.0, 0, 0], [0, 1.0, 0], [0.6, 0, 0.8]])
    moment = simbicon.hip_moment(axes, np.array([-11.0, -22.0, 5.0]))
    np.testing.assert_allclose(moment, [-11.0, -22.0, 14.5])
    np.testing.assert_allclose(axes.T @ moment, [-11.0, -22.0, 5.0])


def test_the_stance_hip_gives_the_trunk_moment_and_takes_the_swing_hips_reaction():
    rng = np.random.default_rng(3)
    A_st, A_sw = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))  # not orthogonal, as adducted hips' are not
    trunk, swing = np.array([10.0, -40.0, 5.0]), np.array([30.0, -8.0, 2.0])
    stance = simbicon.stance_hip_moments(trunk, A_sw, swing, A_st)
    # On the pelvis: minus what each hip puts on its thigh.
    on_pelvis = -simbicon.hip_moment(A_st, stance) - simbicon.hip_moment(A_sw, swing)
    np.testing.assert_allclose(on_pelvis, trunk)
    # Upright, identical axes: the stance hip is minus the trunk's moment minus the swing hip's.
    assert simbicon.stance_hip_moments(trunk, np.eye(3), swing, np.eye(3)) == pytest.approx(-(trunk + swing))


def test_the_speed_goal_ramps_from_the_start_to_the_target():
    assert simbicon.speed_goal(0.0, start=0.5, target=1.3, ramp=0.1) == pytest.approx(0.5)
    assert simbicon.speed_goal(4.0, start=0.5, target=1.3, ramp=0.1) == pytest.approx(0.9)
    assert simbicon.speed_goal(8.0, start=0.5, target=1.3, ramp=0.1) == pytest.approx(1.3)
    assert simbicon.speed_goal(20.0, start=0.5, target=1.3, ramp=0.1) == pytest.approx(1.3)  # held, not passed
    assert simbicon.speed_goal(2.0, start=0.5, target=-0.3, ramp=0.25) == pytest.approx(0.0)  # down, too
    assert simbicon.speed_goal(9.0, start=0.5, target=-0.3, ramp=0.25) == pytest.approx(-0.3)


def test_the_speed_loop_integrates_each_steps_error():
    # A step 0.2 m/s slow moves the integral up by gain x 0.2; a step at the goal leaves it.
    assert simbicon.speed_loop(0.1, goal=1.0, speed=0.8, gain=0.3) == pytest.approx(0.1 + 0.06)
    assert simbicon.speed_loop(0.1, goal=1.0, speed=1.0, gain=0.3) == pytest.approx(0.1)
    assert simbicon.speed_loop(0.0, goal=0.5, speed=0.9, gain=0.5) == pytest.approx(-0.2)


def test_the_speed_loop_cuts_a_strides_error():
    """A stride a push stopped (0 m/s against a goal of 0.9) moves the integral by gain x
    the cut, 0.3 x 0.3, not 0.3 x 0.9; a smaller error is taken whole, either sign."""
    assert simbicon.speed_loop(0.0, goal=0.9, speed=0.0, gain=0.3, error_max=0.3) == pytest.approx(0.09)
    assert simbicon.speed_loop(0.0, goal=0.9, speed=2.0, gain=0.3, error_max=0.3) == pytest.approx(-0.09)
    assert simbicon.speed_loop(0.1, goal=0.9, speed=0.8, gain=0.3, error_max=0.3) == pytest.approx(0.13)
    assert simbicon.speed_loop(0.0, goal=0.9, speed=0.0, gain=0.3) == pytest.approx(0.27)  # None: not cut


def test_the_travel_speed_is_the_paths_not_its_projection_on_the_heading():
    turned = np.array([np.cos(0.25), np.sin(0.25)])  # the trunk yawed 14° off the path
    assert simbicon.travel_speed(np.array([0.6, 0.0]), 0.5, turned) == pytest.approx(1.2)
    assert simbicon.travel_speed(np.array([0.3, 0.4]), 1.0, np.array([1.0, 0.0])) == pytest.approx(0.5)
    assert simbicon.travel_speed(np.array([-0.6, 0.0]), 0.5, turned) == pytest.approx(-1.2)  # walking backward


def test_the_line_turns_the_heading_back_toward_it_within_its_most():
    assert simbicon.line_heading(0.3, gain=0.1, most=0.1) == pytest.approx(-0.03)  # left of it: turn right
    assert simbicon.line_heading(-0.2, gain=0.1, most=0.1) == pytest.approx(0.02)
    assert simbicon.line_heading(-2.0, gain=0.1, most=0.1) == pytest.approx(0.1)  # at most
    assert simbicon.line_heading(5.0, gain=0.1, most=0.05) == pytest.approx(-0.05)
    assert math.copysign(1.0, simbicon.line_heading(0.7, gain=0.0, most=0.1)) == 1.0  # +0.0: as with no line


GAITS = [{"speed": 0.5, "params": {"step_time_min": 0.5, "cd": 0.4}}, {"speed": 1.3, "params": {"step_time_min": 0.3}}]


def test_holding_the_stance_hips_rotation_the_trunks_pitch_and_roll_still_reach_the_pelvis():
    """Stance axes flexion x, adduction y and a rotation axis tilted to (0.6, 0, 0.8) (the
    thigh flexed), the swing hip's axes the world's with moments (1, 2, 3), a trunk moment
    (10, 20, 30) and the rotation joint's own 5 N·m: the thigh gets M = (-11, -22, M_z), the
    trunk's x and y less the swing hip's, with 0.6·(-11) + 0.8·M_z = 5, so M_z = 14.5 and
    τ = AᵀM = (-11, -22, 5); the pelvis then gets the trunk's x and y, 10 and 20 N·m."""
    stance_axes = np.column_stack([[1.0, 0, 0], [0, 1.0, 0], [0.6, 0, 0.8]])
    swing, trunk = np.array([1.0, 2.0, 3.0]), np.array([10.0, 20.0, 30.0])
    tau = simbicon.stance_hip_moments_holding_rotation(trunk, np.eye(3), swing, stance_axes, 5.0)
    np.testing.assert_allclose(tau, [-11.0, -22.0, 5.0])
    thigh = simbicon.hip_moment(stance_axes, tau)
    np.testing.assert_allclose(thigh, [-11.0, -22.0, 14.5])
    np.testing.assert_allclose((-thigh - swing)[:2], [10.0, 20.0])
    # A flexion axis tilted toward y, (0.8, 0.6, 0): the same M, so its moment is
    # 0.8·(-11) + 0.6·(-22) = -22.
    stance_axes[:, 0] = [0.8, 0.6, 0.0]
    tau = simbicon.stance_hip_moments_holding_rotation(trunk, np.eye(3), swing, stance_axes, 5.0)
    np.testing.assert_allclose(tau, [-22.0, -22.0, 5.0])
    np.testing.assert_allclose((-simbicon.hip_moment(stance_axes, tau) - swing)[:2], [10.0, 20.0])
    # Its toes: the right hip's internal rotation turns them left (+z), the left's right.
    assert simbicon.swing_hip_rotation_target(0.2, swing=0) == 0.2
    assert simbicon.swing_hip_rotation_target(0.2, swing=1) == -0.2


def test_holding_the_vertical_the_stance_thigh_gets_only_the_holds_moment_about_it():
    """As above (the rotation axis along a flexed thigh, (0.6, 0, 0.8)) with 4 N·m asked about
    the vertical: M = (-11, -22, 4) and τ = AᵀM = (-11, -22, 0.6·(-11) + 0.8·4 = -3.4).
    Holding the rotation joint's moment at 4 instead gives the thigh M_z = (4 + 6.6) / 0.8
    = 13.25 N·m about the vertical, the foot's friction to hold."""
    stance_axes = np.column_stack([[1.0, 0, 0], [0, 1.0, 0], [0.6, 0, 0.8]])
    swing, trunk = np.array([1.0, 2.0, 3.0]), np.array([10.0, 20.0, 30.0])
    tau = simbicon.stance_hip_moments_holding_vertical(trunk, np.eye(3), swing, stance_axes, 4.0)
    np.testing.assert_allclose(tau, [-11.0, -22.0, -3.4])
    thigh = simbicon.hip_moment(stance_axes, tau)
    np.testing.assert_allclose((-thigh - swing)[:2], [10.0, 20.0])  # the trunk's pitch and roll
    assert thigh[2] == pytest.approx(4.0)
    held = simbicon.stance_hip_moments_holding_rotation(trunk, np.eye(3), swing, stance_axes, 4.0)
    assert simbicon.hip_moment(stance_axes, held)[2] == pytest.approx(13.25)


def test_foot_clearance_keeps_the_swing_ankle_outward_of_the_stance_ankle():
    """The left hip at y 0.1 m, the right (stance) ankle at 0.05, 0.1 m clearance and a 0.9 m
    leg: the ankle must land at 0.15 or more, so the thigh at asin(0.05 / 0.9) = 0.05558 rad
    toward +y at least; a target further out is kept. The right leg mirrored."""
    bound = math.asin(0.05 / 0.9)
    kept = dict(hip=0.1, stance_ankle=0.05, clearance=0.1, reach=0.9)
    assert simbicon.foot_clearance(0.0, outward=1, **kept) == pytest.approx(bound)
    assert simbicon.foot_clearance(-0.3, outward=1, **kept) == pytest.approx(bound)
    assert simbicon.foot_clearance(0.2, outward=1, **kept) == 0.2
    mirrored = dict(hip=-0.1, stance_ankle=-0.05, clearance=0.1, reach=0.9)
    assert simbicon.foot_clearance(0.0, outward=-1, **mirrored) == pytest.approx(-bound)
    assert simbicon.foot_clearance(-0.2, outward=-1, **mirrored) == -0.2
    # Out of the leg's reach: the thigh sideways, as far as it goes.
    assert simbicon.foot_clearance(0.0, outward=1, hip=0.0, stance_ankle=1.0, clearance=0.1,
                                   reach=0.9) == pytest.approx(math.pi / 2)


def test_a_gait_between_two_speeds_is_their_params_interpolated():
    p = simbicon.load_params({"speed_target": 1.0, "cd": 0.8, "gaits": GAITS})
    assert [g.speed for g in p.gaits] == [0.5, 1.3]
    at = simbicon.gait_at(p, 0.9)  # halfway
    assert at.step_time_min == pytest.approx(0.4)
    assert at.cd == pytest.approx(0.6)  # the 1.3 m/s gait does not name cd: it takes p's 0.8
    assert simbicon.gait_at(p, 0.2).step_time_min == pytest.approx(0.5)  # held below the first
    assert simbicon.gait_at(p, 2.0).cd == pytest.approx(0.8)  # and beyond the last
    assert simbicon.gait_at(p, 0.9).hip_kp == p.hip_kp  # what no gait names is p's
    no_gaits = simbicon.load_params({})
    assert simbicon.gait_at(no_gaits, 0.9) is no_gaits


def test_the_trunk_turns_against_the_legs():
    # Right hip flexed 0.3, left extended 0.1 (the right leg forward): at gain 0.15 the HAT
    # turns right on the pelvis by 0.15·(-0.1 - 0.3); the rate likewise.
    twist, rate = simbicon.trunk_counter_rotation(0.15, np.array([0.3, -0.1]), np.array([1.0, -0.5]))
    assert twist == pytest.approx(-0.06)
    assert rate == pytest.approx(0.15 * (-0.5 - 1.0))
    assert simbicon.trunk_counter_rotation(0.0, np.array([0.3, -0.1]), np.array([1.0, -0.5])) == (0.0, 0.0)


def test_pd():
    assert simbicon.pd(300.0, 30.0, 0.5, 0.3, 2.0) == pytest.approx(300 * 0.2 - 60)


# ---------------------------------------------------------------- params


@pytest.mark.parametrize("params, message", [
    ({"cdd": 0.5}, "cdd"),
    ({"hip_kp": -1.0}, "controller.params.hip_kp must be >= 0"),
    ({"lateral_cv_push": -0.1}, "controller.params.lateral_cv_push must be >= 0"),
    ({"lateral_push_band": -0.1}, "controller.params.lateral_push_band must be >= 0"),
    ({"stiffness": 0.0}, "controller.params.stiffness must be > 0"),
    ({"step_time_min": 0.5, "step_time_max": 0.4}, "step_time_max (0.4) must be >= step_time_min (0.5)"),
    ({"first_stance": "middle"}, "first_stance must be 'right' or 'left'"),
    ({"stance_hip_yaw": "foot"}, "controller.params.stance_hip_yaw must be one of trunk, leg, vertical, got 'foot'"),
    ({"cd": float("nan")}, "controller.params.cd must be finite"),
    ({"speed_ramp": 0.0}, "controller.params.speed_ramp must be > 0"),
    ({"speed_ki": -0.1}, "controller.params.speed_ki must be >= 0"),
    ({"line_gain": -0.1}, "controller.params.line_gain must be >= 0"),
    ({"speed_error_max": 0.0}, "controller.params.speed_error_max must be > 0 m/s (or null: off), got 0.0"),
    ({"speed_error_max": float("nan")}, "controller.params.speed_error_max must be finite"),
    ({"line_yaw_max": -0.1}, "controller.params.line_yaw_max must be >= 0"),
    ({"line_yaw_max": 2.0}, "controller.params.line_yaw_max must be < 1.5708 rad"),
    ({"speed_target": 1.0, "gaits": [{"speed": 1.0, "params": {"line_yaw_max": 2.0}}]},
     "gaits: line_yaw_max must be < 1.5708 rad (further, the walk heads away from its line), got 2.0 at 1.0 m/s"),
    ({"speed_target": float("inf")}, "controller.params.speed_target must be finite"),
    ({"foot_clearance": -0.01}, "controller.params.foot_clearance must be >= 0 m (or null: off), got -0.01"),
    ({"foot_clearance": float("nan")}, "controller.params.foot_clearance must be finite"),
    ({"speed_target": 1.0, "speed_reference": 0.2}, "set speed_target"),
    ({"gaits": GAITS}, "gaits: a gait is chosen by the speed loop's goal; set speed_target"),
    ({"speed_target": 1.0, "gaits": GAITS[::-1]}, "gaits: the speeds must be finite and increasing"),
    ({"speed_target": 1.0, "gaits": [{"speed": 1.0, "params": {"cdd": 0.1}}]}, "gaits[0].params.cdd: not a param"),
    ({"speed_target": 1.0, "gaits": [{"speed": 1.0, "params": {"speed_ramp": 0.1}}]}, "speed_ramp: not a param"),
    ({"speed_target": 1.0, "gaits": [{"speed": 1.0, "params": {"hip_kp": -5.0}}]},
     "gaits: hip_kp must be >= 0, got -5.0 at 1.0 m/s"),
    ({"speed_target": 1.0, "gaits": [{"speed": 1.0, "params": {"step_time_min": 0.9}}]},
     "step_time_max (0.7) must be >= step_time_min (0.9) at 1.0 m/s"),
    ({"speed_target": 1.0, "gaits": [{"speed": 1.0, "spede": 2}]}, "spede"),
    ({"speed_target": 1.0, "gaits": [{"params": {"cv": 0.3}}]}, "gaits[0].speed: every gait needs its speed"),
])
def test_bad_params_are_one_line_errors(params, message):
    with pytest.raises(ConfigError, match="^controller.params") as e:
        simbicon.load_params(params)
    assert message in str(e.value) and "\n" not in str(e.value)


def test_bad_params_fail_the_walk_command_in_one_line(tmp_path):
    config = tmp_path / "bad.yaml"
    config.write_text("controller: {factory: simbicon, params: {knee_kd: -5}}\n")
    r = subprocess.run([sys.executable, "-m", "biped_drake.cli", "walk", "--config", str(config), "--duration", "0.1",
                        "--out", str(tmp_path / "out"), "--quiet", "--no-replay"], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "controller.params.knee_kd must be >= 0" in r.stderr


# ---------------------------------------------------------------- the system


@pytest.fixture(scope="module")
def system(walker):
    return simbicon.make(walker)


def test_shipped_under_its_short_name():
    assert control.resolve_factory("simbicon") is simbicon.make


def test_ports(system, walker):
    assert system.GetOutputPort("activation").size() == 2 * walker.n
    sizes = {system.get_input_port(i).get_name(): system.get_input_port(i).size()
             for i in range(system.num_input_ports())}
    assert sizes == {"state": 39, "contact": 2, "body_poses": 0, "body_spatial_velocities": 0, "center_of_mass": 6}


def _context_at(system, plant, x, contact):
    """`system`'s context with its inputs from the sensed state `x`: (context, the centre of
    mass [x, y, z, vx, vy, vz], the HAT's heading as a unit x-y vector)."""
    context = system.CreateDefaultContext()
    kinematics = Kinematics(plant)
    kinematics_context = kinematics.CreateDefaultContext()
    kinematics.get_input_port().FixValue(kinematics_context, x)
    system.GetInputPort("state").FixValue(context, x)
    system.GetInputPort("contact").FixValue(context, contact)
    for name in ("body_poses", "body_spatial_velocities", "center_of_mass"):
        system.GetInputPort(name).FixValue(context, kinematics.GetOutputPort(name).Eval(kinematics_context))
    poses = kinematics.GetOutputPort("body_poses").Eval(kinematics_context)
    yaw = RollPitchYaw(poses[plant.GetBodyByName("hat").index()].rotation()).yaw_angle()
    return context, kinematics.GetOutputPort("center_of_mass").Eval(kinematics_context), np.array(
        [np.cos(yaw), np.sin(yaw)])


def _given_at_start(system, walker, plant, x):
    """The joint moments (N·m) the actuators give for `system`'s activation at the sensed
    state `x` in left stance (the right foot lifted), and the joint angles and rates."""
    context, _, _ = _context_at(system, plant, x, contact=[0.0, 1.0])
    activation = system.GetOutputPort("activation").Eval(context)
    theta, omega = x[walker.q_index], x[walker.rate_index]
    theta_ref, _ = walker.setpoints(activation)
    return actuator_moment(flexor_moment=activation[:walker.n], extensor_moment=activation[walker.n:], theta=theta,
                           omega=omega, theta_ref=theta_ref, p=walker.actuator), theta, omega


def test_the_swing_knee_and_ankle_get_their_pd_moments(system, walker, plant, scenario):
    """At the start (left stance, early swing) the right knee is asked for
    knee_kp·(swing_knee_early - θ) - knee_kd·ω, and the right ankle for its PD with the
    swing foot's damping."""
    x, _ = initial_state(plant, scenario)
    names = plant.GetVelocityNames(add_model_instance_prefix=False)
    nq = plant.num_positions()
    x[nq + names.index("right_knee_w")] = 1.5
    x[nq + names.index("right_ankle_w")] = -2.0
    given, theta, omega = _given_at_start(system, walker, plant, x)
    p = system._p
    knee, ankle = walker.index("right_knee"), walker.index("right_ankle")
    assert given[knee] == pytest.approx(p.knee_kp * (p.swing_knee_early - theta[knee]) - p.knee_kd * 1.5, abs=1e-3)
    assert given[ankle] == pytest.approx(p.ankle_kp * (p.swing_ankle - theta[ankle]) + p.swing_ankle_kd * 2.0,
                                         abs=1e-3)


def test_the_counter_rotations_signs_in_the_model(plant):
    """The law's convention in the model: + lumbar axial rotation turns the HAT left (its yaw
    +), and + hip flexion moves either foot forward (+x); so a right leg forward, which the
    law meets with a twist of gain·(left - right) < 0, turns the HAT right."""
    context = plant.CreateDefaultContext()

    def pose(body):
        return plant.GetBodyByName(body).EvalPoseInWorld(context)

    hat_yaw, feet_x = RollPitchYaw(pose("hat").rotation()).yaw_angle(), [pose(f"{s}_foot").translation()[0]
                                                                          for s in simbicon.SIDES]
    plant.GetJointByName("lumbar_axial_rotation").set_angle(context, 0.1)
    for side in simbicon.SIDES:
        plant.GetJointByName(f"{side}_hip_flexion").set_angle(context, 0.3)
    assert RollPitchYaw(pose("hat").rotation()).yaw_angle() == pytest.approx(hat_yaw + 0.1)
    assert all(pose(f"{s}_foot").translation()[0] > x + 0.2 for s, x in zip(simbicon.SIDES, feet_x))


def test_the_lumbar_turns_the_hat_against_the_legs(walker, plant, scenario):
    """With trunk_counter_rotation the lumbar's axial rotation is asked for
    lumbar_kp·(twist - θ) + lumbar_kd·(twist rate - ω), the twist the law's from the hips'
    flexion; off, lumbar_kp·(0 - θ) - lumbar_kd·ω."""
    x, _ = initial_state(plant, scenario)
    names = plant.GetVelocityNames(add_model_instance_prefix=False)
    nq = plant.num_positions()
    x[nq + names.index("right_hip_flexion_w")] = 1.0
    x[nq + names.index("left_hip_flexion_w")] = -0.5
    x[nq + names.index("lumbar_axial_rotation_w")] = 0.2
    axial, right, left = (walker.index(j) for j in ("lumbar_axial_rotation", "right_hip_flexion", "left_hip_flexion"))
    for gain in (0.0, 0.15):
        turning = simbicon.make(walker, trunk_counter_rotation=gain)
        given, theta, omega = _given_at_start(turning, walker, plant, x)
        p = turning._p
        twist = gain * (theta[left] - theta[right])
        assert theta[right] != theta[left]  # the start's posture: the legs apart
        assert given[axial] == pytest.approx(
            p.lumbar_kp * (twist - theta[axial]) + p.lumbar_kd * (gain * (-0.5 - 1.0) - 0.2), abs=1e-3)


def test_the_swing_hip_is_kept_from_crossing_the_stance_foot(walker, plant, scenario):
    """At the start (left stance) with the centre of mass moving 1 m/s to the left, the law
    swings the right foot toward the left one; with foot_clearance 0.1 m the right hip's
    adduction is asked toward the bound: the thigh's world angle at which the right ankle
    lands 0.1 m right of the left ankle, from the hip's and the ankles' positions."""
    x, context_plant = initial_state(plant, scenario)
    nq = plant.num_positions()
    x[nq + plant.GetVelocityNames(add_model_instance_prefix=False).index("pelvis_vy")] = 1.0
    plant.SetPositionsAndVelocities(context_plant, x)
    hip = plant.GetJointByName("right_hip_flexion").frame_on_parent().CalcPoseInWorld(context_plant).translation()
    right, left = (plant.GetBodyByName(f"{side}_foot").EvalPoseInWorld(context_plant).translation()
                   for side in ("right", "left"))
    pelvis = RollPitchYaw(plant.GetBodyByName("pelvis").EvalPoseInWorld(context_plant).rotation())
    hat_yaw = RollPitchYaw(plant.GetBodyByName("hat").EvalPoseInWorld(context_plant).rotation()).yaw_angle()
    assert abs(hat_yaw) < 1e-12  # so y is the heading frame's lateral axis
    bound = math.asin((left[1] - 0.1 - hip[1]) / np.linalg.norm(right - hip))
    theta, omega = x[walker.q_index], x[walker.rate_index]
    adduction = walker.index("right_hip_adduction")
    asked = {}
    for clearance in (None, 0.1):
        system = simbicon.make(walker, foot_clearance=clearance)
        asked[clearance] = _given_at_start(system, walker, plant, x)[0][adduction]
    p = system._p
    _, target = simbicon.swing_hip_angles(0.0, bound, swing=0, pelvis_pitch=pelvis.pitch_angle(),
                                          pelvis_roll=pelvis.roll_angle())
    expected = p.hip_kp * (target - theta[adduction]) - p.hip_kd * omega[adduction]
    assert asked[0.1] == pytest.approx(expected, abs=1e-3)
    assert asked[None] > asked[0.1] + 50  # the law alone adducts it, toward the left foot


def test_a_sideways_velocity_past_the_band_moves_the_swing_foot_further(walker, plant, scenario):
    """At the start (left stance) with the body moving 0.4 m/s to the left, lateral_cv_push
    0.5 with a band of 0.3 m/s asks the right hip's adduction for hip_kp·0.5·(0.4 - 0.3)
    more (the swing thigh's sideways target 0.05 rad further toward +y, the right hip's
    adduction +); with the band at 0.5 m/s, nothing more."""
    x, _ = initial_state(plant, scenario)
    nq = plant.num_positions()
    x[nq + plant.GetVelocityNames(add_model_instance_prefix=False).index("pelvis_vy")] = 0.4
    adduction = walker.index("right_hip_adduction")
    asked = {push: _given_at_start(simbicon.make(walker, lateral_cv_push=gain, lateral_push_band=band), walker,
                                   plant, x)[0][adduction]
             for push, (gain, band) in {"off": (0.0, 0.3), "on": (0.5, 0.3), "wide": (0.5, 0.5)}.items()}
    p = simbicon.load_params({})  # the params the three controllers share but for the push term
    assert asked["on"] - asked["off"] == pytest.approx(p.hip_kp * 0.5 * 0.1, abs=1e-3)
    assert asked["wide"] == asked["off"]


@pytest.mark.parametrize("cut, first, second", [(None, -0.025, -0.05), (0.1, 0.0, 0.0)])
def test_at_a_swap_the_speed_loop_takes_the_strides_mean_speed(walker, plant, scenario, cut, first, second):
    """A left stance that began at 0 s with the centre of mass 0.3 m behind, ending at
    0.4 s: the goal is 0.5 + 0.25·0.4 = 0.6 m/s. The first step alone went 0.75 m/s, so the
    integral moves from 0.05 by 0.5·(0.6 - 0.75) to -0.025, and the next step starts here.
    With a step before it that began at -0.4 s 0.64 m behind, the stride went 0.8 m/s: -0.05.
    With speed_error_max 0.1 each error is cut to -0.1: 0.05 - 0.05 = 0 both times."""
    system = simbicon.make(walker, speed_target=1.0, speed_ki=0.5, speed_ramp=0.25, speed_error_max=cut)
    # The lifted right foot lands.
    context, com, heading = _context_at(system, plant, initial_state(plant, scenario)[0], contact=[1.0, 1.0])
    behind = com[:2] - 0.3 * heading
    step, first_speed, stride, integral = range(4)  # the discrete state's groups, in the order declared
    context.SetTime(0.4)
    context.SetDiscreteState(step, [1.0, 0.0, 1.0])
    context.SetDiscreteState(first_speed, [0.5])
    context.SetDiscreteState(stride, [*behind, np.nan, np.nan, np.nan])
    context.SetDiscreteState(integral, [0.05])
    after = system.EvalUniquePeriodicDiscreteUpdate(context)
    assert after.get_vector(step).value() == pytest.approx([0.0, 0.4, 0.0])
    assert after.get_vector(stride).value() == pytest.approx([com[0], com[1], *behind, 0.0])
    assert after.get_vector(integral).value() == pytest.approx([first])
    assert after.get_vector(first_speed).value() == pytest.approx([0.5])  # kept from the first sample
    stride_start = com[:2] - 0.64 * heading
    context.SetDiscreteState(stride, [*behind, *stride_start, -0.4])
    assert system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(integral).value() == pytest.approx([second])


def test_the_system_takes_the_gait_at_the_loops_goal(walker, plant, scenario):
    """At the start the goal is the start's 0.5 m/s: the system with gaits gives what one
    built with the 0.5 m/s gait's params gives."""
    x = initial_state(plant, scenario)[0]
    with_gaits = simbicon.make(walker, speed_target=1.3, gaits=GAITS)
    as_first = simbicon.make(walker, speed_target=1.3, step_time_min=0.5, cd=0.4)
    plain = simbicon.make(walker, speed_target=1.3)
    out = [system.GetOutputPort("activation").Eval(_context_at(system, plant, x, contact=[0.0, 1.0])[0])
           for system in (with_gaits, as_first, plain)]
    np.testing.assert_array_equal(out[0], out[1])
    assert not np.array_equal(out[0], out[2])  # cd matters here: the gait is not ignored
    # At 1.6 s the goal has ramped (0.25 m/s²) to 0.9 m/s, halfway between the gaits.
    cd = 0.4 + 0.5 * (simbicon.SimbiconParams().cd - 0.4)  # the 1.3 m/s gait takes the params' cd
    halfway = simbicon.make(walker, speed_target=1.3, step_time_min=0.4, cd=cd)
    contexts = [_context_at(system, plant, x, contact=[0.0, 1.0])[0] for system in (with_gaits, halfway)]
    for context in contexts:
        context.SetTime(1.6)
    np.testing.assert_allclose(with_gaits.GetOutputPort("activation").Eval(contexts[0]),
                               halfway.GetOutputPort("activation").Eval(contexts[1]), rtol=1e-9, atol=1e-9)


def test_the_line_is_the_first_samples_and_each_swap_steers_toward_it(walker, plant, scenario):
    """With line_gain 0.2: the first sample keeps the centre of mass's y as the line; at a
    swap 0.25 m to its left the heading target is -0.05 rad, and between swaps it holds."""
    system = simbicon.make(walker, line_gain=0.2)
    context, com, _ = _context_at(system, plant, initial_state(plant, scenario)[0], contact=[0.0, 1.0])
    step, line = 0, 4  # the discrete state's groups, in the order declared
    assert system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(line).value() == pytest.approx([com[1], 0.0])
    context.SetDiscreteState(line, [com[1] - 0.25, 0.03])
    context.SetTime(0.2)  # within the shortest step: no swap
    assert system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(line).value() == pytest.approx(
        [com[1] - 0.25, 0.03])
    context, _, _ = _context_at(system, plant, initial_state(plant, scenario)[0], contact=[1.0, 1.0])
    context.SetDiscreteState(step, [1.0, 0.0, 1.0])  # the lifted right foot lands
    context.SetDiscreteState(line, [com[1] - 0.25, 0.03])
    context.SetTime(0.4)
    after = system.EvalUniquePeriodicDiscreteUpdate(context)
    assert after.get_vector(step).value()[0] == 0.0
    assert after.get_vector(line).value() == pytest.approx([com[1] - 0.25, -0.05])
    # With the gain 0 (a gait's, say) the line is still kept, and a swap heads world +x.
    off = simbicon.make(walker)
    context, _, _ = _context_at(off, plant, initial_state(plant, scenario)[0], contact=[1.0, 1.0])
    assert off.EvalUniquePeriodicDiscreteUpdate(context).get_vector(line).value() == pytest.approx([com[1], 0.0])
    context.SetDiscreteState(step, [1.0, 0.0, 1.0])
    context.SetDiscreteState(line, [com[1] - 0.25, 0.03])
    context.SetTime(0.4)
    assert off.EvalUniquePeriodicDiscreteUpdate(context).get_vector(line).value() == pytest.approx(
        [com[1] - 0.25, 0.0])


def _turned(plant, x, yaw):
    """The sensed state `x` with the whole body turned by `yaw` (rad) about world z."""
    nq = plant.num_positions()
    turn = RollPitchYaw(0.0, 0.0, yaw).ToQuaternion()
    R = turn.rotation()
    turned = x.copy()
    q = x[:4]
    turned[:4] = [turn.w() * q[0] - turn.z() * q[3], turn.w() * q[1] - turn.z() * q[2],
                  turn.w() * q[2] + turn.z() * q[1], turn.w() * q[3] + turn.z() * q[0]]  # turn ⊗ q
    turned[4:7] = R @ x[4:7]
    turned[nq:nq + 3], turned[nq + 3:nq + 6] = R @ x[nq:nq + 3], R @ x[nq + 3:nq + 6]  # world ω and v
    return turned


def test_the_heading_target_turns_the_trunks_reference_about_the_vertical(walker, plant, scenario):
    """The whole body yawed by 0.2 rad about world z with the heading target at 0.2 asks
    what the body unturned asks with the target at 0: the trunk's reference, its lean with
    it (about the turned trunk's own side axis), turned about the vertical."""
    system = simbicon.make(walker, line_gain=0.1, torso_lean=0.08)
    x = initial_state(plant, scenario)[0]
    names = plant.GetPositionNames(add_model_instance_prefix=False)
    assert names[:7] == ["pelvis_qw", "pelvis_qx", "pelvis_qy", "pelvis_qz", "pelvis_x", "pelvis_y", "pelvis_z"]
    turned = _turned(plant, x, 0.2)
    context, _, heading = _context_at(system, plant, turned, contact=[0.0, 1.0])
    assert heading == pytest.approx([np.cos(0.2), np.sin(0.2)], abs=0.02)
    line = 4  # the discrete state's group
    context.SetDiscreteState(line, [0.0, 0.2])
    straight, _, _ = _context_at(system, plant, x, contact=[0.0, 1.0])
    asked = [system.GetOutputPort("activation").Eval(c) for c in (context, straight)]
    np.testing.assert_allclose(asked[0], asked[1], rtol=1e-7, atol=1e-7)
    # The turned body held to world +x instead: its stance (left) hip is asked to turn it back.
    context.SetDiscreteState(line, [0.0, 0.0])
    theta_ref = [walker.setpoints(a)[0] for a in (system.GetOutputPort("activation").Eval(context), asked[1])]
    rotation = walker.index("left_hip_rotation")
    assert abs(theta_ref[0][rotation] - theta_ref[1][rotation]) > 0.05


def test_with_the_leg_holding_its_rotation_the_swing_foot_steers(walker, plant, scenario):
    """stance_hip_yaw leg, the body turned 0.2 rad left of its heading target (world +x) at
    the start (left stance): the swing (right) hip is asked to rotate toward -0.2 rad, its
    toes back to +x, and the stance (left) hip to hold its rotation at 0, each by the PD of
    hip_rotation_kp and _kd; the trunk's servo no longer reaches the stance hip's rotation."""
    system = simbicon.make(walker, stance_hip_yaw="leg")
    x = _turned(plant, initial_state(plant, scenario)[0], 0.2)
    nq = plant.num_positions()
    names = plant.GetVelocityNames(add_model_instance_prefix=False)
    x[nq + names.index("left_hip_rotation_w")] = 0.5
    given, theta, omega = _given_at_start(system, walker, plant, x)
    p = system._p
    right, left = walker.index("right_hip_rotation"), walker.index("left_hip_rotation")
    assert given[right] == pytest.approx(p.hip_rotation_kp * (-0.2 - theta[right]) - p.hip_rotation_kd * omega[right],
                                         abs=1e-3)
    assert given[left] == pytest.approx(p.hip_rotation_kp * (0.0 - theta[left]) - p.hip_rotation_kd * 0.5, abs=1e-3)


def test_holding_the_vertical_the_stance_thigh_gets_only_the_holds_twist(walker, plant, scenario):
    """stance_hip_yaw vertical, the stance (left) hip flexed 0.4 rad and abducted 0.1 rad,
    its rotation at 0.05 rad turning at 0.3 rad/s: the moment its three joints put on the
    thigh (`hip_moment`) has, about world z, the hold's PD, hip_rotation_kp·(0 - 0.05) -
    hip_rotation_kd·0.3, times the rotation axis's z; in leg mode the rotation joint alone
    gives the PD and the thigh gets another moment about z."""
    x, context_plant = initial_state(plant, scenario)
    nq = plant.num_positions()
    positions = plant.GetPositionNames(add_model_instance_prefix=False)
    for name, angle in (("left_hip_flexion_q", 0.4), ("left_hip_adduction_q", -0.1), ("left_hip_rotation_q", 0.05)):
        x[positions.index(name)] = angle
    x[nq + plant.GetVelocityNames(add_model_instance_prefix=False).index("left_hip_rotation_w")] = 0.3
    plant.SetPositionsAndVelocities(context_plant, x)
    joints = [plant.GetJointByName(f"left_hip_{d}") for d in ("flexion", "adduction", "rotation")]
    axes = np.column_stack([j.frame_on_parent().CalcPoseInWorld(context_plant).rotation() @ j.revolute_axis()
                            for j in joints])
    stance = [walker.index(f"left_hip_{d}") for d in ("flexion", "adduction", "rotation")]
    about_z = {}
    for mode in ("vertical", "leg"):
        system = simbicon.make(walker, stance_hip_yaw=mode)
        given, _, _ = _given_at_start(system, walker, plant, x)
        hold = system._p.hip_rotation_kp * (0.0 - 0.05) - system._p.hip_rotation_kd * 0.3
        about_z[mode] = simbicon.hip_moment(axes, given[stance])[2]
        if mode == "leg":
            assert given[stance[2]] == pytest.approx(hold, abs=1e-3)
    assert about_z["vertical"] == pytest.approx(axes[2, 2] * hold, abs=1e-3)
    assert about_z["vertical"] == pytest.approx(7.33, abs=0.01)
    assert about_z["leg"] == pytest.approx(29.6, abs=0.1)  # docs/hand_free.md cites both


def test_the_first_sample_keeps_the_start_speed(walker, plant, scenario):
    """At t = 0 the centre of mass's forward speed is kept: the loop's goal ramps from it."""
    system = simbicon.make(walker, speed_target=1.0)
    context, com, heading = _context_at(system, plant, initial_state(plant, scenario)[0], contact=[0.0, 1.0])
    first = system.EvalUniquePeriodicDiscreteUpdate(context).get_vector(1).value()
    assert first == pytest.approx([heading @ com[3:5]])
    assert heading @ com[3:5] == pytest.approx(scenario.initial_state.forward_speed, rel=0.05)


@pytest.mark.parametrize("factory, played", [("", True), ("balance", True), ("stride", True), ("simbicon", False)])
def test_only_a_controller_that_reads_the_schedule_plays_it(factory, played):
    """The open loop and the controllers that read the schedule's activation or phase walk
    on its clock (the cycle check holds them to it); SIMBICON keeps its own."""
    from biped_drake.diagram import build_diagram

    scenario = load_scenario()
    scenario.controller.factory = factory
    assert build_diagram(scenario, log=False).plays_schedule is played


# ---------------------------------------------------------------- closed loop


def test_the_speed_loop_slows_the_walk_to_its_target():
    """The hand-free walk, 1.0 m/s on its own, held to 0.6 m/s by the loop: from 0.5 m/s at
    the start its steps average within 0.1 m/s of the goal over the last 3 of 10 s."""
    scenario = load_scenario(SCENARIO)
    scenario.duration = 10.0
    scenario.controller.params.update(cv=0.3, speed_target=0.6)
    result = run.simulate(scenario)
    assert not result.metrics["fell"]
    t = result.log["t"]
    x = result.log["q"][:, list(result.log["position_names"]).index("pelvis_x")]
    late = t >= 7.0
    speed = (x[late][-1] - x[late][0]) / (t[late][-1] - t[late][0])
    assert speed == pytest.approx(0.6, abs=0.1)


def test_a_short_walk_with_no_hand():
    """The shipped hand-free scenario walks its first 4 s (about twelve steps) on its own
    actuators, every HAT gain 0, 3 m from a start at 0.5 m/s."""
    scenario = load_scenario(SCENARIO)
    scenario.duration = 4.0
    result = run.simulate(scenario)
    assert not result.metrics["fell"]
    x = result.log["q"][:, list(result.log["position_names"]).index("pelvis_x")]
    assert x[-1] - x[0] > 2.5  # from a start at 0.5 m/s
    assert scenario.hat_controller.rotation_kp == scenario.hat_controller.lateral_kp == 0.0
    assert np.all(result.log["hat_wrench"] == 0.0)
