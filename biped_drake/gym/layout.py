"""`python -m biped_drake.gym [--config FILE]`: prints the observation's and the action's
layout (index, name, unit, and the action's bounds) for a scenario."""

import argparse
import sys

from biped_drake.config import ConfigError, load_scenario
from biped_drake.gym import action, observation
from biped_drake.cli import closed_stdout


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
    try:
        print(format_layout(load_scenario(args.config)))
    except ConfigError as e:
        print(f"biped-drake: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return closed_stdout("the layout")
    return 0


if __name__ == "__main__":
    sys.exit(main())
