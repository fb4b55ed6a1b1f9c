"""Implicit joint damping: how the explicit moments stay stable in a large discrete step.

Drake's discrete plant takes `applied_generalized_force` explicitly. A damping moment
-B·ω with B a diagonal over the joints is then stable only while h·λmax(M⁻¹B) < 2. The
lumbar and hip actuators couple through the pelvis: λmax ≈ 1500 /s for the default
schedule, so h < 1.4 ms, although each joint alone (h·B/J_eff < 2) would allow 2 ms.

SAP and lagged (not TAMSI) integrate the plant's own joint damping implicitly. So each
joint gets a damping D in the plant and +D·ω added to the applied moments: the two cancel
in continuous time, so the model is unchanged, and the step becomes

    (M + hD)·Δv = -h·B·ω + h·(the other moments),

which is stable for every explicit damping B <= 2D, at any h: the step's factor
(M + hD)⁻¹·hB has its eigenvalues in [0, 2). The price is the hD beside M, an inertia the
continuous model does not have, so D is kept small: D = `fraction`·B_worst, B_worst the
worst explicit damping the joint can meet (its actuators' largest over the schedule plus
the passive band's largest, at the moment cap). Fraction 0.5 would make the step at
B_worst the trapezoidal rule, -B·(ω_n + ω_n+1)/2; the default 0.6 keeps a margin for the
explicit passive stiffness K at the cap, which one joint's step bears while
h²K/J < 4 + 2h(2D - B)/J (tests/test_passive.py: at 5 ms the ankles need it). Fraction 1,
backward Euler at B_worst, doubles the added inertia and leaves room for activations 4x
as strong as the schedule's (B grows as √M). Against its 1 ms self, the 30 s walk at a
5 ms step strides 1.0 % shorter with fraction 1, 0.7 % with 0.5 and as long with 0.6.
"""

import numpy as np

from biped_drake.actuators import ActuatorParams, actuator_gains
from biped_drake.passive import PassiveParams, max_band_damping


def worst_explicit_damping(passive: PassiveParams, actuator: ActuatorParams = None, activation_rows=()):
    """{joint: B_worst} in N·m·s/rad for every passive joint: the largest explicit damping
    the joint meets.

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


def plant_damping(numerics, passive: PassiveParams, actuator: ActuatorParams = None, activation_rows=()):
    """{joint: D} in N·m·s/rad: the plant joint damping that `numerics` (a NumericsConfig)
    asks for, `implicit_damping_fraction` of the worst explicit damping; {} without
    implicit damping."""
    if not numerics.implicit_damping:
        return {}
    worst = worst_explicit_damping(passive, actuator, activation_rows)
    return {joint: numerics.implicit_damping_fraction * b for joint, b in worst.items()}


def compensation_gain(plant, damping):
    """The (nv, nq + nv) matrix that maps the plant state [q; v] to +D·ω on each joint."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    gain = np.zeros((nv, nq + nv))
    for joint, d in damping.items():
        i = plant.GetJointByName(joint).velocity_start()
        gain[i, nq + i] = d
    return gain
