"""Gym policies in a walk: the shipped linear policy (`linear_policy`) and the bridge that
runs any policy (`gym_policy`, `gym.policy_controller`). At no action they walk the
open-loop pattern bit for bit; a policy walks as it does in the Gym environment, step for
step; bad weights, unmarked or missing policies and bad actions end in one line."""

import contextlib
import dataclasses
import io
import subprocess
import sys

import numpy as np
import pytest
import yaml

from biped_drake import control, search_space
from biped_drake.cli import main
from biped_drake.config import ConfigError, load_scenario_text, with_field
from biped_drake.controllers import gym_policy, linear_policy
from biped_drake.gym.action import ActionParams, action_bounds, action_names
from biped_drake.gym.controller import policy_controller
from biped_drake.gym.observation import observation_names
from biped_drake.run import SimulationError, simulate

WALK = 3.0  # s: the bit-for-bit walks


def with_controller(scenario, factory, duration, **params):
    return dataclasses.replace(scenario, duration=duration,
                               controller=dataclasses.replace(scenario.controller, factory=factory, params=params))


@pytest.fixture(scope="module")
def open_loop(scenario):
    return simulate(dataclasses.replace(scenario, duration=WALK)).log


@pytest.fixture(scope="module")
def sizes(walker):
    """(action entries, observation entries) of the shipped scenario: 26, 41."""
    return len(action_names(ActionParams.from_walker(walker))), len(observation_names(walker.plant))


def assert_same_walk(log, open_loop):
    for key in ("t", "q", "v", "activation"):
        assert np.array_equal(log[key], open_loop[key]), key


# ---------------------------------------------------------------- no action is the open loop


def test_a_zero_linear_policy_walks_the_open_loop_bit_for_bit(open_loop, sizes):
    n_action, n_observation = sizes
    text = yaml.safe_dump({"duration": WALK, "controller": {"factory": "linear_policy", "params": {
        "weights": np.zeros((n_action, n_observation)).tolist(), "bias": [0.0] * n_action}}})
    s = load_scenario_text(text)
    assert s.gym.relative  # the default: offsets from the schedule
    assert_same_walk(simulate(s).log, open_loop)


def test_a_zero_gym_policy_walks_the_open_loop_bit_for_bit(scenario, open_loop, sizes):
    seen = []

    def zero(observation):
        seen.append(observation)
        return np.zeros(sizes[0])

    log = simulate(dataclasses.replace(scenario, duration=WALK), controller=policy_controller(zero)).log
    assert_same_walk(log, open_loop)
    # Called at t = 0, 0.02, ... (gym.control_period) up to the end, on the whole observation.
    assert len(seen) == round(WALK / scenario.gym.control_period) and seen[0].shape == (sizes[1],)


def test_a_policy_walks_as_in_the_environment(scenario, sizes):
    """The linear policy in `simulate` and the same policy stepping the Gym environment:
    the same observations, the same walk, bit for bit."""
    gymnasium = pytest.importorskip("gymnasium")  # noqa: F841
    from biped_drake.gym import BipedWalkingEnv

    rng = np.random.default_rng(0)
    weights, bias = rng.normal(0, 1e-3, sizes), rng.normal(0, 1e-3, sizes[0])
    s = with_controller(dataclasses.replace(scenario, gym=dataclasses.replace(
        scenario.gym, initial_angle_noise=0.0, initial_rate_noise=0.0)), "linear_policy", 0.6,
        weights=weights.tolist(), bias=bias.tolist())
    env = BipedWalkingEnv(s, log=True)
    policy = linear_policy.linear_policy(env.walking_diagram.walker, weights=weights, bias=bias)
    observation, _ = env.reset(seed=0)
    truncated = False
    while not truncated:
        observation, _, terminated, truncated, _ = env.step(policy(observation))
        assert not terminated
    episode, walk = env.episode_log(), simulate(s).log
    assert not np.array_equal(walk["activation"], simulate(dataclasses.replace(s, controller=scenario.controller)
                                                           ).log["activation"])  # it acts
    for key in ("t", "q", "v", "activation"):
        assert np.array_equal(episode[key], walk[key]), key


# ---------------------------------------------------------------- the linear policy


def test_the_linear_policy_is_w_times_the_observation_plus_b_clipped(walker, sizes):
    low, high = action_bounds(ActionParams.from_walker(walker))
    weights = np.zeros(sizes)
    weights[1, 2], weights[3, 3] = 2.0, 1e9  # the second far past its bound
    policy = linear_policy.linear_policy(walker, weights=weights, bias=np.full(sizes[0], 0.01))
    observation = np.linspace(0.01, 0.1, sizes[1])
    action = policy(observation)
    assert action[1] == 2.0 * observation[2] + 0.01 and action[3] == high[3] and action[0] == 0.01
    empty = linear_policy.linear_policy(walker)  # no weights, no bias: zeros
    np.testing.assert_array_equal(empty(observation), np.zeros(sizes[0]))
    np.testing.assert_array_equal(empty.low, low)


@pytest.mark.parametrize("weights, bias, message", [
    (np.full((26, 41), np.inf), None, "controller.params.weights[0][0] (lumbar_extension_setpoint × "
                                      "lumbar_extension_q) must be finite, got inf"),
    ([[1.0, 2.0], [3.0]], None, "controller.params.weights must be 26 rows (one per action entry, gym.action_mode "
                                "setpoint) of 41 numbers (one per observation entry), got [[1.0, 2.0], [3.0]]"),
    (None, np.ones(27), "controller.params.bias must be 26 numbers (one per action entry, gym.action_mode setpoint), "
                        "got shape (27,)"),
    (None, ["a"] * 26, "controller.params.bias must be 26 numbers"),
])
def test_bad_python_weights_are_one_line(walker, weights, bias, message):
    with pytest.raises(ConfigError) as error:
        linear_policy.linear_policy(walker, weights=weights, bias=bias)
    assert str(error.value).startswith(message) and "\n" not in str(error.value)


def test_linear_policy_is_shipped_with_typed_params():
    assert control.resolve_factory("linear_policy") is linear_policy.make
    assert control.params_schema("linear_policy") is linear_policy.LinearPolicyParams
    assert control.resolve_factory("gym_policy") is gym_policy.make
    s = load_scenario_text("controller: {factory: linear_policy}\n")
    assert s.controller.params == {"weights": [], "bias": []}  # completed: --set reaches them


def test_optimize_and_set_reach_the_weights(scenario, sizes, tmp_path):
    """A whole matrix by --set; an entry of a list by a space's path."""
    s = with_field(with_controller(scenario, "linear_policy", 1.0), "controller.params.weights",
                   np.ones(sizes).tolist())
    assert np.array_equal(s.controller.params["weights"], np.ones(sizes))
    s = with_field(s, "controller.params.bias", [0.0] * sizes[0])
    space = tmp_path / "space.yaml"
    space.write_text('parameters:\n  - {path: "controller.params.bias[3]", lower: -0.1, upper: 0.1}\n')
    (dimension,) = search_space.load_space(space, s).parameters
    assert dimension.start == 0.0
    candidate = search_space.candidate_scenario(s, search_space.load_space(space, s), [0.05])
    assert candidate.controller.params["bias"][3] == 0.05


def test_no_gymnasium_is_needed():
    code = ("import sys; sys.modules['gymnasium'] = None\n"
            "from biped_drake import load_scenario\n"
            "from biped_drake.controllers.linear_policy import linear_policy\n"
            "from biped_drake.walker import Walker\n"
            "print(linear_policy(Walker.from_scenario(load_scenario())).weights.shape)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "(26, 41)"


# ---------------------------------------------------------------- bad input, in one line

POLICIES = '''
import numpy as np

from biped_drake.control import gym_policy


@gym_policy
def short(observation):
    return np.zeros(3)


@gym_policy
def nan(observation):
    return np.full(26, np.nan)


@gym_policy
def generator_exit(observation):
    raise GeneratorExit("a BaseException, not an Exception")


def unmarked(observation):
    return np.zeros(26)


class Policy:
    def __call__(self, observation):
        return np.zeros(26)


instance = gym_policy(Policy())
'''
SIDE_EFFECT = ("from pathlib import Path\n"
               "Path(__file__).with_name('side_effect_ran').write_text('imported')\n\n"
               "def policy(observation):\n    return 0\n")
# A mark of its own making is no mark: the module must not run either.
FAKE_MARK = ("from pathlib import Path\n"
             "Path(__file__).with_name('side_effect_ran').write_text('imported')\n\n"
             "def gym_policy(f):\n    return f\n\n"
             "@gym_policy\ndef policy(observation):\n    return 0\n")

BAD_POLICY_CONFIGS = {
    "weights of too few rows": ("linear_policy", {"weights": [[0.0] * 41 for _ in range(3)]},
                                "controller.params.weights must be 26 rows (one per action entry, gym.action_mode "
                                "setpoint) of 41 numbers (one per observation entry), got shape (3, 41)"),
    "a row too short": ("linear_policy", {"weights": [[0.0] * 41 for _ in range(25)] + [[0.0] * 40]},
                        "controller.params.weights must be 26 rows"),
    "a NaN weight": ("linear_policy", {"weights": [[float("nan") if (i, j) == (3, 28) else 0.0 for j in range(41)]
                                                   for i in range(26)]},
                     ("controller.params.weights[3][28]", "must be finite, got nan")),
    "a weight that is text": ("linear_policy", {"weights": [["high"]]},
                              "controller.params.weights[0][0]: expected a number, got 'high'"),
    "a bias of the wrong length": ("linear_policy", {"bias": [0.1, 0.2]},
                                   "controller.params.bias must be 26 numbers (one per action entry, gym.action_mode "
                                   "setpoint), got shape (2,)"),
    "an unknown param": ("linear_policy", {"weight": []}, "unknown field 'controller.params.weight'"),
    "no policy named": ("gym_policy", {}, "controller.params.policy: name the policy as package.module:function"),
    "an unmarked policy": ("gym_policy", {"policy": "bad_policies:unmarked"},
                           "policy 'bad_policies:unmarked': bad_policies.unmarked is not a Gym policy; mark it with "
                           "@biped_drake.control.gym_policy"),
    "an unmarked module never runs": ("gym_policy", {"policy": "side_effect_policy:policy"}, "is not a Gym policy"),
    "a mark of the module's own never runs": ("gym_policy", {"policy": "fake_mark_policy:policy"},
                                              "fake_mark_policy.policy is not a Gym policy"),
    "a missing policy module": ("gym_policy", {"policy": "gone_module:policy"},
                                "policy 'gone_module:policy': cannot import 'gone_module' (no module of that name"),
    "a missing policy function": ("gym_policy", {"policy": "bad_policies:gone"},
                                  "bad_policies defines no function 'gone' (a Gym policy is a function marked"),
    "a policy without a module": ("gym_policy", {"policy": "short"}, "policy 'short': give package.module:function"),
    "an action of the wrong shape": ("gym_policy", {"policy": "bad_policies:short"},
                                     "the simulation stopped at t = 0.000 s: ValueError: the action of policy "
                                     "bad_policies:short must have shape (26,), got (3,)"),
    "a policy raising a BaseException": ("gym_policy", {"policy": "bad_policies:generator_exit"},
                                         "the simulation stopped at t = 0.000 s: GeneratorExit: a BaseException"),
    "a NaN action": ("gym_policy", {"policy": "bad_policies:nan"},
                     "the action of policy bad_policies:nan must be finite, got nan for lumbar_extension_setpoint"),
}


@pytest.fixture(scope="module")
def policies(tmp_path_factory):
    """A folder of policy modules, on the Python path for this module's tests."""
    folder = tmp_path_factory.mktemp("policies")
    (folder / "bad_policies.py").write_text(POLICIES)
    (folder / "side_effect_policy.py").write_text(SIDE_EFFECT)
    (folder / "fake_mark_policy.py").write_text(FAKE_MARK)
    sys.path.insert(0, str(folder))
    yield folder
    sys.path.remove(str(folder))
    assert not (folder / "side_effect_ran").exists()  # the unmarked module never ran


@pytest.mark.parametrize("case", sorted(BAD_POLICY_CONFIGS))
def test_bad_policies_are_one_line(case, policies, tmp_path):
    factory, params, needle = BAD_POLICY_CONFIGS[case]
    config = tmp_path / "bad.yaml"
    config.write_text(yaml.safe_dump({"controller": {"factory": factory, "params": params}}))
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        status = main(["walk", "--config", str(config), "--duration", "0.05", "--no-replay", "--quiet",
                       "--out", str(tmp_path / "out")])
    lines = err.getvalue().strip().splitlines()
    assert status == 2 and len(lines) == 1 and lines[0].startswith("biped-drake: error:"), err.getvalue()
    assert all(n in lines[0] for n in ((needle,) if isinstance(needle, str) else needle)), lines[0]


def test_a_marked_policy_object_walks(policies, scenario):
    s = with_controller(scenario, "gym_policy", 0.1, policy="bad_policies:instance")
    assert simulate(s).metrics["simulated_s"] == pytest.approx(0.1)


def test_a_python_policy_that_fails_says_so_in_one_line(scenario):
    def short(observation):
        return np.zeros(2)

    with pytest.raises(SimulationError) as error:
        simulate(dataclasses.replace(scenario, duration=0.1), controller=policy_controller(short))
    assert str(error.value) == ("the simulation stopped at t = 0.000 s: ValueError: the action of policy "
                                f"{short.__qualname__} must have shape (26,), got (2,)")
    with pytest.raises(TypeError, match="a policy is a callable observation -> action, got 'module:policy'"):
        policy_controller("module:policy")


@pytest.mark.parametrize("folder", ["linear_policy", "poor_start", "hand_free"])
def test_the_proofs_inputs_load(folder):
    """The scenario, space, objective and suite files of optimize's proofs (docs/optimize.md,
    docs/hand_free.md) load and check against each other."""
    from pathlib import Path

    from biped_drake import evaluate, objective
    from biped_drake.config import load_scenario

    here = Path(__file__).resolve().parents[1] / "scripts" / folder
    for config in sorted(here.glob("scenario*.yaml")) + sorted(here.glob("*best*.yaml")):
        scenario = load_scenario(config)
        search_space.load_space(here / "space.yaml", scenario)
    evaluate.load_suite(here / "suite.yaml")
    for goal in sorted(here.glob("objective*.yaml")):
        objective.load_objective(goal)
