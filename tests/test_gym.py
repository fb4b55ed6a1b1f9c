"""The Gymnasium environment (biped_drake.gym): its systems against values worked out by
hand, then the environment's contract: check_env, a zero action that walks the paper's
walk, seeded resets, falls, truncation, disturbances and bad input."""

import dataclasses
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import biped_drake.gym  # noqa: E402 (after the skip)
from biped_drake.activation import block_table  # noqa: E402
from biped_drake.config import ConfigError, Push  # noqa: E402
from biped_drake.diagram import actuated_joints  # noqa: E402
from biped_drake.gym.action import (  # noqa: E402
    ActionParams, ActionToActivation, action_bounds, action_names, activation_from_action)
from biped_drake.gym.observation import WalkerObservation, observation_names, observation_view  # noqa: E402
from biped_drake.gym.reward import reward_terms  # noqa: E402
from biped_drake.run import simulate  # noqa: E402
from biped_drake.sensors import Kinematics  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def action_params(walker, scenario):
    """The action of `scenario`'s gym section on the shipped walker's actuators."""
    return ActionParams.from_walker(dataclasses.replace(walker, scenario=scenario))


def with_gym(scenario, **changes):
    return dataclasses.replace(scenario, gym=dataclasses.replace(scenario.gym, **changes))


def quiet(scenario, duration):
    """No reset noise: the environment starts from the walk's own initial state."""
    return dataclasses.replace(with_gym(scenario, initial_angle_noise=0.0, initial_rate_noise=0.0), duration=duration)


def run_episode(env, policy, seed):
    """(steps, total reward, last step's terminated, truncated, info)."""
    env.reset(seed=seed)
    steps, total = 0, 0.0
    while True:
        _, reward, terminated, truncated, info = env.step(policy())
        steps, total = steps + 1, total + reward
        if terminated or truncated:
            return steps, total, terminated, truncated, info


# ---------------------------------------------------------------- the action


@pytest.fixture(scope="module")
def schedule_rows(scenario):
    """Every row of the shipped block table: the schedule's activations, hip push included."""
    return block_table(scenario.actuation, actuated_joints(scenario)).levels


@pytest.mark.parametrize("mode", ["setpoint", "raw"])
def test_a_zero_offset_is_the_schedule_exactly(walker, scenario, schedule_rows, mode):
    p = action_params(walker, with_gym(scenario, action_mode=mode))
    zero = np.zeros(2 * len(p.joint_names))
    for row in schedule_rows:
        np.testing.assert_array_equal(activation_from_action(zero, row, p), row)


def test_a_set_point_and_stiffness_become_the_command_the_actuator_reads(walker, scenario):
    """Absolute set-points: the actuator's own θ_ref (P_mean(θ_ref) = -(M_f - M_e)) and
    K = c_f·M_f + c_e·M_e give back the commanded values."""
    p = action_params(walker, with_gym(scenario, relative=False))
    n = len(p.joint_names)
    theta = np.linspace(-0.2, 0.3, n)
    stiffness = np.full(n, 300.0)
    activation = activation_from_action(np.concatenate([theta, stiffness]), np.zeros(2 * n), p)
    assert np.all(activation >= 0)
    back_theta, back_stiffness = walker.setpoints(activation)
    np.testing.assert_allclose(back_theta, theta, atol=1e-9)
    np.testing.assert_allclose(back_stiffness, stiffness, rtol=1e-12)


def test_a_set_point_offset_moves_the_reference_by_that_much(walker, scenario, schedule_rows):
    p = action_params(walker, scenario)
    n = len(p.joint_names)
    knee = p.joint_names.index("right_knee")
    row = schedule_rows[0]
    action = np.zeros(2 * n)
    action[knee], action[n + knee] = 0.1, 50.0  # rad, N·m/rad
    moved = activation_from_action(action, row, p)
    (theta, stiffness), (theta_ff, stiffness_ff) = walker.setpoints(moved), walker.setpoints(row)
    assert theta[knee] == pytest.approx(theta_ff[knee] + 0.1, abs=1e-9)
    assert stiffness[knee] == pytest.approx(stiffness_ff[knee] + 50.0)
    others = np.arange(n) != knee
    np.testing.assert_array_equal(moved[:n][others], row[:n][others])


def test_raw_moments_are_clipped_to_the_actuators_range(walker, scenario):
    p = action_params(walker, with_gym(scenario, action_mode="raw", relative=False, max_moment=400.0))
    n = len(p.joint_names)
    action = np.linspace(-100.0, 900.0, 2 * n)
    np.testing.assert_array_equal(activation_from_action(action, np.zeros(2 * n), p), np.clip(action, 0.0, 400.0))


@pytest.mark.parametrize("mode, relative", [("setpoint", True), ("setpoint", False), ("raw", True), ("raw", False)])
def test_action_bounds_come_from_the_actuators_ranges(walker, scenario, mode, relative):
    p = action_params(walker, with_gym(scenario, action_mode=mode, relative=relative))
    n = len(p.joint_names)
    low, high = action_bounds(p)
    assert low.shape == high.shape == (2 * n,) and len(action_names(p)) == 2 * n
    if mode == "raw":
        np.testing.assert_array_equal(high, p.max_moment)
        np.testing.assert_array_equal(low, -high if relative else 0.0)
        assert action_names(p)[n] == f"{p.joint_names[0]}_extensor"
        return
    lower, upper = walker.passive.saturation_angles
    np.testing.assert_array_equal(high[n:], (walker.actuator.flexor_c + walker.actuator.extensor_c) * p.max_moment)
    np.testing.assert_array_equal(high[:n], upper - lower if relative else upper)
    assert action_names(p)[:2] == ["lumbar_extension_setpoint", "lumbar_lateral_bending_setpoint"]


def test_action_to_activation_ports(walker, scenario, plant, schedule_rows):
    system = ActionToActivation(dataclasses.replace(walker, scenario=with_gym(scenario, action_mode="raw")))
    context = system.CreateDefaultContext()
    n = 2 * len(actuated_joints(scenario))
    for name in ("feedforward_activation", "action"):
        assert system.GetInputPort(name).size() == n
    system.GetInputPort("feedforward_activation").FixValue(context, schedule_rows[2])
    system.GetInputPort("action").FixValue(context, np.full(n, 10.0))
    np.testing.assert_array_equal(system.GetOutputPort("activation").Eval(context), schedule_rows[2] + 10.0)


# ---------------------------------------------------------------- the observation and the reward


def test_observation_of_a_posed_body(walker, scenario, plant):
    from pydrake.math import RigidTransform, RollPitchYaw

    system = WalkerObservation(walker)
    context = system.CreateDefaultContext()
    plant_context = plant.CreateDefaultContext()
    rpy = [0.1, -0.2, 0.3]
    plant.SetFreeBodyPose(plant_context, plant.GetBodyByName("pelvis"),
                          RigidTransform(RollPitchYaw(rpy), [0.1, 0.2, 0.9]))
    plant.GetJointByName("right_knee").set_angle(plant_context, 0.4)
    plant.GetJointByName("left_ankle").set_angular_rate(plant_context, 0.7)
    x = plant.GetPositionsAndVelocities(plant_context)
    system.GetInputPort("state").FixValue(context, x)
    kinematics = Kinematics(walker.plant)  # what the builder connects to a controller's kinematic inputs
    kinematics_context = kinematics.CreateDefaultContext()
    kinematics.GetInputPort("state").FixValue(kinematics_context, x)
    for name in ("body_poses", "center_of_mass"):
        system.GetInputPort(name).FixValue(context, kinematics.GetOutputPort(name).EvalAbstract(kinematics_context))
    system.GetInputPort("contact").FixValue(context, [1.0, 0.0])
    system.GetInputPort("phase").FixValue(context, [30.0, 80.0])
    context.SetTime(1.5 * scenario.actuation.period)
    obs = observation_view(plant)(system.GetOutputPort("observation").Eval(context))
    assert len(observation_names(plant)) == 41
    assert obs.right_knee_q == 0.4 and obs.left_ankle_w == 0.7 and obs.right_knee_w == 0.0
    assert obs.pelvis_height == pytest.approx(0.9)
    np.testing.assert_allclose([obs.pelvis_roll, obs.pelvis_pitch, obs.pelvis_yaw], rpy, atol=1e-12)
    np.testing.assert_array_equal([obs.pelvis_wx, obs.pelvis_wy, obs.pelvis_wz], 0.0)
    np.testing.assert_allclose([obs.com_vx, obs.com_vy, obs.com_vz],
                               plant.CalcCenterOfMassTranslationalVelocityInWorld(plant_context))
    assert (obs.right_contact, obs.left_contact, obs.right_phase, obs.left_phase) == (1.0, 0.0, 30.0, 80.0)
    assert obs.schedule_phase == pytest.approx(50.0)


def test_reward_terms_by_hand(scenario):
    g = scenario.gym
    weight, period = 700.0, 0.02
    terms = reward_terms(forward_speed=g.target_speed, hat_wrench=np.array([0.0, 0.0, weight, 0.0, weight, 0.0]),
                         actuator_moment=np.array([2.0, 3.0]), rates=np.array([4.0, -5.0]), body_weight=weight,
                         period=period, gym=g)
    assert terms["progress"] == pytest.approx(period)  # at the target speed
    assert terms["hat_effort"] == pytest.approx(2 * period)  # a body weight of force and one of moment at 1 m
    assert terms["actuator_work"] == pytest.approx(period * (8.0 + 15.0))  # |2·4| + |3·-5|, J
    assert terms["reward"] == pytest.approx(g.progress_weight * period - g.hat_effort_weight * 2 * period
                                            - g.actuator_work_weight * period * 23.0)
    assert terms["reward"] == pytest.approx(sum(terms[f"reward_{k}"] for k in ("progress", "hat_effort",
                                                                                "actuator_work")))
    for speed in (0.0, 2 * g.target_speed, 5.0):  # standstill, twice the target, far beyond: no progress
        assert reward_terms(forward_speed=speed, hat_wrench=np.zeros(6), actuator_moment=np.zeros(2), rates=np.zeros(2),
                            body_weight=weight, period=period, gym=g)["progress"] == 0.0


# ---------------------------------------------------------------- the environment


def test_check_env_passes():
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(biped_drake.gym.ENV_ID)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    # What check_env only recommends: an action space normalised to [-1, 1] (RescaleAction
    # gives one) and finite bounds on observations that have none.
    allowed = ("symmetric and normalized space", "infinity")
    assert [str(w.message) for w in caught if not any(a in str(w.message) for a in allowed)] == []


def test_a_zero_action_walks_the_whole_duration(scenario):
    env = biped_drake.gym.BipedWalkingEnv(scenario)
    zero = np.zeros(env.action_space.shape)
    steps, total, terminated, truncated, info = run_episode(env, lambda: zero, seed=0)
    assert scenario.duration == 10.0 and steps == round(scenario.duration / scenario.gym.control_period)
    assert truncated and not terminated and not info["fell"] and info["time"] == pytest.approx(10.0)
    w = env.walking_diagram
    assert w.plant.GetPositions(w.plant.GetMyContextFromRoot(env.simulator.get_context()))[4] > 5.0  # pelvis x, m
    assert total > 0 and set(info) >= {"progress", "hat_effort", "actuator_work", "reward_progress"}


@pytest.mark.parametrize("mode", ["setpoint", "raw"])
def test_a_zero_action_is_the_walk_itself(scenario, mode):
    s = with_gym(quiet(scenario, 0.5), action_mode=mode)
    env = biped_drake.gym.BipedWalkingEnv(s, log=True)
    steps, _, terminated, truncated, _ = run_episode(env, lambda: np.zeros(env.action_space.shape), seed=1)
    assert steps == 25 and truncated and not terminated
    walk, episode = simulate(s).log, env.episode_log()
    for key in ("t", "q", "v", "activation", "actuator_moment", "hat_wrench", "right_foot_force"):
        np.testing.assert_array_equal(episode[key], walk[key], err_msg=key)


def test_a_seed_gives_one_episode(scenario):
    env = biped_drake.gym.BipedWalkingEnv(dataclasses.replace(scenario, duration=0.2))
    actions = np.random.default_rng(0).uniform(-0.02, 0.02, (10, *env.action_space.shape))

    def episode(seed):
        observations = [env.reset(seed=seed)[0]]
        observations += [env.step(a)[0] for a in actions]
        return np.array(observations)

    first = episode(7)
    np.testing.assert_array_equal(episode(7), first)
    assert not np.array_equal(episode(8)[0], first[0])  # another seed, another start
    with pytest.raises(ValueError, match="log=True"):  # no log kept by default
        env.episode_log()


def test_a_random_policy_falls_and_says_so(scenario):
    env = biped_drake.gym.BipedWalkingEnv(scenario)
    env.action_space.seed(0)
    steps, total, terminated, truncated, info = run_episode(env, env.action_space.sample, seed=0)
    assert terminated and not truncated and info["fell"]
    assert re.search("HAT tilted|pelvis below|diverged", info["fall_reason"])
    assert steps < 500 and info["time"] < scenario.duration and total < 0


def test_a_push_in_the_scenario_acts_within_episodes(scenario):
    def lateral_speed(s):
        env = biped_drake.gym.BipedWalkingEnv(s)
        env.reset(seed=0)
        for _ in range(15):  # 0.3 s
            obs = env.step(np.zeros(env.action_space.shape))[0]
        return observation_view(env.walking_diagram.plant)(obs).com_vy

    calm = quiet(scenario, 1.0)
    pushed = dataclasses.replace(calm, disturbances=[Push(body="pelvis", force=[0.0, 300.0, 0.0], duration=0.1,
                                                          start_time=0.1)])
    assert lateral_speed(pushed) - lateral_speed(calm) > 0.1  # m/s toward +y


def test_make_reads_the_scenario_file(tmp_path):
    path = tmp_path / "scenario.yaml"
    path.write_text("duration: 0.05\ngym:\n  control_period: 0.01\n  action_mode: raw\n")
    env = gymnasium.make(biped_drake.gym.ENV_ID, scenario=str(path))
    assert env.unwrapped.action_names[0] == "lumbar_extension_flexor" and env.unwrapped.time_step == 0.01
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape)
    results = [env.step(zero) for _ in range(5)]
    assert [r[4]["time"] for r in results] == pytest.approx([0.01, 0.02, 0.03, 0.04, 0.05])
    assert [r[3] for r in results] == [False] * 4 + [True]  # truncated at the scenario's duration


@pytest.mark.parametrize("text, needle", [
    ("gym:\n  action_mode: torque\n", "gym.action_mode must be one of setpoint, raw, got 'torque'"),
    ("gym:\n  control_period: -0.02\n", "gym.control_period must be > 0 s, got -0.02"),
    ("gym:\n  hat_effort_weight: heavy\n", "gym.hat_effort_weight: expected a number, got 'heavy'"),
])
def test_bad_gym_settings_are_one_line(tmp_path, text, needle):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as error:
        gymnasium.make(biped_drake.gym.ENV_ID, scenario=str(path))
    assert needle in str(error.value) and "\n" not in str(error.value)
