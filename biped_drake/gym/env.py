"""BipedWalkingEnv: the walking diagram as a Gymnasium environment, built on DrakeGymEnv.

The diagram is the one `build_diagram` gives every walk, with `controller.gym_controller`
in the controller's place: it turns the `action` into the actuators' activation
(`action.ActionToActivation`, on the schedule's `feedforward_activation`) and assembles the
`observation` (`observation.WalkerObservation`), both exported as the diagram's own ports.
The HAT controller, the disturbances, the fall rule (`run.fall_monitor`) and the
scenario's duration are the walk's own.
"""

import dataclasses

import gymnasium as gym
import numpy as np
from pydrake.geometry import Meshcat, MeshcatParams
from pydrake.gym import DrakeGymEnv
from pydrake.systems.analysis import Simulator

from biped_drake import model
from biped_drake.config import ConfigError, Scenario, load_scenario, validate
from biped_drake.diagram import build_diagram, initial_state
from biped_drake.gym.action import action_bounds, action_names, checked_action
from biped_drake.gym.controller import gym_controller
from biped_drake.gym.observation import observation_bounds, observation_names
from biped_drake.gym.reward import WalkingReward
from biped_drake.run import collect_log, fall_monitor  # the walk's own fall rule and log

ENV_ID = "BipedDrake-v0"
EXPORTED_PORTS = ("action", "observation")
_END_TOLERANCE = 1e-9  # s


def perturbed_initial_state(plant, scenario: Scenario, rng: np.random.Generator):
    """The plant's [q; v] at a reset: the scenario's initial posture with every joint angle
    and rate moved by normal noise of SD `gym.initial_angle_noise` (rad, kept within the
    joint's limits) and `gym.initial_rate_noise` (rad/s), then placed on the ground as
    `diagram.initial_state` places the unperturbed one. The draws come from `rng` in a
    fixed order, so one seed gives one state."""
    init, g = scenario.initial_state, scenario.gym
    noise = rng.standard_normal((2, len(model.JOINT_NAMES)))
    angles, rates = {}, {}
    for name, angle_noise, rate_noise in zip(model.JOINT_NAMES, *noise):
        joint = plant.GetJointByName(name)
        angle = init.joint_angles.get(name, joint.get_default_angle()) + g.initial_angle_noise * angle_noise
        angles[name] = float(np.clip(angle, joint.position_lower_limits()[0], joint.position_upper_limits()[0]))
        rates[name] = init.joint_velocities.get(name, 0.0) + g.initial_rate_noise * rate_noise
    moved = dataclasses.replace(init, joint_angles=angles, joint_velocities=rates)
    return initial_state(plant, dataclasses.replace(scenario, initial_state=moved))[0]


def _load(scenario):
    if scenario is None or isinstance(scenario, Scenario):
        scenario = scenario or load_scenario()
        validate(scenario)
        return scenario
    return load_scenario(scenario)  # a path


class BipedWalkingEnv(DrakeGymEnv):
    """The walking model as a Gymnasium environment (docs/gym.md).

    scenario: a Scenario, the path of a scenario YAML, or None for the shipped defaults;
    its `gym:` section sets the control period, the action mode, the reward weights and
    the reset noise. render_mode: None, or "human" for a live Meshcat view (its address
    in `env.meshcat.web_url()`), drawn while stepping. log: keep the walk's log of each
    episode (`episode_log()`); without it the steps are about 15 % faster.

    - action: `action_names` (`env.action_names`), bounded by the actuators' ranges,
      held for `gym.control_period`;
    - observation: `observation_names` (`env.observation_names`);
    - reward: `reward.reward_terms`, each term in `info`;
    - terminated: the walk's fall rule (or a contact solver that diverges), with
      `info["fall_reason"]`; truncated: at the scenario's `duration`.
    """

    metadata = {"render_modes": ["human"]}

    def __init__(self, scenario=None, render_mode=None, log=False):
        scenario = _load(scenario)
        if render_mode not in (None, "human"):
            raise ConfigError(f"render_mode must be None or 'human', got {render_mode!r}")
        meshcat = Meshcat(MeshcatParams(host="localhost")) if render_mode == "human" else None
        w = build_diagram(scenario, controller=gym_controller, meshcat=meshcat, export_ports=EXPORTED_PORTS, log=log)
        simulator = Simulator(w.diagram)
        self._fall = {}
        simulator.set_monitor(fall_monitor(w, scenario, self._fall))
        params = w.controller.GetSubsystemByName("action_to_activation").params
        self._reward = WalkingReward(w, scenario)
        super().__init__(
            simulator=simulator,
            time_step=scenario.gym.control_period,
            action_space=gym.spaces.Box(*action_bounds(params), dtype=np.float64),
            observation_space=gym.spaces.Box(*observation_bounds(w.plant), dtype=np.float64),
            reward=self._reward,
            action_port_id="action",
            observation_port_id="observation",
            render_mode=render_mode,
        )
        # DrakeGymEnv writes its own render modes into the class's metadata.
        self.metadata = {"render_modes": ["human"], "render_fps": scenario.log.replay_rate}
        self.scenario = scenario
        self.walking_diagram = w
        self.meshcat = meshcat
        self.action_names = action_names(params)
        self.observation_names = observation_names(w.plant)
        self._zero_action = np.zeros(self.action_space.shape)
        self._loggers = [w.state_logger, *w.loggers.values()] if log else []

    def reset(self, *, seed=None, options=None):
        """The scenario's initial state, perturbed from `self.np_random` (seeded by `seed`),
        at t = 0 with every system's state at its default.

        Not DrakeGymEnv.reset: that initializes the simulator before its reset handler
        sets the state, so the gait estimator would take its contacts from the last
        episode's pose."""
        gym.Env.reset(self, seed=seed)
        if options:
            raise ValueError(f"{ENV_ID} takes no reset options, got {sorted(options)}")
        w, root = self.walking_diagram, self.simulator.get_mutable_context()
        w.diagram.SetDefaultContext(root)
        root.SetTime(0.0)
        x0 = perturbed_initial_state(w.plant, self.scenario, self.np_random)
        self.action_port.FixValue(root, self._zero_action)
        w.set_initial_state(root, x0)
        for logger in self._loggers:  # a log per episode, not one that grows over a training run
            logger.FindMutableLog(root).Clear()
        self._fall.clear()
        self.simulator.Initialize()
        return self.observation_port.Eval(root).copy(), self._info(root)

    def step(self, action):
        """Holds `action` for one control period, as DrakeGymEnv.step does, with the fall
        rule's reason and the reward's terms in `info`, truncation at the scenario's
        duration, and a diverging contact solver counted as a fall, as `run.simulate`
        counts it. (DrakeGymEnv.step of Drake 1.51.1 never calls its info handler, whose
        test reads `info_handler is callable(info_handler)`, and reports a solver failure
        as a truncation.)"""
        action = self._checked_action(action)
        root = self.simulator.get_mutable_context()
        self.action_port.FixValue(root, action)
        start = root.get_time()
        # Whole periods from t = 0, so that the end times do not drift with round-off.
        end = (round(start / self.time_step) + 1) * self.time_step
        try:
            self.simulator.AdvanceTo(end)
        except RuntimeError as e:
            if "failed to converge" not in str(e):
                raise
            self._fall.update(time=float(root.get_time()), reason="the discrete contact solver diverged")
        # A fall ends the period where the fall rule fired.
        terms = self._reward.terms(root, period=self.time_step if root.get_time() == end else root.get_time() - start)
        terminated = bool(self._fall)
        truncated = not terminated and root.get_time() >= self.scenario.duration - _END_TOLERANCE
        info = self._info(root)
        info.update((name, value) for name, value in terms.items() if name != "reward")
        return self.observation_port.Eval(root).copy(), float(terms["reward"]), terminated, bool(truncated), info

    def _checked_action(self, action):
        """`action` as floats, or a ValueError saying what is wrong with it (the action port
        would raise a TypeError naming none of it). Values beyond the action space's bounds
        stay as they are: the actuators clip them."""
        return checked_action(action, self.action_names)

    def episode_log(self):
        """The episode so far as `run.collect_log` gives a walk's log (log.npz's arrays), for
        `gait_metrics`, `figures` or `scripts/check_walk.py`; needs `log=True`."""
        if not self._loggers:
            raise ValueError("episode_log() needs an environment made with log=True")
        return collect_log(self.walking_diagram, self.simulator.get_context())

    def render(self):
        """Nothing to do: in "human" mode the Meshcat view is drawn while stepping, at the
        scenario's log.replay_rate."""
        return None

    def _info(self, root):
        return {"time": float(root.get_time()), "fell": bool(self._fall), "fall_reason": self._fall.get("reason", "")}
