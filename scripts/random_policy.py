"""Runs episodes of the BipedDrake-v0 Gymnasium environment under a random (or zero)
policy and prints each episode's return, length and end.

With --benchmark it instead measures, in one process and one machine state, the
environment's steps per second under a zero action (which walks as the paper's pattern
does) against the simulator's own realtime factor on the walk's diagram without the Gym
layer (`run.simulate`'s way: one AdvanceTo), so the cost of the layer is known. Each is
timed by the wall clock and by the process's CPU time: on a shared machine the wall time
drifts with the other processes' load, the CPU time much less.
"""

import argparse
import dataclasses
import statistics
import time

import numpy as np

import biped_drake.gym
from biped_drake.config import load_scenario
from biped_drake.diagram import build_diagram


def run_episodes(env, *, episodes, policy, seed):
    for k in range(episodes):
        env.reset(seed=seed + k)
        env.action_space.seed(seed + k)
        total, steps = 0.0, 0
        while True:
            action = env.action_space.sample() if policy == "random" else np.zeros(env.action_space.shape)
            _, reward, terminated, truncated, info = env.step(action)
            total, steps = total + reward, steps + 1
            if terminated or truncated:
                break
        end = f"fell: {info['fall_reason']}" if terminated else "truncated at the duration"
        print(f"episode {k}: return {total:8.3f} over {steps} steps ({info['time']:.2f} s), {end}")


def _timed(run):
    """(wall s, CPU s) that `run()` takes."""
    wall, cpu = time.perf_counter(), time.process_time()
    run()
    return time.perf_counter() - wall, time.process_time() - cpu


def simulator_time(scenario, duration):
    """(wall s, CPU s) of `duration` simulated s of the walk's own diagram, the schedule
    driving it."""
    from pydrake.systems.analysis import Simulator

    w = build_diagram(scenario)
    simulator = Simulator(w.diagram)
    root = simulator.get_mutable_context()
    w.plant.SetPositionsAndVelocities(w.plant.GetMyMutableContextFromRoot(root), w.initial_state)
    simulator.Initialize()
    return _timed(lambda: simulator.AdvanceTo(duration))


def env_time(env, steps):
    """(wall s, CPU s) of `steps` steps under a zero action."""
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape)

    def run():
        for _ in range(steps):
            env.step(zero)

    return _timed(run)


def benchmark(scenario, *, duration, repeats):
    scenario = dataclasses.replace(scenario, duration=duration)
    env = biped_drake.gym.BipedWalkingEnv(scenario)
    steps = round(duration / scenario.gym.control_period)
    times = {"simulator": [], "env": []}
    for _ in range(repeats):  # interleaved, so that both see the same machine state
        times["simulator"].append(simulator_time(scenario, duration))
        times["env"].append(env_time(env, steps))
    print(f"median of {repeats} runs of {duration:g} s; zero action, {scenario.gym.control_period * 1e3:g} ms control")
    for k, clock in enumerate(("wall", "CPU")):
        sim = statistics.median(duration / t[k] for t in times["simulator"])
        env_steps = statistics.median(steps / t[k] for t in times["env"])
        env_rtf = env_steps * scenario.gym.control_period
        print(f"{clock:4s} time: simulator alone realtime factor {sim:5.2f}; Gym environment {env_steps:6.1f} steps/s, "
              f"realtime factor {env_rtf:5.2f}: the Gym layer costs {100 * (sim / env_rtf - 1):.0f} % more")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--config", help="a scenario YAML (its gym: section configures the environment)")
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--policy", choices=("random", "zero"), default="random")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--benchmark", action="store_true", help="time the environment against the simulator")
    parser.add_argument("--duration", type=float, default=10.0, help="s simulated per benchmark run")
    parser.add_argument("--repeats", type=int, default=3, help="benchmark runs of each")
    args = parser.parse_args()
    scenario = load_scenario(args.config)
    if args.benchmark:
        benchmark(scenario, duration=args.duration, repeats=args.repeats)
        return
    import gymnasium

    env = gymnasium.make(biped_drake.gym.ENV_ID, scenario=scenario)
    run_episodes(env, episodes=args.episodes, policy=args.policy, seed=args.seed)


if __name__ == "__main__":
    main()
