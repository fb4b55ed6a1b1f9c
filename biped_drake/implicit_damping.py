"""Implicit joint damping: how the explicit moments stay stable in a large discrete step.

Drake's discrete plant takes `applied_generalized_force` explicitly. A damping moment
-B·ω with B a diagonal over the joints is then stable only while h·λmax(M⁻¹B) < 2. The
lumbar and hip actuators couple through the pelvis: λmax ≈ 1500 /s for the default
schedule, so h < 1.4 ms, although each joint alone (h·B/J_eff < 2) would allow 2 ms.

SAP and lagged (not TAMSI) integrate the plant's own joint damping implicitly. So each
joint gets a damping D in the plant and +D·ω added to the applied moments: the two cancel
in continuous time, so the model is unchanged, and the step becomes

    (M + hD)·Δv = h·(τ - B·ω)   (the damping part of τ written out),

which is stable for every explicit damping B <= 2D, at any h. D is the worst explicit
damping the joint can meet: its actuators' largest over the schedule (activations up to
4x as strong still have B <= 2D, since B grows as √M) plus the passive band's largest
(at the moment cap). The price is an O(h·D) lag on the joint's fast modes, which no
step of this size resolves anyway.
"""

import numpy as np

from biped_drake.actuators import ActuatorParams, actuator_gains
from biped_drake.passive import PassiveParams, max_band_damping


def worst_explicit_damping(passive: PassiveParams, actuator: ActuatorParams = None, activation_rows=()):
    """{joint: D} in N·m·s/rad for every passive joint.

    actuator, activation_rows: the actuators, if any, and the (rows, 2n) flexor then
    extensor moments (N·m) they meet, e.g. the rows of the schedule's BlockTable.
    """
    damping = dict.fromkeys(passive.joint_names, max_band_damping(passive))
    if actuator is not None:
        n = len(actuator.joint_names)
        worst = np.max([actuator_gains(row[:n], row[n:], actuator)[1] for row in np.asarray(activation_rows)], axis=0)
        for joint, b in zip(actuator.joint_names, worst):
            damping[joint] += float(b)
    return damping


def compensation_gain(plant, damping):
    """The (nv, nq + nv) matrix that maps the plant state [q; v] to +D·ω on each joint."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    gain = np.zeros((nv, nq + nv))
    for joint, d in damping.items():
        i = plant.GetJointByName(joint).velocity_start()
        gain[i, nq + i] = d
    return gain
