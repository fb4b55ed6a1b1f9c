"""The controllers that put a Gym action, or a Gym policy, in the schedule's place.

`gym_controller(walker)` is the Gym environment's: its `action` input and `observation`
output become the environment's ports. `gym_controller(walker, policy)` closes the loop
inside the diagram instead: `PolicyAction` calls the policy (a callable, observation ->
action) every `gym.control_period` and holds its action, as the environment's `step`
does, so a policy trained on the environment walks `simulate`, `walk` and `evaluate` on the
same observation, the same action (mode, bounds, the activation that
`action.ActionToActivation` makes of it) and the same timing. `policy_controller(policy)`
is that controller's factory, for `simulate(scenario, controller=...)`. None of this
needs gymnasium.
"""

from pydrake.systems.framework import DiagramBuilder, LeafSystem

from biped_drake.gym.action import ActionParams, ActionToActivation, action_names, checked_action
from biped_drake.gym.observation import WalkerObservation, observation_names

OBSERVATION_INPUTS = ("state", "body_poses", "center_of_mass", "contact", "phase")


class PolicyAction(LeafSystem):
    """A Gym policy, sampled every control period: observation -> held action.

    .. pydrake_system::

        name: PolicyAction
        input_ports:
        - observation
        output_ports:
        - action

    ``observation``: `observation.observation_names(plant)`. ``action``: `action_names`'
    2n entries, the policy's action at the last multiple of `gym.control_period`; zeros
    before the first, as at the environment's reset. The action is set by an unrestricted
    update, which Drake applies before the plant's discrete step of the same time: the
    step from t_k already sees the action of the observation at t_k, as after the
    environment's `step(action)`.
    """

    def __init__(self, walker, policy, name):
        super().__init__()
        self._policy = policy
        self._names = action_names(ActionParams.from_walker(walker))
        self._what = f"the action of policy {name}"
        self._observation_port = self.DeclareVectorInputPort("observation", len(observation_names(walker.plant)))
        self._action = self.DeclareDiscreteState(len(self._names))
        self.DeclareStateOutputPort("action", self._action)
        self.DeclarePeriodicUnrestrictedUpdateEvent(walker.scenario.gym.control_period, 0.0, self._update)

    def _update(self, context, state):
        observation = self._observation_port.Eval(context).copy()  # the policy's to keep
        action = checked_action(self._policy(observation), self._names, self._what)
        state.get_mutable_discrete_state(self._action).set_value(action)


def gym_controller(walker, policy=None, name="policy"):
    """A Diagram of WalkerObservation and ActionToActivation with the inputs
    `feedforward_activation` and those of the observation (`OBSERVATION_INPUTS`), and the
    outputs `activation` and `observation`. Without `policy`, the action is the input
    `action` (the Gym environment's); with one (a callable observation -> action, named
    `name` in errors), a PolicyAction drives it."""
    builder = DiagramBuilder()
    to_activation = builder.AddNamedSystem("action_to_activation", ActionToActivation(walker))
    observation = builder.AddNamedSystem("observation", WalkerObservation(walker))
    builder.ExportInput(to_activation.GetInputPort("feedforward_activation"), "feedforward_activation")
    for port in OBSERVATION_INPUTS:
        builder.ExportInput(observation.GetInputPort(port), port)
    if policy is None:
        builder.ExportInput(to_activation.GetInputPort("action"), "action")
    else:
        decide = builder.AddNamedSystem("policy", PolicyAction(walker, policy, name))
        builder.Connect(observation.GetOutputPort("observation"), decide.GetInputPort("observation"))
        builder.Connect(decide.GetOutputPort("action"), to_activation.GetInputPort("action"))
    builder.ExportOutput(to_activation.GetOutputPort("activation"), "activation")
    builder.ExportOutput(observation.GetOutputPort("observation"), "observation")
    diagram = builder.Build()
    diagram.set_name("gym_controller" if policy is None else "policy_controller")
    return diagram


def policy_controller(policy, name=None):
    """The controller factory of `policy`, a callable observation -> action (np.ndarray
    each, as the Gym environment's), for `simulate(scenario, controller=...)` or
    `build_diagram`: no import and no mark, as any factory passed as a Python object.
    name: how errors name the policy (default: its qualified name)."""
    if not callable(policy):
        raise TypeError(f"policy_controller: a policy is a callable observation -> action, got {policy!r:.80}")
    name = name or getattr(policy, "__qualname__", None) or type(policy).__qualname__

    def factory(walker):
        return gym_controller(walker, policy, name)

    factory.__name__ = f"policy_controller({name})"
    return factory
