"""The Gym observation: a named vector assembled from the plant state and the gait phase.

`observation_names(plant)` gives the layout, `observation_view(plant)` a namedview over it
and `format_layout` the table that `python -m biped_drake.gym --layout` prints. In order:

- ``<joint>_q`` for every joint DOF (rad, the plant's order; signs as in docs/model.md),
- ``<joint>_w``, their rates (rad/s),
- ``pelvis_height``: m, the pelvis origin's height above the ground plane (along its normal),
- ``pelvis_roll``, ``pelvis_pitch``, ``pelvis_yaw``: rad, the pelvis's orientation in world
  (Drake's RollPitchYaw of R_WP),
- ``pelvis_wx``, ``pelvis_wy``, ``pelvis_wz``: rad/s, its angular velocity in world,
- ``com_vx``, ``com_vy``, ``com_vz``: m/s, the whole body's centre-of-mass velocity in world,
- ``right_contact``, ``left_contact``: 1 while the foot is on the ground, else 0
  (GaitPhaseEstimator ``contact``),
- ``right_phase``, ``left_phase``: % of each leg's current gait cycle, 0 before its first
  heel strike (GaitPhaseEstimator ``phase``),
- ``schedule_phase``: % of the open-loop pattern's cycle (the right leg's; the left lags
  it by ``actuation.left_phase_offset``): where the feedforward that a relative action
  offsets stands.
"""

import numpy as np
from pydrake.common.containers import namedview
from pydrake.math import RollPitchYaw
from pydrake.systems.framework import LeafSystem

from biped_drake import model

_BODY_NAMES = ("pelvis_height", "pelvis_roll", "pelvis_pitch", "pelvis_yaw", "pelvis_wx", "pelvis_wy", "pelvis_wz",
               "com_vx", "com_vy", "com_vz")
_GAIT_NAMES = ("right_contact", "left_contact", "right_phase", "left_phase", "schedule_phase")

# name -> (unit, what), for the layout table.
_DESCRIPTIONS = {
    "q": ("rad", "joint angle"),
    "w": ("rad/s", "joint rate"),
    "pelvis_height": ("m", "pelvis origin above the ground plane"),
    "pelvis_roll": ("rad", "pelvis orientation in world, RollPitchYaw"),
    "pelvis_pitch": ("rad", "pelvis orientation in world, RollPitchYaw"),
    "pelvis_yaw": ("rad", "pelvis orientation in world, RollPitchYaw"),
    "pelvis_wx": ("rad/s", "pelvis angular velocity, world"),
    "pelvis_wy": ("rad/s", "pelvis angular velocity, world"),
    "pelvis_wz": ("rad/s", "pelvis angular velocity, world"),
    "com_vx": ("m/s", "centre-of-mass velocity, world"),
    "com_vy": ("m/s", "centre-of-mass velocity, world"),
    "com_vz": ("m/s", "centre-of-mass velocity, world"),
    "right_contact": ("1", "right foot on the ground (1) or not (0)"),
    "left_contact": ("1", "left foot on the ground (1) or not (0)"),
    "right_phase": ("%", "right leg's gait phase, from its last heel strike"),
    "left_phase": ("%", "left leg's gait phase, from its last heel strike"),
    "schedule_phase": ("%", "the open-loop pattern's phase (right leg)"),
}


def _state_names(plant):
    """The plant's [q; v] names, as `control.state_view` gives them."""
    return plant.GetPositionNames(add_model_instance_prefix=False) + plant.GetVelocityNames(
        add_model_instance_prefix=False)


def _joint_entries(plant):
    """Every revolute joint's angle, then its rate, named as in `control.state_view`."""
    names = _state_names(plant)
    return [n for n in names if n.endswith("_q")] + [n for n in names if n.endswith("_w")]


def observation_names(plant):
    """Every entry's name, in order (module docstring)."""
    return _joint_entries(plant) + list(_BODY_NAMES) + list(_GAIT_NAMES)


def observation_view(plant):
    """A namedview class over the observation: `obs.right_knee_q`, `obs.com_vx`, ..."""
    return namedview("Observation", observation_names(plant))


def observation_bounds(plant):
    """(low, high): contacts in [0, 1], phases in [0, 100] %, orientation angles in [-π, π];
    everything else unbounded."""
    names = observation_names(plant)
    low, high = np.full(len(names), -np.inf), np.full(len(names), np.inf)
    for i, name in enumerate(names):
        if name.endswith("_contact"):
            low[i], high[i] = 0.0, 1.0
        elif name.endswith("_phase"):
            low[i], high[i] = 0.0, 100.0
        elif name in ("pelvis_roll", "pelvis_pitch", "pelvis_yaw"):
            low[i], high[i] = -np.pi, np.pi
    return low, high


def format_layout(plant):
    """The observation's layout as a table: index, name, unit, meaning."""
    rows = []
    for i, name in enumerate(observation_names(plant)):
        unit, what = _DESCRIPTIONS.get(name) or _DESCRIPTIONS[name.rsplit("_", 1)[1]]
        rows.append(f"{i:3d}  {name:28s} {unit:6s} {what}")
    return "\n".join(rows)


def schedule_phase_percent(t, period):
    """% of the open-loop pattern's cycle at time t (s)."""
    return 100.0 * ((t / period) % 1.0)


def observation_vector(*, joints, height, rpy, w_WP, v_WCm, contact, phase, schedule_phase):
    """The observation from its parts (units as in the module docstring); `joints`: the
    joint angles then their rates."""
    return np.concatenate([joints, [height], rpy, w_WP, v_WCm, contact, phase, [schedule_phase]])


class WalkerObservation(LeafSystem):
    """The named observation vector of the walking body.

    .. pydrake_system::

        name: WalkerObservation
        input_ports:
        - state
        - body_poses
        - center_of_mass
        - contact
        - phase
        output_ports:
        - observation

    ``state``: the sensed [q; v]. ``body_poses``, ``center_of_mass``: the builder's
    kinematics of that state (a list of RigidTransform by BodyIndex; position then velocity,
    m and m/s, world), so the observation keeps no plant context of its own. ``contact``,
    ``phase``: the GaitPhaseEstimator's (2 each, right then left). ``observation``:
    `observation_names(plant)`, in the units of the module docstring. It depends on the
    state, the estimator's state and the time, not on the action (no direct feedthrough
    from a Gym action to it).
    """

    def __init__(self, walker):
        super().__init__()
        plant = walker.plant
        self._pelvis = int(plant.GetBodyByName("pelvis").index())
        self._up = walker.up
        self._period = walker.table.period
        names = observation_names(plant)
        # Where each joint entry and the pelvis's angular velocity sit in [q; v], by name.
        index = {name: i for i, name in enumerate(_state_names(plant))}
        self._joint_index = np.array([index[name] for name in _joint_entries(plant)])
        self._pelvis_w_index = np.array([index[name] for name in ("pelvis_wx", "pelvis_wy", "pelvis_wz")])
        self._state_port = self.DeclareVectorInputPort("state", plant.num_multibody_states())
        self._poses_port = self.DeclareAbstractInputPort("body_poses", plant.get_body_poses_output_port().Allocate())
        self._com_port = self.DeclareVectorInputPort("center_of_mass", 6)
        self._contact_port = self.DeclareVectorInputPort("contact", len(model.SIDES))
        self._phase_port = self.DeclareVectorInputPort("phase", len(model.SIDES))
        inputs = (self._state_port, self._poses_port, self._com_port, self._contact_port, self._phase_port)
        self.DeclareVectorOutputPort(
            "observation", len(names), self._calc_observation,
            prerequisites_of_calc={*(port.ticket() for port in inputs), self.time_ticket()},
        )

    def _calc_observation(self, context, output):
        x = self._state_port.Eval(context)
        X_WP = self._poses_port.Eval(context)[self._pelvis]
        output.SetFromVector(observation_vector(
            joints=x[self._joint_index],
            height=self._up @ X_WP.translation(),
            rpy=RollPitchYaw(X_WP.rotation()).vector(),
            w_WP=x[self._pelvis_w_index],
            v_WCm=self._com_port.Eval(context)[3:],
            contact=self._contact_port.Eval(context),
            phase=self._phase_port.Eval(context),
            schedule_phase=schedule_phase_percent(context.get_time(), self._period),
        ))
