"""The walking model, built once from a scenario: what a controller needs to know of it.

`build_diagram` builds one and hands it to the controller's factory, `factory(walker,
**params)`; `Walker.from_scenario(scenario)` builds one alone (a notebook, a test, a
design script). It holds the finalized plant and everything derived from the scenario
that a controller would otherwise re-derive: the actuated joints and their actuator
constants (c_f, c_e, J0, ζ), their passive curves and the curves' mean inverse, the
equilibrium-point map both ways, the block table, the ground, the total mass and gravity
(from the plant), the initial state and the named views of state and activation.

The equilibrium-point map (Skelly & Chizeck 2001, 2.1): a flexor and an extensor moment
M_f, M_e >= 0 ask the joint for a set-point θ_ref with P_mean(θ_ref) = -(M_f - M_e) and a
stiffness K = c_f·M_f + c_e·M_e (`setpoints`); a set-point and a stiffness give the two
moments back (`activation`), clamped at 0 where K is too low for the net moment.
`modulate` changes a given activation by a set-point shift and a stiffness change, and
is exact at no change, even where the map does not invert (the hip's push block, whose
net moment is past the capped passive curve's range).
"""

import dataclasses
import functools

import numpy as np
from pydrake.multibody.plant import MultibodyPlant

from biped_drake import control, model
from biped_drake.activation import BlockTable, block_table
from biped_drake.actuators import ActuatorParams, actuator_gains
from biped_drake.config import ActuationConfig, ActuatorPattern, Scenario
from biped_drake.passive import MeanPassiveInverse, PassiveParams, mean_passive_moment, mean_passive_slope


@dataclasses.dataclass(frozen=True, eq=False)
class Walker:
    """The model a controller drives (module docstring). Build it with `from_scenario`, or
    take the one `build_diagram` passes to a factory."""

    scenario: Scenario
    plant: MultibodyPlant  # finalized: look bodies, frames and joints up by name
    joints: tuple  # the actuated joints, in the activation's order
    actuator: ActuatorParams  # per joint: c_f, c_e (1/rad), J0 (kg·m²), ζ
    passive: PassiveParams  # the actuated joints' passive curves (equation 1)
    table: BlockTable  # the scenario's open-loop schedule
    initial_state: np.ndarray  # the plant's [q; v] at t = 0
    ground_axes: np.ndarray  # R_WG: the ground's forward, cross and normal directions (world columns)

    @staticmethod
    def from_scenario(scenario: Scenario) -> "Walker":
        """The walker of `scenario` on a plant of its own (the one a walk would build)."""
        from pydrake.systems.framework import DiagramBuilder

        from biped_drake.diagram import make_walker

        return make_walker(scenario, DiagramBuilder())

    # ------------------------------------------------------------ lookups

    @property
    def n(self):
        """The number of actuated joints; an activation has 2n entries."""
        return len(self.joints)

    def index(self, joint):
        """The place of `joint` among the actuated joints (its flexor's in an activation)."""
        try:
            return self.joints.index(joint)
        except ValueError:
            raise KeyError(f"{joint!r} is not an actuated joint; actuated: {', '.join(self.joints)}") from None

    def pattern(self, joint) -> ActuatorPattern:
        """The scenario's actuator pattern of `joint` (a leg's joints share their DOF's)."""
        return self.scenario.actuation.dofs[model.generic_dof(joint)]

    @functools.cached_property
    def q_index(self):
        """(n,) the actuated joints' angles' places in q (and in [q; v])."""
        return model.joint_position_indices(self.plant, self.joints)

    @functools.cached_property
    def v_index(self):
        """(n,) the actuated joints' rates' places in v."""
        return model.joint_velocity_indices(self.plant, self.joints)

    @functools.cached_property
    def rate_index(self):
        """(n,) the actuated joints' rates' places in [q; v]."""
        return self.plant.num_positions() + self.v_index

    @functools.cached_property
    def StateView(self):
        """A namedview class over [q; v] (`x.right_knee_q`, `x.pelvis_vx`)."""
        return control.state_view(self.plant)

    @functools.cached_property
    def ActivationView(self):
        """A namedview class over an activation (`a.right_knee_flexor`, `a.right_knee_extensor`)."""
        return control.activation_view(self.joints)

    @functools.cached_property
    def inverse(self):
        """θ(M): the mean passive curve's inverse per actuated joint (rad from N·m)."""
        return MeanPassiveInverse(self.passive)

    @functools.cached_property
    def mass(self):
        """kg: the whole body's, payloads included."""
        return float(self.plant.CalcTotalMass(self.plant.CreateDefaultContext()))

    @functools.cached_property
    def gravity(self):
        """m/s²: the magnitude of the plant's gravity."""
        return float(np.linalg.norm(self.plant.gravity_field().gravity_vector()))

    @property
    def up(self):
        """The ground's normal (world); the ground plane passes through the origin."""
        return self.ground_axes[:, 2]

    @functools.cached_property
    def initial_com(self):
        """(3,) m, world: the centre of mass at t = 0 (the HAT controller holds its y)."""
        context = self.plant.CreateDefaultContext()
        self.plant.SetPositionsAndVelocities(context, self.initial_state)
        return self.plant.CalcCenterOfMassPositionInWorld(context)

    # ------------------------------------------------------------ the equilibrium-point map

    def moments(self, theta_ref, stiffness) -> control.EquilibriumPoint:
        """The flexor and extensor moments (N·m) that ask each joint for `theta_ref` (rad)
        at `stiffness` (N·m/rad), and where a moment was clamped at 0."""
        return control.equilibrium_point_moments(theta_ref=theta_ref, stiffness=stiffness,
                                                 flexor_c=self.actuator.flexor_c, extensor_c=self.actuator.extensor_c,
                                                 passive=self.passive)

    def activation(self, theta_ref, stiffness):
        """(2n,) the activation (flexors, then extensors, N·m) of `moments`."""
        ep = self.moments(theta_ref, stiffness)
        return np.concatenate([ep.flexor_moment, ep.extensor_moment])

    def moment_activation(self, moment, theta, omega, stiffness, newton_steps=5):
        """(2n,) the activation (N·m) whose actuators give each joint `moment` (N·m) at
        the joint angle `theta` (rad) and rate `omega` (rad/s), holding `stiffness` K
        (N·m/rad, > 0) where the caps allow: the set-point θ_ref that solves

            -P_mean(θ_ref) + K(θ_ref - θ) - B·ω = moment

        (the actuator's moment; the passive moments act beside it), by `newton_steps` of
        Newton's method (its slope K - P_mean' is at least K). B, the actuators' damping,
        and K are taken at the previous step's θ_ref. The solve is not exact everywhere:
        past a saturation angle the passive curve is flat, the actuator cannot place a
        set-point there, and K changing between steps can make the iterates alternate.
        For 7 % of joint states drawn from θ in [-0.3, 0.6] rad, ω in ±3 rad/s and
        moments in ±100 N·m the moment given misses the one asked by more than 1 N·m
        (mostly at the lumbar extension, saturated past 0.354 rad, and the knee, below
        -0.212 rad). At rest near the joints' rest angles it is within 1e-5 N·m, but the
        damping's compensation B·ω/K moves the set-point too: the lumbar's B is 24
        N·m·s/rad at K = 300, so 3 rad/s moves it 0.24 rad, past 0.354 from 0.15.

        Each moment is first cut to its actuator's cap, a flexing one to the flexor's,
        and K is lowered where its moments, K/(c_f + c_e) about the net -P_mean(θ_ref),
        would pass their caps: never a moment beyond a published peak, and never the
        unbounded K·(θ_ref - θ) of a cut activation (the actuator cuts the joint moment
        at the caps whatever it is asked)."""
        if newton_steps < 1:
            raise ValueError(f"newton_steps must be >= 1, got {newton_steps}")
        stiffness = np.broadcast_to(np.asarray(stiffness, float), (self.n,))
        if not np.all(np.isfinite(stiffness) & (stiffness > 0)):
            raise ValueError(f"stiffness must be finite and > 0 N·m/rad, got {stiffness}")
        caps = self.actuator.caps
        c_f, c_e = self.actuator.flexor_c, self.actuator.extensor_c
        moment = np.clip(np.asarray(moment, float), -caps[self.n:], caps[: self.n])
        theta, omega = np.asarray(theta, float), np.asarray(omega, float)
        flexor_room, extensor_room = caps[: self.n] * (c_f + c_e), caps[self.n:] * (c_f + c_e)
        damping = np.zeros(self.n)
        theta_ref = theta + moment / stiffness
        for _ in range(newton_steps):
            net = -mean_passive_moment(theta_ref, self.passive)
            # At least 1 N·m/rad: where the passive moment alone passes a cap, the actuator clamps.
            k = np.maximum(np.minimum(stiffness, np.minimum(flexor_room - c_e * net, extensor_room + c_f * net)), 1.0)
            residual = k * (theta_ref - theta) + net - damping * omega - moment
            theta_ref = theta_ref - residual / (k - mean_passive_slope(theta_ref, self.passive))
            ep = self.moments(theta_ref, k)
            damping = actuator_gains(ep.flexor_moment, ep.extensor_moment, self.actuator)[1]
        return np.concatenate([ep.flexor_moment, ep.extensor_moment])

    def setpoints(self, activation, *, flexor_c=None, extensor_c=None):
        """(θ_ref rad, K N·m/rad) per joint that `activation` asks for, as the actuator
        solves it (each moment first cut to its cap); flexor_c, extensor_c: another
        pattern's constants (default the scenario's)."""
        activation = np.minimum(np.asarray(activation, float), self.actuator.caps)
        m_f, m_e = activation[: self.n], activation[self.n:]
        c_f = self.actuator.flexor_c if flexor_c is None else flexor_c
        c_e = self.actuator.extensor_c if extensor_c is None else extensor_c
        return self.inverse(m_e - m_f), c_f * m_f + c_e * m_e

    def modulate(self, activation, *, setpoint_shift=0.0, stiffness_change=0.0, setpoint_range=(-np.inf, np.inf),
                 max_stiffness=np.inf, setpoints=None):
        """`activation` with each joint's set-point moved by `setpoint_shift` (rad) and its
        stiffness by `stiffness_change` (N·m/rad): activation + EP(θ + δθ, K + δK) - EP(θ, K),
        each moment clipped at 0. Exact at no change, whatever the activation.

        setpoint_range: (lower, upper) rad, per joint or for all, and max_stiffness (N·m/rad):
        the bounds that θ + δθ and K + δK are clipped to (K + δK is always clipped at 0).
        setpoints: `setpoints(activation)`, if already known (it costs the inverse's solve)."""
        theta, stiffness = self.setpoints(activation) if setpoints is None else setpoints
        moved = self.activation(np.clip(theta + setpoint_shift, *setpoint_range),
                                np.clip(stiffness + stiffness_change, 0.0, max_stiffness))
        change = moved - self.activation(theta, stiffness)
        # A joint asked for no change keeps its moments bit for bit (x + y - y is not x in floats).
        still = np.broadcast_to((np.asarray(setpoint_shift) == 0) & (np.asarray(stiffness_change) == 0), (self.n,))
        change[np.concatenate([still, still])] = 0.0
        return np.maximum(np.asarray(activation, float) + change, 0.0)

    def designed_actuation(self, overrides=None, where="design"):
        """The scenario's actuation with the equilibrium-point design of `design.yaml`
        (`overrides`, a mapping of its fields, on top) in place of its patterns: a base
        pattern for a controller that plays its own (`setpoint_table` reads it)."""
        import yaml

        from biped_drake import design
        from biped_drake.config import ConfigError, overlay_yaml

        cfg = design.load_design_config()
        if overrides:
            cfg = overlay_yaml(yaml.safe_dump(dict(overrides)), design.DesignConfig, cfg, where)
        designed = design.design_pattern(cfg, self.scenario.passive, design.load_kinematics())
        missing = sorted({model.generic_dof(j) for j in self.joints} - set(designed))
        if missing:
            raise ConfigError(f"{where}: no design for {missing[0]}")
        return dataclasses.replace(self.scenario.actuation, dofs={dof: d.pattern for dof, d in designed.items()})

    def setpoint_table(self, actuation: ActuationConfig = None):
        """(θ_ref rows, K rows), (rows, n) each: what each row of a schedule asks of the
        joints, and the schedule's BlockTable; default the scenario's own schedule."""
        actuation = actuation or self.scenario.actuation
        table = self.table if actuation is self.scenario.actuation else block_table(actuation, self.joints)
        c_f = np.array([actuation.dofs[model.generic_dof(j)].flexor_c for j in self.joints])
        c_e = np.array([actuation.dofs[model.generic_dof(j)].extensor_c for j in self.joints])
        rows = [self.setpoints(row, flexor_c=c_f, extensor_c=c_e) for row in table.levels]
        return np.array([t for t, _ in rows]), np.array([k for _, k in rows]), table
