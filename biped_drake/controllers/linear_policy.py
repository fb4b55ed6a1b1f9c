"""A linear feedback policy on the Gym observation: action = clip(W·observation + b).

`controller: {factory: linear_policy, params: {weights: [[...], ...], bias: [...]}}`. The
observation, the action (its mode, `relative` to the schedule by default, its bounds) and
the control period are the Gym environment's, from the scenario's `gym:` section, and the
action reaches the actuators through the environment's own `ActionToActivation`
(`gym.controller.gym_controller`). W has one row per action entry and one column per
observation entry (`env.action_names`, `env.observation_names`); the action is clipped to
the environment's action space. Zero weights and bias, relative, walk the open-loop
pattern bit for bit.

The weights are inline YAML, not a file: `config.yaml` then reproduces the run, a Dask
worker needs nothing beside it, and `--set` and an `optimize` space reach them as fields
(docs/shipped_controllers.md). A policy trained elsewhere writes `W.tolist()` there, or
runs as itself through the `gym_policy` controller.
"""

import dataclasses
from typing import List

import numpy as np

from biped_drake import control
from biped_drake.config import ConfigError
from biped_drake.gym.action import ActionParams, action_bounds, action_names
from biped_drake.gym.controller import gym_controller
from biped_drake.gym.observation import observation_names


@dataclasses.dataclass
class LinearPolicyParams:
    """`controller.params` of the linear policy."""

    # (action entries × observation entries): row i weighs the observation into action
    # entry i, in the action entry's unit per each observation entry's; empty: zeros.
    weights: List[List[float]] = dataclasses.field(default_factory=list)
    # One per action entry, in its unit; empty: zeros.
    bias: List[float] = dataclasses.field(default_factory=list)


@dataclasses.dataclass(frozen=True)
class LinearPolicy:
    """action = clip(weights·observation + bias, low, high): a Gym policy."""

    weights: np.ndarray  # (action entries, observation entries)
    bias: np.ndarray  # (action entries,)
    low: np.ndarray  # the action space's bounds
    high: np.ndarray

    def __call__(self, observation):
        return np.clip(self.weights @ observation + self.bias, self.low, self.high)


def _array(value, shape, where, expected, names):
    """`value` as floats of `shape` (zeros if it is empty), or a one-line ConfigError
    naming `where`; `names`: per axis, the entries' names, for a value that is not finite."""
    if value is None or (hasattr(value, "__len__") and len(value) == 0):
        return np.zeros(shape)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):  # ragged rows, or an entry that is not a number
        raise ConfigError(f"{where} must be {expected}, got {value!r:.80}") from None
    if array.shape != shape:
        raise ConfigError(f"{where} must be {expected}, got shape {array.shape}")
    bad = np.argwhere(~np.isfinite(array))
    if len(bad):
        at = tuple(bad[0])
        entry = "".join(f"[{i}]" for i in at)
        raise ConfigError(f"{where}{entry} ({' × '.join(n[i] for n, i in zip(names, at))}) must be finite, got "
                          f"{array[at]}")
    return array


def linear_policy(walker, *, weights=None, bias=None) -> LinearPolicy:
    """The policy of `weights` and `bias` (nested lists or arrays; None or empty: zeros) on
    the Gym observation and action of `walker.scenario`, checked: a wrong shape, a NaN or
    anything but a number is a one-line ConfigError naming the param and the shape."""
    p = ActionParams.from_walker(walker)
    actions, observations = action_names(p), observation_names(walker.plant)
    rows = f"one per action entry, gym.action_mode {p.mode}"
    low, high = action_bounds(p)
    return LinearPolicy(
        weights=_array(weights, (len(actions), len(observations)), "controller.params.weights",
                       f"{len(actions)} rows ({rows}) of {len(observations)} numbers (one per observation entry)",
                       (actions, observations)),
        bias=_array(bias, (len(actions),), "controller.params.bias", f"{len(actions)} numbers ({rows})", (actions,)),
        low=low, high=high)


@control.controller_factory(params=LinearPolicyParams)
def make(walker, **params):
    """The shipped factory (`--controller linear_policy`): params as `LinearPolicyParams`'."""
    return gym_controller(walker, linear_policy(walker, **params), "linear_policy")
