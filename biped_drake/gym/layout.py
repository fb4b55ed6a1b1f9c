"""`python -m biped_drake.gym [--config FILE]`: prints the observation's and the action's
layout (index, name, unit, and the action's bounds) for a scenario."""

import argparse

from biped_drake.config import load_scenario
from biped_drake.gym import action, observation


def format_layout(scenario=None):
    """Both layouts as text, for `scenario` (None: the shipped defaults)."""
    from biped_drake.gym.env import BipedWalkingEnv

    env = BipedWalkingEnv(scenario)
    params = env.walking_diagram.controller.GetSubsystemByName("action_to_activation").params
    return "\n".join([
        f"# observation: {len(env.observation_names)} entries",
        observation.format_layout(env.walking_diagram.plant),
        "",
        f"# action: {len(env.action_names)} entries, held for {env.scenario.gym.control_period:g} s",
        action.format_action_layout(params),
    ])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--config", help="a scenario YAML (its gym: section sets the action mode)")
    args = parser.parse_args(argv)
    print(format_layout(load_scenario(args.config)))


if __name__ == "__main__":
    main()
