"""biped_drake.gym: the walking model as a Gymnasium environment (an optional extra,
`pip install -e '.[gym]'`).

    import gymnasium
    import biped_drake.gym  # registers BipedDrake-v0

    env = gymnasium.make("BipedDrake-v0", scenario="my_scenario.yaml")  # or no scenario: the defaults
    observation, info = env.reset(seed=0)
    observation, reward, terminated, truncated, info = env.step(env.action_space.sample())

`gymnasium.make("biped_drake.gym:BipedDrake-v0")` imports this module itself. The
scenario's `gym:` section configures the environment; `python -m biped_drake.gym` prints
the observation's and the action's layout (docs/gym.md).
"""

try:
    import gymnasium
except ImportError as e:  # pragma: no cover - the extra is not installed
    raise ImportError("biped_drake.gym needs gymnasium: pip install -e '.[gym]'") from e

from biped_drake.gym.env import ENV_ID, BipedWalkingEnv, gym_controller, perturbed_initial_state
from biped_drake.gym.layout import format_layout

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="biped_drake.gym.env:BipedWalkingEnv")

__all__ = ["ENV_ID", "BipedWalkingEnv", "format_layout", "gym_controller",
           "perturbed_initial_state"]
