"""Segment parameters of the 8-segment body from Winter's anthropometric tables.

Source: D. A. Winter, *Biomechanics and Motor Control of Human Movement*, Table 4.1
(mass fractions, centre-of-mass fractions and radii of gyration, from Dempster via
Miller & Nelson and Plagenhoef) and Fig. 4.1 (segment lengths as fractions of stature,
from Drillis & Contini). Values the tables do not give are marked "estimated" where they
are set. `scripts/generate_model.py` turns these numbers into `models/biped.sdf`.
"""

import dataclasses

import numpy as np

BODY_MASS_KG = 75.0
STATURE_M = 1.75

# Winter Table 4.1: segment mass / body mass. Winter's HAT (0.678) includes the pelvis
# (0.142); our HAT is the rest: 0.678 - 0.142 = 0.536.
MASS_FRACTION = {
    "hat": 0.678 - 0.142,
    "pelvis": 0.142,
    "thigh": 0.100,
    "shank": 0.0465,
    "foot": 0.0145,
}
# Winter Fig. 4.1: segment length / stature.
LENGTH_FRACTION = {"thigh": 0.245, "shank": 0.246, "foot": 0.152}
FOOT_WIDTH_FRACTION = 0.055  # Winter Fig. 4.1
ANKLE_HEIGHT_FRACTION = 0.039  # Winter Fig. 4.1 (foot height)
SHOULDER_HEIGHT_FRACTION = 0.818  # Winter Fig. 4.1 (glenohumeral joint)
# Winter Table 4.1: centre of mass from the proximal end / segment length.
COM_FRACTION = {"thigh": 0.433, "shank": 0.433, "foot": 0.50}
# Winter Table 4.1: radius of gyration about the centre of mass / segment length.
GYRATION_FRACTION = {"thigh": 0.323, "shank": 0.302, "foot": 0.475, "hat_with_pelvis": 0.496}
HAT_WITH_PELVIS_COM_FRACTION = 0.626  # Winter Table 4.1, from the greater trochanter
# de Leva 1996 Table 4 (male): longitudinal / transverse radius of gyration, used to
# scale Winter's single radius to the long axis, which Winter does not give.
LONGITUDINAL_GYRATION_RATIO = {"thigh": 0.149 / 0.329, "shank": 0.103 / 0.255, "hat": 0.191 / 0.372}

# Estimated: not in Winter's tables.
HIP_HALF_WIDTH_M = 0.085  # half the hip-joint-centre distance (typical adult 0.16-0.18 m)
LUMBAR_HEIGHT_ABOVE_HIP_M = 0.10  # L4-L5 above the hip joint centres
PELVIS_COM_ABOVE_HIP_M = 0.05
FOOT_HEEL_BEHIND_ANKLE_M = 0.05  # ankle lies behind the foot ellipsoid's centre by this
FOOT_SEMI_HEIGHT_M = 0.035


@dataclasses.dataclass(frozen=True)
class Segment:
    """One rigid segment. Positions are in metres in its own frame, whose origin is the
    segment's proximal joint and whose axes are parallel to the world's in the zero
    posture (x forward, y left, z up)."""

    name: str
    mass_kg: float
    p_com: tuple  # centre of mass
    inertia_diag: tuple  # principal moments about the centre of mass, kg·m² (x, y, z)
    ellipsoid_center: tuple
    ellipsoid_semi_axes: tuple  # m, along x, y, z


def _rod_inertia(mass, length, gyration_fraction, longitudinal_ratio):
    r = gyration_fraction * length
    transverse = mass * r**2
    return (transverse, transverse, mass * (longitudinal_ratio * r) ** 2)


def segments(body_mass_kg=BODY_MASS_KG, stature_m=STATURE_M):
    """The 8 segments, keyed by name (left and right legs are mirror images)."""
    m, h = body_mass_kg, stature_m
    thigh_len = LENGTH_FRACTION["thigh"] * h
    shank_len = LENGTH_FRACTION["shank"] * h
    foot_len = LENGTH_FRACTION["foot"] * h
    ankle_height = ANKLE_HEIGHT_FRACTION * h

    hat_with_pelvis_len = (SHOULDER_HEIGHT_FRACTION - 0.530) * h
    m_hat_pelvis = (MASS_FRACTION["hat"] + MASS_FRACTION["pelvis"]) * m
    z_hat_pelvis_com = HAT_WITH_PELVIS_COM_FRACTION * hat_with_pelvis_len
    m_pelvis = MASS_FRACTION["pelvis"] * m
    m_hat = MASS_FRACTION["hat"] * m
    # HAT alone: remove the pelvis from Winter's HAT-with-pelvis centre of mass.
    z_hat_com_above_hip = (m_hat_pelvis * z_hat_pelvis_com - m_pelvis * PELVIS_COM_ABOVE_HIP_M) / m_hat
    r_hat = GYRATION_FRACTION["hat_with_pelvis"] * hat_with_pelvis_len
    hat_inertia = (m_hat * r_hat**2, m_hat * r_hat**2, m_hat * (LONGITUDINAL_GYRATION_RATIO["hat"] * r_hat) ** 2)
    z_hat_com = z_hat_com_above_hip - LUMBAR_HEIGHT_ABOVE_HIP_M

    # Pelvis: estimated as a uniform solid ellipsoid of its visual shape.
    pelvis_axes = (0.10, HIP_HALF_WIDTH_M + 0.05, 0.10)
    pelvis_inertia = tuple(
        m_pelvis / 5 * (pelvis_axes[j] ** 2 + pelvis_axes[k] ** 2) for j, k in ((1, 2), (0, 2), (0, 1))
    )

    def leg(side):
        m_thigh = MASS_FRACTION["thigh"] * m
        m_shank = MASS_FRACTION["shank"] * m
        m_foot = MASS_FRACTION["foot"] * m
        r_foot = GYRATION_FRACTION["foot"] * foot_len
        foot_center = (FOOT_HEEL_BEHIND_ANKLE_M, 0.0, -(ankle_height - FOOT_SEMI_HEIGHT_M))
        return {
            f"{side}_thigh": Segment(
                f"{side}_thigh",
                m_thigh,
                (0.0, 0.0, -COM_FRACTION["thigh"] * thigh_len),
                _rod_inertia(m_thigh, thigh_len, GYRATION_FRACTION["thigh"], LONGITUDINAL_GYRATION_RATIO["thigh"]),
                (0.0, 0.0, -0.5 * thigh_len),
                (0.075, 0.075, 0.5 * thigh_len),
            ),
            f"{side}_shank": Segment(
                f"{side}_shank",
                m_shank,
                (0.0, 0.0, -COM_FRACTION["shank"] * shank_len),
                _rod_inertia(m_shank, shank_len, GYRATION_FRACTION["shank"], LONGITUDINAL_GYRATION_RATIO["shank"]),
                (0.0, 0.0, -0.5 * shank_len),
                (0.05, 0.05, 0.5 * shank_len),
            ),
            # Winter's foot centre of mass lies midway along the foot; we put it at the
            # ellipsoid's centre, and its radius of gyration applies about y and z.
            f"{side}_foot": Segment(
                f"{side}_foot",
                m_foot,
                foot_center,
                (m_foot * (0.5 * FOOT_WIDTH_FRACTION * h) ** 2, m_foot * r_foot**2, m_foot * r_foot**2),
                foot_center,
                (0.5 * foot_len, 0.5 * FOOT_WIDTH_FRACTION * h, FOOT_SEMI_HEIGHT_M),
            ),
        }

    segs = {
        "pelvis": Segment(
            "pelvis",
            m_pelvis,
            (0.0, 0.0, PELVIS_COM_ABOVE_HIP_M),
            pelvis_inertia,
            (0.0, 0.0, PELVIS_COM_ABOVE_HIP_M),
            pelvis_axes,
        ),
        "hat": Segment(
            "hat",
            m_hat,
            (0.0, 0.0, z_hat_com),
            hat_inertia,
            (0.0, 0.0, z_hat_com),
            (0.12, 0.18, 0.5 * hat_with_pelvis_len + 0.1),
        ),
    }
    segs.update(leg("right"))
    segs.update(leg("left"))
    return segs


def joint_positions(stature_m=STATURE_M):
    """Joint centres in the parent segment's frame (m), keyed by child segment."""
    h = stature_m
    thigh_len = LENGTH_FRACTION["thigh"] * h
    shank_len = LENGTH_FRACTION["shank"] * h
    return {
        "hat": np.array([0.0, 0.0, LUMBAR_HEIGHT_ABOVE_HIP_M]),
        "right_thigh": np.array([0.0, -HIP_HALF_WIDTH_M, 0.0]),
        "left_thigh": np.array([0.0, HIP_HALF_WIDTH_M, 0.0]),
        "right_shank": np.array([0.0, 0.0, -thigh_len]),
        "left_shank": np.array([0.0, 0.0, -thigh_len]),
        "right_foot": np.array([0.0, 0.0, -shank_len]),
        "left_foot": np.array([0.0, 0.0, -shank_len]),
    }


def standing_hip_height(stature_m=STATURE_M):
    """Height of the hip joint centres (m) when standing straight on flat feet."""
    return (LENGTH_FRACTION["thigh"] + LENGTH_FRACTION["shank"] + ANKLE_HEIGHT_FRACTION) * stature_m
