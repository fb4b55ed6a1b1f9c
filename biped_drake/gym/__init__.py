"""biped_drake.gym: the walking model as a Gymnasium environment (an optional extra,
`pip install -e '.[gym]'`).

    import gymnasium
    import biped_drake.gym  # registers BipedDrake-v0

    env = gymnasium.make("BipedDrake-v0", scenario="my_scenario.yaml")  # or no scenario: the defaults
    observation, info = env.reset(seed=0)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())

`gymnasium.make("biped_drake.gym:BipedDrake-v0")` imports this module itself. The
scenario's `gym:` section configures the environment; `python -m biped_drake.gym` prints
the observation's and the action's layout (docs/gym.md). The action, the observation and
the controllers that run a policy in a walk (`controller.py`) need no gymnasium.
"""

from biped_drake.gym.controller import gym_controller, policy_controller

try:
    import gymnasium
except ImportError:  # the extra is not installed: only the environment needs it
    gymnasium = None

if gymnasium is not None:
    from biped_drake.gym.env import ENV_ID, BipedWalkingEnv, perturbed_initial_state
    from biped_drake.gym.layout import format_layout

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point="biped_drake.gym.env:BipedWalkingEnv")

__all__ = ["ENV_ID", "BipedWalkingEnv", "format_layout", "gym_controller", "perturbed_initial_state",
           "policy_controller"]


def __getattr__(name):
    if name in __all__:  # only without gymnasium is a listed name missing
        raise ImportError(f"biped_drake.gym.{name} needs gymnasium: pip install -e '.[gym]'")
    raise AttributeError(f"module 'biped_drake.gym' has no attribute {name!r}")
