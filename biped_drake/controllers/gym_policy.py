"""Any Gym policy in a walk: `controller: {factory: gym_policy, params: {policy: NAME}}`.

NAME is "package.module:function", a callable observation -> action (np.ndarray each, as
the Gym environment's) marked `@biped_drake.control.gym_policy`: a policy trained outside
(Stable-Baselines3, CleanRL) then walks `walk`, `evaluate` and `optimize` on the
environment's observation, action and control period (the scenario's `gym:` section), and
gets the same scorecard as any controller. As a controller factory's, the module's source
is read for the mark before the module is imported. In Python, pass the callable itself:
`simulate(scenario, controller=biped_drake.gym.policy_controller(policy))`.
"""

import dataclasses

from biped_drake import control
from biped_drake.config import ConfigError
from biped_drake.gym.controller import gym_controller


@dataclasses.dataclass
class GymPolicyParams:
    """`controller.params` of the gym_policy controller."""

    policy: str = ""  # "package.module:function", marked @biped_drake.control.gym_policy


@control.controller_factory(params=GymPolicyParams)
def make(walker, policy=""):
    """The shipped factory (`--controller gym_policy`): the named policy's controller."""
    if not policy:
        raise ConfigError("controller.params.policy: name the policy as package.module:function (a callable "
                          "marked @biped_drake.control.gym_policy)")
    return gym_controller(walker, control.resolve_policy(policy), policy)
