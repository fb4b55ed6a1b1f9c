"""The Gym reward: forward progress at a target speed, minus the HAT controller's effort
(the paper's open question, how much external help the walk needs, made a cost), minus
the actuators' work.

Each term covers one control period T and is read from the diagram context at the
period's end (a rectangle rule at the control rate; a fall cuts the last period short):

- ``progress`` (s): T·max(0, 1 - |v - v*|/v*), v the centre of mass's velocity along the
  ground's forward axis, v* `gym.target_speed`: T at the target speed, 0 at standstill or
  at twice the target.
- ``hat_effort`` (s): T·(|F|² + |M/ℓ|²)/W², the HAT wrench (force F, moment M) in body
  weights W, a moment counted as the force that makes it at ℓ = 1 m: the mean square of
  metrics.json's `hat_force_rms_percent_body_weight`, summed over the axes.
- ``actuator_work`` (J): T·Σ|M_i·ω_i| over the actuated joints, positive and negative work
  alike (the actuators' moments, including their stiffness and damping terms).

    reward = progress_weight·progress - hat_effort_weight·hat_effort - actuator_work_weight·actuator_work
"""

import numpy as np


HAT_MOMENT_ARM = 1.0  # m: a HAT moment counts as the force that makes it at this arm
TERMS = ("progress", "hat_effort", "actuator_work")


def reward_terms(*, forward_speed, hat_wrench, actuator_moment, rates, body_weight, period, gym):
    """{term: value} of one control period (module docstring); `reward_<term>`, each
    term's signed, weighted share of the reward; and `reward`, their sum.

    forward_speed: m/s. hat_wrench: moment xyz (N·m) then force xyz (N). actuator_moment,
    rates: the actuators' generalized forces (N·m, 0 where unactuated) and the plant's
    velocities, both nv. body_weight: N. period: s. gym: the scenario's GymConfig."""
    target = gym.target_speed
    progress = period * max(0.0, 1.0 - abs(forward_speed - target) / target)
    moment, force = hat_wrench[:3] / HAT_MOMENT_ARM, hat_wrench[3:]
    hat_effort = period * float(force @ force + moment @ moment) / body_weight**2
    work = period * float(np.abs(actuator_moment * rates).sum())
    terms = {"progress": float(progress), "hat_effort": float(hat_effort), "actuator_work": float(work)}
    shares = {
        "reward_progress": gym.progress_weight * terms["progress"],
        "reward_hat_effort": -gym.hat_effort_weight * terms["hat_effort"],
        "reward_actuator_work": -gym.actuator_work_weight * terms["actuator_work"],
    }
    return {**terms, **shares, "reward": sum(shares.values())}


class WalkingReward:
    """The reward terms of the control period that ends at a WalkingDiagram's root context.

    Called as `reward(system, context)` (DrakeGymEnv's reward signature) it gives the
    reward; `terms(context)` gives every term (`reward_terms`)."""

    def __init__(self, w, scenario):
        self._plant = w.plant
        self._hat, self._wrench = w.hat_controller, w.hat_controller.GetOutputPort("wrench")
        self._actuator, self._moment = w.actuator, w.actuator.GetOutputPort("generalized_force")
        self._forward = w.walker.ground_axes[:, 0]
        self._body_weight = w.walker.mass * w.walker.gravity
        self._gym = scenario.gym

    def terms(self, root_context, period=None):
        """The terms over the `period` s (default: the control period) that end now."""
        plant_context = self._plant.GetMyContextFromRoot(root_context)
        v_WCm = self._plant.CalcCenterOfMassTranslationalVelocityInWorld(plant_context)
        return reward_terms(
            forward_speed=float(self._forward @ v_WCm),
            hat_wrench=self._wrench.Eval(self._hat.GetMyContextFromRoot(root_context)),
            actuator_moment=self._moment.Eval(self._actuator.GetMyContextFromRoot(root_context)),
            rates=self._plant.GetVelocities(plant_context),
            body_weight=self._body_weight,
            period=self._gym.control_period if period is None else period,
            gym=self._gym,
        )

    def __call__(self, system, context):
        return self.terms(context)["reward"]
