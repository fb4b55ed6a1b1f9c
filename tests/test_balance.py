"""The balance controller (controllers/balance/): its pure functions against hand
values, the LeafSystem by its ports, bad params as one-line errors, and a short walk
that holds the torso with less HAT effort than the open-loop pattern."""

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

from biped_drake import control, run, walk_checks
from biped_drake.config import ConfigError
from biped_drake.controllers import balance
from biped_drake.diagram import actuated_joints, initial_state
from biped_drake.hat_control import rotation_vector
from biped_drake.passive import MeanPassiveInverse, PassiveParams
from biped_drake.sensors import Kinematics

P = balance.BalanceParams()
# Hip joint axes (world) of a body standing straight, as columns: flexion, adduction,
# rotation. model.py: flexion about -y; adduction and rotation about +x, +z on the
# right and -x, -z on the left.
UPRIGHT_AXES = np.array([
    [[0, 1, 0], [-1, 0, 0], [0, 0, 1]],  # right: columns (0,-1,0), (1,0,0), (0,0,1)
    [[0, -1, 0], [-1, 0, 0], [0, 0, -1]],  # left: columns (0,-1,0), (-1,0,0), (0,0,-1)
], float)


def params(**changes):
    return dataclasses.replace(P, **changes)


# ---------------------------------------------------------------- torso error


@pytest.mark.parametrize("rpy, expected", [
    ((0.0, 0.1, 0.0), (0.0, 0.1, 0.0)),  # leaning forward: +y
    ((0.1, 0.0, 0.0), (0.1, 0.0, 0.0)),  # leaning right (top toward -y): +x
    ((0.0, 0.0, -0.2), (0.0, 0.0, -0.2)),  # turned right: -z
])
def test_the_torso_error_is_the_hat_controllers(rpy, expected):
    """The error the torso servo acts on, rotation_vector(R_WH·R_WRefᵀ): its signs."""
    R = RollPitchYaw(rpy).ToRotationMatrix().matrix()
    np.testing.assert_allclose(rotation_vector(R @ np.eye(3).T), expected, atol=1e-12)
    # Relative to a reference: no error at the reference itself.
    np.testing.assert_allclose(rotation_vector(R @ R.T), 0.0, atol=1e-12)


def test_trunk_moment_is_a_pd_per_axis_minus_the_integral():
    p = params(roll_kp=100, roll_kd=10, pitch_kp=800, pitch_kd=450, yaw_kp=50, yaw_kd=5, pitch_p_limit=1000)
    m = balance.trunk_moment([0.01, -0.02, 0.03], [0.1, 0.2, 0.3], [1.0, 2.0, 0.0], p)
    # x: -(100·0.01 + 10·0.1) - 1; y: -(800·(-0.02) + 450·0.2) - 2; z: -(50·0.03 + 5·0.3).
    np.testing.assert_allclose(m, [-3.0, -76.0, -3.0])
    # The pitch's proportional part is held within ±pitch_p_limit (here 10 of its 16 N·m).
    m = balance.trunk_moment([0.01, -0.02, 0.03], [0.1, 0.2, 0.3], [1.0, 2.0, 0.0],
                             dataclasses.replace(p, pitch_p_limit=10.0))
    np.testing.assert_allclose(m, [-3.0, -(-10.0 + 90.0) - 2.0, -3.0])


def test_bar_fraction_is_one_at_a_bars_edge():
    assert walk_checks.bar_fraction(15.0, None, 20.0) == pytest.approx(0.75)
    assert walk_checks.bar_fraction(20.0, None, 20.0) == pytest.approx(1.0)
    # Bands: |mean HAT Fx| <= 5 N as [-5, 5], the pelvic tilt's 8-12°.
    assert walk_checks.bar_fraction(-4.4, -5.0, 5.0) == pytest.approx(0.88)
    assert walk_checks.bar_fraction(-5.5, -5.0, 5.0) == pytest.approx(1.1)
    assert walk_checks.bar_fraction(12.0, 8.0, 12.0) == pytest.approx(1.0)
    assert walk_checks.bar_fraction(7.0, 8.0, 12.0) == pytest.approx(1.5)
    labels = [label for label, *_ in walk_checks.WALKING_BARS]
    assert len(labels) == 10 and "pelvic tilt mean 8-12 deg" in labels


def test_hip_moments_put_the_moment_on_the_pelvis_and_mirror():
    m = np.array([10.0, 20.0, 30.0])
    tau = balance.hip_moments_for(np.array([m, m]), UPRIGHT_AXES)
    # A hip flexion moment pitches the pelvis forward (+y); a right adduction moment
    # rolls it by -x, a left one by +x; rotation likewise about z.
    np.testing.assert_allclose(tau, [[20.0, -10.0, -30.0], [20.0, 10.0, 30.0]], atol=1e-12)
    np.testing.assert_allclose(balance.pelvis_moment(UPRIGHT_AXES, tau), 2 * m, atol=1e-12)
    # A leg with no share applies nothing.
    tau = balance.hip_moments_for(np.array([m, np.zeros(3)]), UPRIGHT_AXES)
    np.testing.assert_allclose(tau[1], 0.0)


def test_gravity_moment_about_the_stance_hip():
    # 50 kg 8.5 cm to the left (+y) of a right hip: it rolls the body over to the left,
    # about -x, by 50·9.81·0.085 N·m.
    m = balance.gravity_moment(p_com_rest=[0.0, 0.0, 1.0], mass_rest=50.0, p_hip=[0.0, -0.085, 0.9], gravity=9.81)
    np.testing.assert_allclose(m, [-50 * 9.81 * 0.085, 0.0, 0.0])


# ---------------------------------------------------------------- stance and swing


@pytest.mark.parametrize("contact, phase, expected", [
    ((1, 0), (30.0, 80.0), (1.0, 0.0)),  # single support on the right
    ((0, 1), (80.0, 30.0), (0.0, 1.0)),  # on the left
    # Double support 2 % after the left strike: the right hands on ((62 - 52)/12), the
    # left takes over (2/10); shares 0.8333 : 0.2.
    ((1, 1), (52.0, 2.0), (0.8333333 / 1.0333333, 0.2 / 1.0333333)),
    ((1, 1), (0.0, 0.0), (0.5, 0.5)),  # both down before any strike: shared
    ((0, 0), (70.0, 20.0), (0.0, 0.0)),  # no foot down
    ((1, 0), (70.0, 20.0), (1.0, 0.0)),  # a foot down past stance_end still takes it alone
])
def test_stance_weights(contact, phase, expected):
    w = balance.stance_weights(contact, phase, ramp_in_percent=10.0, stance_end_percent=62.0, ramp_out_percent=12.0)
    np.testing.assert_allclose(w, expected, rtol=1e-6)


def test_lateral_foot_target():
    omega0 = math.sqrt(9.81 / 0.9)
    xi = 0.02 + 0.1 / omega0
    target = balance.lateral_foot_target(y_com=0.02, vy_com=0.1, y_ref=0.0, omega0=omega0, offset=0.01, gain=0.5)
    np.testing.assert_allclose(target, [0.5 * xi - 0.01, 0.5 * xi + 0.01])  # right foot at -y, left at +y
    # Hof's law (gain 1) about a reference.
    target = balance.lateral_foot_target(y_com=0.3, vy_com=0.0, y_ref=0.25, omega0=omega0, offset=0.0, gain=1.0)
    np.testing.assert_allclose(target, [0.3, 0.3])


def test_feet_apart_keeps_each_target_outward_of_the_other_ankle():
    # Both targets on one line at y 0.02, the ankles at -0.05 (right) and 0.08 (left):
    # the right foot's kept at 0.08 - 0.1, the left's at -0.05 + 0.1.
    np.testing.assert_allclose(balance.feet_apart([0.02, 0.02], [-0.05, 0.08], 0.1), [-0.02, 0.05])
    # Targets already apart are left alone.
    np.testing.assert_allclose(balance.feet_apart([-0.2, 0.2], [-0.05, 0.08], 0.1), [-0.2, 0.2])
    # Clearance 0: the feet may meet but not cross.
    np.testing.assert_allclose(balance.feet_apart([0.1, -0.1], [-0.05, 0.08], 0.0), [0.08, -0.05])


def test_swing_hip_adduction_points_each_leg_at_the_target():
    p_hip = [[0.0, -0.085, 0.9], [0.0, 0.085, 0.9]]
    # Both feet under the midline: each leg adducts by atan(0.085/0.9), the same
    # positive angle on both sides (the left mirrors).
    a = balance.swing_hip_adduction(y_target=[0.0, 0.0], p_hip=p_hip, pelvis_roll=0.0, max_adduction=0.3)
    np.testing.assert_allclose(a, [math.atan2(0.085, 0.9)] * 2)
    # A pelvis rolled by +0.05 (about +x) already carries the right leg toward +y.
    a = balance.swing_hip_adduction(y_target=[-0.085, 0.085], p_hip=p_hip, pelvis_roll=0.05, max_adduction=0.3)
    np.testing.assert_allclose(a, [-0.05, 0.05])
    a = balance.swing_hip_adduction(y_target=[1.0, -1.0], p_hip=p_hip, pelvis_roll=0.0, max_adduction=0.3)
    np.testing.assert_allclose(a, [0.3, 0.3])  # clipped
    # 2 m up a 4° slope the hips stand 0.9 m above the ground, 1.04 m above z = 0.
    up = [-math.sin(math.radians(4.0)), 0.0, math.cos(math.radians(4.0))]
    climbed = [[2.0, -0.085, 0.9 / up[2] + 2.0 * math.tan(math.radians(4.0))],
               [2.0, 0.085, 0.9 / up[2] + 2.0 * math.tan(math.radians(4.0))]]
    a = balance.swing_hip_adduction(y_target=[0.0, 0.0], p_hip=climbed, pelvis_roll=0.0, max_adduction=0.3, up=up)
    np.testing.assert_allclose(a, [math.atan2(0.085, 0.9)] * 2)


def test_push_off_only_in_terminal_stance_and_less_when_fast():
    p = params(push_off=0.2, push_kv=1.0, push_max=0.5, push_start_percent=35.0, push_end_percent=62.0, brake_kv=0.0,
               brake_slow_kv=0.0)
    shift = balance.push_off_shift(contact=(1, 0), phase=(40.0, 40.0), speed_error=0.1, p=p)
    np.testing.assert_allclose(shift, [-0.1, 0.0])  # the left is off the ground
    shift = balance.push_off_shift(contact=(1, 1), phase=(30.0, 61.0), speed_error=-1.0, p=p)
    np.testing.assert_allclose(shift, [0.0, -0.5])  # before the window; at push_max
    assert np.all(balance.push_off_shift(contact=(1, 1), phase=(50, 50), speed_error=1.0, p=p) == 0.0)


def test_ankle_brake_only_in_stance_before_the_push_off_and_only_off_the_target_speed():
    p = params(push_off=0.0, push_kv=0.0, push_start_percent=35.0, brake_kv=4.0, brake_slow_kv=1.0,
               brake_deadband=0.05, brake_max=0.3)
    # 0.1 m/s beyond the deadband: 4·0.1 = 0.4 rad, held at brake_max 0.3; 0.02 m/s: 0.08 rad.
    np.testing.assert_allclose(balance.push_off_shift(contact=(1, 1), phase=(10.0, 60.0), speed_error=0.15, p=p),
                               [-0.3, 0.0])  # the left is in its push-off window, which is off
    np.testing.assert_allclose(balance.push_off_shift(contact=(1, 0), phase=(34.0, 10.0), speed_error=0.07, p=p),
                               [-0.08, 0.0])  # the left foot is off the ground
    # 0.15 m/s slow: 1·0.1 rad of dorsiflexion; 0.5 m/s slow: held at brake_max.
    np.testing.assert_allclose(balance.push_off_shift(contact=(1, 1), phase=(10.0, 20.0), speed_error=-0.15, p=p),
                               [0.1, 0.1])
    np.testing.assert_allclose(balance.push_off_shift(contact=(0, 1), phase=(10.0, 20.0), speed_error=-0.5, p=p),
                               [0.0, 0.3])
    # Within the deadband either side, or before the walk has settled: no brake.
    for error, braking in ((0.05, True), (-0.05, True), (0.15, False), (-0.3, False)):
        shift = balance.push_off_shift(contact=(1, 1), phase=(10.0, 10.0), speed_error=error, p=p, braking=braking)
        assert np.all(shift == 0.0), (error, braking)


def test_stride_speed():
    assert balance.stride_speed(stride_length=[0.7, 0.74], cycle_time=[1.85, 1.85], default=0.35) == \
        pytest.approx(0.72 / 1.85)
    assert balance.stride_speed(stride_length=[0.0, 0.0], cycle_time=[1.85, 1.85], default=0.35) == 0.35


HIPS = balance.HipIndices(flexion=np.array([0, 3]), adduction=np.array([1, 4]), rotation=np.array([2, 5]))


def test_swing_setpoints_place_only_the_swing_foot():
    base = np.array([0.1, 0.0, 0.0, 0.2, 0.0, 0.0])
    p = params(sagittal_kv=0.3, lateral_weight=1.0, step_kv=1.5, step_deadband=0.12, max_shift=0.35)
    out = balance.swing_setpoints(theta_base=base, contact=(1, 0), swing_adduction=[0.05, 0.07], speed_error=0.1,
                                  hips=HIPS, p=p)
    # The left (swing) hip flexes 0.3·0.1 less and adducts to its target; the stance
    # leg keeps its base set-points.
    np.testing.assert_allclose(out, [0.1, 0.0, 0.0, 0.2 - 0.03, 0.07, 0.0])
    # A push: 0.32 m/s too fast is 0.2 beyond the deadband, a 1.5·0.2 longer step less
    # the 0.3·0.32 of the speed regulation.
    out = balance.swing_setpoints(theta_base=base, contact=(0, 1), swing_adduction=[0.0, 0.0], speed_error=0.32,
                                  com_speed_error=0.32, hips=HIPS, p=p)
    np.testing.assert_allclose(out[0], 0.1 + 1.5 * 0.2 - 0.3 * 0.32)


def test_stance_setpoints_shift_by_moment_over_stiffness():
    base = np.zeros(6)
    k = np.array([600.0, 600.0, 150.0, 300.0, 300.0, 100.0])
    theta = np.array([0.2, 0.01, 0.0, 0.3, 0.0, 0.0])
    p = params(follow_flexion=0.0, swing_compensation=0.0, max_shift=0.35)
    out = balance.stance_setpoints(theta_ref=base, theta_base=base, stiffness=k, theta=theta, contact=(1, 0),
                                   weights=np.array([1.0, 0.0]), moment=[6.0, -60.0, 0.0], axes=UPRIGHT_AXES,
                                   swing_moments=np.zeros((2, 3)), hips=HIPS, p=p)
    # Right: τ_flex = m_y = -60 -> -0.1 rad; τ_add = -m_x = -6 -> -0.01 rad; the swing
    # leg is untouched.
    np.testing.assert_allclose(out, [-0.1, -0.01, 0.0, 0.0, 0.0, 0.0], atol=1e-12)
    # A stance DOF that follows its own angle: θ_ref = θ + τ/K.
    out = balance.stance_setpoints(theta_ref=base, theta_base=base, stiffness=k, theta=theta, contact=(1, 0),
                                   weights=np.array([1.0, 0.0]), moment=[0.0, -60.0, 0.0], axes=UPRIGHT_AXES,
                                   swing_moments=np.zeros((2, 3)), hips=HIPS, p=params(follow_flexion=1.0))
    assert out[0] == pytest.approx(0.2 - 0.1)


# ---------------------------------------------------------------- params


@pytest.mark.parametrize("changes, needle", [
    ({"pitch_kp": -1.0}, "controller.params.pitch_kp must be >= 0"),
    ({"pitch_kd": float("nan")}, "controller.params.pitch_kd must be finite"),
    ({"push_off": float("inf")}, "controller.params.push_off must be finite"),
    ({"lateral_weight": 2.0}, "controller.params.lateral_weight must be in [0, 1]"),
    ({"update_period": 0.0}, "controller.params.update_period must be > 0"),
    ({"pich_kp": 1.0}, "unknown field 'pich_kp'"),
    ({"pitch_kp": "stiff"}, "controller.params"),
    ({"base_pattern": "mine"}, "controller.params.base_pattern"),
    ({"brake_kv": -1.0}, "controller.params.brake_kv must be >= 0"),
    ({"brake_after_strikes": -2}, "controller.params.brake_after_strikes must be >= 0"),
    ({"foot_clearance": -0.01}, "controller.params.foot_clearance must be >= 0 m (or null: off), got -0.01"),
    ({"foot_clearance": float("nan")}, "controller.params.foot_clearance must be"),
])
def test_bad_params_are_one_line_errors(changes, needle):
    with pytest.raises(ConfigError, match=None) as e:
        balance.load_params(changes)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_defaults_and_design_overrides():
    assert balance.load_params({}) == P
    p = balance.load_params({"design": {"swing_bump": {"knee_deg": 10.0}}})
    # Merged at depth: the shipped ankle bump and hip_push stay.
    assert p.design["swing_bump"] == {**P.design["swing_bump"], "knee_deg": 10.0}
    assert p.design["hip_push"] is False


def test_bad_gains_fail_the_walk_command_in_one_line(tmp_path):
    config = tmp_path / "bad.yaml"
    config.write_text("controller: {factory: balance, params: {pitch_kd: -5}}\n")
    r = subprocess.run([sys.executable, "-m", "biped_drake.cli", "walk", "--config", str(config), "--duration", "0.1",
                        "--out", str(tmp_path / "out"), "--quiet", "--no-replay"], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "controller.params.pitch_kd must be >= 0" in r.stderr


# ---------------------------------------------------------------- the system


@pytest.fixture(scope="module")
def system(walker):
    return balance.make(walker)


def test_shipped_under_its_short_name():
    assert control.resolve_factory("balance") is balance.make


def test_ports(system, scenario):
    n = 2 * len(actuated_joints(scenario))
    assert system.GetOutputPort("activation").size() == n
    sizes = {system.get_input_port(i).get_name(): system.get_input_port(i).size()
             for i in range(system.num_input_ports())}
    assert sizes == {"state": 39, "contact": 2, "phase": 2, "stride_length": 2, "cycle_time": 2, "heel_strikes": 2,
                     "schedule_phase": 1, "body_poses": 0, "body_spatial_velocities": 0, "center_of_mass": 6}
    feedforward = balance.make(system._walker, base_pattern="feedforward")
    assert feedforward.GetInputPort("feedforward_activation").size() == n


def update(system, x, *, contact, phase, heel_strikes=(0, 0)):
    context = system.CreateDefaultContext()
    system.GetInputPort("heel_strikes").FixValue(context, np.asarray(heel_strikes, float))
    system.GetInputPort("state").FixValue(context, x)
    kinematics = Kinematics(system._walker.plant)  # the kinematics of x, as the diagram's
    kinematics_context = kinematics.CreateDefaultContext()
    kinematics.get_input_port().FixValue(kinematics_context, x)
    for name in ("body_poses", "body_spatial_velocities", "center_of_mass"):
        system.GetInputPort(name).FixValue(context, kinematics.GetOutputPort(name).Eval(kinematics_context))
    system.GetInputPort("contact").FixValue(context, np.asarray(contact, float))
    system.GetInputPort("phase").FixValue(context, np.asarray(phase, float))
    system.GetInputPort("stride_length").FixValue(context, np.zeros(2))
    system.GetInputPort("cycle_time").FixValue(context, np.full(2, 1.85))
    if system.HasInputPort("schedule_phase"):
        system.GetInputPort("schedule_phase").FixValue(context, [0.0])
    state = system.EvalUniquePeriodicDiscreteUpdate(context)
    return state.get_vector(0).CopyToVector()


def set_points(activation, scenario):
    joints = actuated_joints(scenario)
    n = len(joints)
    inverse = MeanPassiveInverse(PassiveParams.from_config(scenario.passive, joint_names=joints))
    return inverse(activation[n:] - activation[:n])


def test_upright_in_double_support_plays_the_base_pattern(system, plant, scenario):
    x0, _ = initial_state(plant, scenario)
    x0[plant.num_positions():] = 0.0  # at rest: no speed error to place for
    system_p = system._p
    a = update(system, x0, contact=(1, 1), phase=(0.0, 0.0))
    # No HAT error, no rate, both feet down before a strike: no shift, no push, no
    # placement, so the set-points are the base pattern's first row.
    assert system_p.push_off > 0
    np.testing.assert_allclose(a, np.concatenate(system._moments(system._theta_rows[0], system._k_rows[0])),
                               rtol=1e-9, atol=1e-9)


def test_a_hat_leaning_forward_extends_the_stance_hip(system, plant, scenario):
    x0, _ = initial_state(plant, scenario)
    x0[plant.num_positions():] = 0.0
    lean = x0.copy()
    lean[plant.GetJointByName("lumbar_extension").position_start()] = -0.1  # the HAT leans 0.1 rad forward
    joints = list(actuated_joints(scenario))
    right = joints.index("right_hip_flexion")
    base = set_points(update(system, x0, contact=(1, 0), phase=(20.0, 70.0)), scenario)
    leaning = set_points(update(system, lean, contact=(1, 0), phase=(20.0, 70.0)), scenario)
    # m_y = -kp·0.1 on the pelvis (within ±pitch_p_limit) from the right hip alone:
    # τ_flex = m_y, a shift of m_y/K.
    expected = -min(system._p.pitch_kp * 0.1, system._p.pitch_p_limit) / system._k_rows[0][right]
    assert leaning[right] - base[right] == pytest.approx(expected, rel=1e-3)


def test_foot_clearance_keeps_the_swing_foot_outward_of_the_stance_ankle(system, plant, scenario):
    """At rest on the start's posture both feet's targets are the centre of mass's line (y_ref);
    with foot_clearance 0.2 m the swinging left foot's is the right ankle's y + 0.2, and its
    hip adduction points the leg there."""
    x0, _ = initial_state(plant, scenario)
    x0[plant.num_positions():] = 0.0
    apart = balance.make(system._walker, foot_clearance=0.2)
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, x0)
    right_ankle = plant.GetBodyByName("right_foot").EvalPoseInWorld(context).translation()
    p_hip = np.array([plant.GetJointByName(f"{side}_hip_flexion").frame_on_parent().CalcPoseInWorld(context)
                      .translation() for side in ("right", "left")])
    roll = RollPitchYaw(plant.GetBodyByName("pelvis").EvalPoseInWorld(context).rotation()).roll_angle()
    y_ref = apart._y_ref
    assert right_ankle[1] + 0.2 > y_ref  # the bound binds
    expected = balance.swing_hip_adduction(y_target=[y_ref, right_ankle[1] + 0.2], p_hip=p_hip, pelvis_roll=roll,
                                           max_adduction=apart._p.max_adduction)
    left = list(actuated_joints(scenario)).index("left_hip_adduction")
    free = set_points(update(system, x0, contact=(1, 0), phase=(20.0, 70.0)), scenario)[left]
    kept = set_points(update(apart, x0, contact=(1, 0), phase=(20.0, 70.0)), scenario)[left]
    assert kept == pytest.approx(expected[1], abs=1e-6)
    assert kept < free - 0.05  # abducted: the left leg points further out (adduction -)


def test_a_fast_walk_brakes_on_the_stance_ankle_once_the_walk_has_settled(system, plant, scenario):
    x0, _ = initial_state(plant, scenario)
    x0[plant.num_positions():] = 0.0
    names = plant.GetVelocityNames(add_model_instance_prefix=False)
    # The whole body at speed_target + 0.15 m/s: brake_kv·0.1 rad, held at brake_max.
    assert system._p.brake_kv * (0.15 - system._p.brake_deadband) >= system._p.brake_max
    x0[plant.num_positions() + names.index("pelvis_vx")] = system._p.speed_target + 0.15
    joints = list(actuated_joints(scenario))
    right, left = joints.index("right_ankle"), joints.index("left_ankle")
    settled, starting = (set_points(update(system, x0, contact=(1, 0), phase=(10.0, 70.0), heel_strikes=strikes),
                                    scenario) for strikes in ((2, 2), (2, 1)))
    assert settled[right] - starting[right] == pytest.approx(-system._p.brake_max, abs=1e-6)
    assert settled[left] == pytest.approx(starting[left], abs=1e-9)  # the swing ankle


# ---------------------------------------------------------------- closed loop


def test_short_walk_holds_the_torso_with_less_hat_effort(scenario):
    """Over the same 8 s (the first two cycles skipped), the balance controller's HAT
    moments and lateral force are smaller than the open-loop pattern's."""
    short = dataclasses.replace(scenario, duration=8.0)
    open_loop = run.simulate(short).metrics
    closed = run.simulate(dataclasses.replace(short, controller=dataclasses.replace(
        short.controller, factory="balance"))).metrics
    assert not open_loop["fell"] and not closed["fell"]
    e0, e1 = (m["gait"]["summary"]["hat_effort_rms"] for m in (open_loop, closed))
    for axis in ("moment_x", "moment_y", "force_y"):
        assert e1[axis]["mean"] < 0.5 * e0[axis]["mean"], axis
