"""The body: the 8-segment, 19-DOF model of `models/biped.sdf` in a MultibodyPlant.

Joint coordinates and their signs (all in rad, zero = standing straight):

=========================  ===========================================  ===============
coordinate                 positive direction                           axis (child)
=========================  ===========================================  ===============
lumbar_extension           HAT leans backward (trunk extension)         -y
lumbar_lateral_bending     HAT leans to the right                       +x
lumbar_axial_rotation      HAT turns to the left                        +z
{side}_hip_flexion         thigh swings forward                         -y
{side}_hip_adduction       thigh moves toward the midline               +x right, -x left
{side}_hip_rotation        internal (toes turn toward the midline)      +z right, -z left
{side}_knee                flexion (shank swings backward)              +y
{side}_ankle               dorsiflexion (toes rise)                     -y
=========================  ===========================================  ===============

So the left leg's coordinates mirror the right's and one parameter set serves both.
"""

import functools
from importlib import resources
from pathlib import Path

import numpy as np
from pydrake.geometry import Role
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import RevoluteJoint
from pydrake.systems.framework import DiagramBuilder

SEGMENT_NAMES = (
    "pelvis",
    "hat",
    "right_thigh",
    "right_shank",
    "right_foot",
    "left_thigh",
    "left_shank",
    "left_foot",
)
FOOT_NAMES = ("right_foot", "left_foot")
SIDES = ("right", "left")
# The rigid parts of a leg that must not pass through the other leg's: the thighs' ellipsoids
# stand for soft tissue, which people's thighs press together.
HARD_LEG_SEGMENTS = ("shank", "foot")


def _leg_chain(side):
    mirror = 1.0 if side == "right" else -1.0
    return [
        ("pelvis", f"{side}_thigh", [
            (f"{side}_hip_flexion", (0.0, -1.0, 0.0)),
            (f"{side}_hip_adduction", (mirror, 0.0, 0.0)),
            (f"{side}_hip_rotation", (0.0, 0.0, mirror)),
        ]),
        (f"{side}_thigh", f"{side}_shank", [(f"{side}_knee", (0.0, 1.0, 0.0))]),
        (f"{side}_shank", f"{side}_foot", [(f"{side}_ankle", (0.0, -1.0, 0.0))]),
    ]


# (parent segment, child segment, [(joint name, axis in the child frame), ...]) from
# the pelvis outward; a list of several revolute joints is one anatomical joint.
JOINT_CHAINS = [
    ("pelvis", "hat", [
        ("lumbar_extension", (0.0, -1.0, 0.0)),
        ("lumbar_lateral_bending", (1.0, 0.0, 0.0)),
        ("lumbar_axial_rotation", (0.0, 0.0, 1.0)),
    ]),
    *_leg_chain("right"),
    *_leg_chain("left"),
]
JOINT_NAMES = tuple(name for _, _, dofs in JOINT_CHAINS for name, _ in dofs)

# Generic degrees of freedom: a leg DOF names both legs (`hip_flexion` is
# `right_hip_flexion` and `left_hip_flexion`); a lumbar DOF names itself.
LEG_DOFS = ("hip_flexion", "hip_adduction", "hip_rotation", "knee", "ankle")
LUMBAR_DOFS = ("lumbar_extension", "lumbar_lateral_bending", "lumbar_axial_rotation")
GENERIC_DOFS = LUMBAR_DOFS + LEG_DOFS


def generic_dof(joint_name):
    """`right_knee` -> `knee`; `lumbar_extension` -> itself."""
    for side in SIDES:
        if joint_name.startswith(side + "_"):
            return joint_name[len(side) + 1 :]
    return joint_name


def expand_dofs(generic_names):
    """Generic DOF names -> joint names, in the plant's joint order."""
    unknown = [n for n in generic_names if n not in GENERIC_DOFS]
    if unknown:
        raise ValueError(f"unknown joint name {unknown[0]!r}; known: {', '.join(GENERIC_DOFS)}")
    return [j for j in JOINT_NAMES if generic_dof(j) in generic_names]


def model_path() -> Path:
    """`models/biped.sdf` in a checkout, or the copy installed with the package."""
    checkout = Path(__file__).resolve().parent.parent / "models" / "biped.sdf"
    if checkout.is_file():
        return checkout
    return Path(str(resources.files("biped_drake.models") / "biped.sdf"))


def add_biped(plant, sdf_path=None):
    """Adds the body to `plant` (not yet finalized); returns its model instance."""
    parser = Parser(plant)
    (instance,) = parser.AddModels(str(sdf_path or model_path()))
    return instance


def joint_velocity_indices(plant, joint_names):
    return np.array([plant.GetJointByName(n).velocity_start() for n in joint_names], dtype=int)


def joint_position_indices(plant, joint_names):
    return np.array([plant.GetJointByName(n).position_start() for n in joint_names], dtype=int)


def distal_inertia(plant, context, joint_name):
    """J0: moment of inertia (kg·m²) about the joint's axis of every body distal to it,
    at the posture in `context`."""
    joint = plant.GetJointByName(joint_name)
    assert isinstance(joint, RevoluteJoint)
    X_WF = joint.frame_on_parent().CalcPoseInWorld(context)
    axis_W = X_WF.rotation() @ joint.revolute_axis()
    p_WJ = X_WF.translation()
    total = 0.0
    for body_index in plant.GetBodiesKinematicallyAffectedBy([joint.index()]):
        body = plant.get_body(body_index)
        X_WB = body.EvalPoseInWorld(context)
        M_BBo_W = body.CalcSpatialInertiaInBodyFrame(context).ReExpress(X_WB.rotation())
        I_BJ_W = M_BBo_W.Shift(p_WJ - X_WB.translation()).CalcRotationalInertia().CopyToFullMatrix3()
        total += axis_W @ I_BJ_W @ axis_W
    return total


def effective_inertia(plant, context, joint_names):
    """J_eff = 1 / (M⁻¹)_ii (kg·m²): the inertia an explicit joint moment acts against."""
    M_inv = np.linalg.inv(plant.CalcMassMatrix(context))
    idx = joint_velocity_indices(plant, joint_names)
    return 1.0 / M_inv[idx, idx]


def _replay_biped(sdf_path=None):
    """(builder, plant, scene_graph): the biped alone, finalized, to replay positions through."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    add_biped(plant, sdf_path)
    plant.Finalize()
    return builder, plant, scene_graph


@functools.cache
def collision_ellipsoids(sdf_path=None):
    """{segment: (X_BG, semi-axes)}: each segment's collision ellipsoid in its frame."""
    _, plant, scene_graph = _replay_biped(sdf_path)
    inspector = scene_graph.model_inspector()
    out = {}
    for name in SEGMENT_NAMES:
        frame_id = plant.GetBodyFrameIdOrThrow(plant.GetBodyByName(name).index())
        (geometry_id,) = inspector.GetGeometries(frame_id, Role.kProximity)
        shape = inspector.GetShape(geometry_id)
        out[name] = (inspector.GetPoseInFrame(geometry_id), np.array([shape.a(), shape.b(), shape.c()]))
    return out


def foot_ellipsoids(sdf_path=None):
    return {foot: collision_ellipsoids(sdf_path)[foot] for foot in FOOT_NAMES}


def replay_points(q, sdf_path=None, up=(0.0, 0.0, 1.0)):
    """Replays positions q (N x nq, the plant's order) through the SDF's geometry:
    ({segment: (N, 3) the lowest point of its collision ellipsoid along `up`, the ground's
    normal}, {segment: (N, 3) its frame's origin, i.e. its proximal joint}), in world (m)."""
    rotations, origins = segment_poses(q, sdf_path)
    return lowest_points(rotations, origins, sdf_path, up), origins


def segment_poses(q, sdf_path=None):
    """({segment: (N, 3, 3) R_WB}, {segment: (N, 3) p_WB (m)}): each segment's frame in the
    world at each of positions q (N x nq, the plant's order)."""
    _, plant, _ = _replay_biped(sdf_path)
    context = plant.CreateDefaultContext()
    bodies = {name: plant.GetBodyByName(name) for name in SEGMENT_NAMES}
    rotations = {name: np.zeros((len(q), 3, 3)) for name in SEGMENT_NAMES}
    origins = {name: np.zeros((len(q), 3)) for name in SEGMENT_NAMES}
    for i, qi in enumerate(q):
        plant.SetPositions(context, qi)
        for name, body in bodies.items():
            X_WB = body.EvalPoseInWorld(context)
            rotations[name][i] = X_WB.rotation().matrix()
            origins[name][i] = X_WB.translation()
    return rotations, origins


def lowest_points(rotations, origins, sdf_path=None, up=(0.0, 0.0, 1.0)):
    """{segment: (N, 3)}: the lowest point along `up` of each segment's collision ellipsoid,
    its frames' poses `segment_poses`'; all samples at once: X_WG = X_WB X_BG."""
    lowest = {}
    for name, (X_BG, axes) in collision_ellipsoids(sdf_path).items():
        R_WG = rotations[name] @ X_BG.rotation().matrix()
        p_WG = origins[name] + rotations[name] @ X_BG.translation()
        lowest[name] = ellipsoid_lowest_points(R_WG, p_WG, axes, up)
    return lowest


def leg_overlaps(q, sdf_path=None, segments=HARD_LEG_SEGMENTS):
    """(N,): at each of positions q (N x nq), the deepest overlap (m) of a right-leg
    segment's collision ellipsoid with a left-leg one's, among `segments` ("shank", "foot",
    "thigh"), 0 where they do not touch. Unless `contact.legs_collide`, the walk's contact
    ignores the body's own pairs (`contact.py`) and legs that cross pass through each
    other: this says by how much."""
    builder, plant, scene_graph = _replay_biped(sdf_path)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    query_port = scene_graph.get_query_output_port()
    scene_context = scene_graph.GetMyContextFromRoot(context)
    inspector = scene_graph.model_inspector()
    side = {}
    for name in segments:
        for s in SIDES:
            frame_id = plant.GetBodyFrameIdOrThrow(plant.GetBodyByName(f"{s}_{name}").index())
            for geometry_id in inspector.GetGeometries(frame_id, Role.kProximity):
                side[geometry_id] = s
    depths = np.zeros(len(q))
    for i, qi in enumerate(q):
        plant.SetPositions(plant_context, qi)
        for pair in query_port.Eval(scene_context).ComputePointPairPenetration():
            a, b = side.get(pair.id_A), side.get(pair.id_B)
            if a and b and a != b:
                depths[i] = max(depths[i], pair.depth)
    return depths


def foot_headings(rotations, sdf_path=None):
    """{foot: (N,)}: the heading (rad, about world z from +x) of each foot ellipsoid's long
    axis, the way its toes point, its frame's rotations `segment_poses`'."""
    headings = {}
    for foot, (X_BG, _) in foot_ellipsoids(sdf_path).items():
        toes = (rotations[foot] @ X_BG.rotation().matrix())[:, :, 0]
        headings[foot] = np.arctan2(toes[:, 1], toes[:, 0])
    return headings


def ellipsoid_lowest_points(R_WG, p_WG, semi_axes, up=(0.0, 0.0, 1.0)):
    """(N, 3): `ellipsoid_lowest_point` of N poses at once, rotations R_WG (N, 3, 3) and
    origins p_WG (N, 3)."""
    row = np.einsum("i,nij->nj", np.asarray(up, float), R_WG) * semi_axes
    return p_WG - np.einsum("nij,nj->ni", R_WG, row * semi_axes) / np.linalg.norm(row, axis=1, keepdims=True)


def ellipsoid_lowest_point(X_WG: RigidTransform, semi_axes, up=(0.0, 0.0, 1.0)):
    """The lowest point (m, world) of an ellipsoid with pose X_WG and semi-axes, along
    the unit vector `up` (world; a sloped ground's normal, say): the support point along
    -up, p = p_WGo - R diag(a²) Rᵀ u / |diag(a) Rᵀ u|."""
    R = X_WG.rotation().matrix()
    row = (np.asarray(up) @ R) * semi_axes
    return X_WG.translation() - R @ (row * semi_axes) / np.linalg.norm(row)
