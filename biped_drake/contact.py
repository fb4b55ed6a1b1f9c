"""Foot-floor contact (Skelly & Chizeck 2001: "a spring and damper activated by the
penetration of the foot into the floor"), as Drake compliant contact.

With `point` contact each segment's ellipsoid meets the ground at one point with a
Hunt-Crossley spring-damper; with `hydroelastic` the ellipsoids (or the ground) are
compliant volumes. Only the feet should touch the ground while walking; every segment
has collision geometry so that a fall is physical. Collisions among the body's own
segments are filtered out, but for the legs' shanks and feet with each other's when
`contact.legs_collide` says so; the feet's forces count the ground's contact only.

The ground is a half space through the origin, sloped as the scenario's `ground` says
(`ground_pose`); its friction, if given, replaces `contact.friction`.
"""

import dataclasses

import numpy as np
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddCompliantHydroelasticPropertiesForHalfSpace,
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    Box,
    CollisionFilterDeclaration,
    GeometrySet,
    HalfSpace,
    ProximityProperties,
    Role,
    RoleAssign,
)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import CoulombFriction
from pydrake.systems.framework import LeafSystem

from biped_drake import model
from biped_drake.config import Ground


def ground_pose(ground: Ground) -> RigidTransform:
    """X_WG of the ground half space G (its surface is G's z = 0, its normal G's +z). It
    passes through the world origin, where the body starts. G is turned by -pitch about
    world y, then by -roll about its own x axis (RollPitchYaw(-roll, -pitch, 0)): the
    surface rises along +x at pitch_deg, and toward -y across the slope at roll_deg."""
    return RigidTransform(RollPitchYaw(np.radians([-ground.roll_deg, -ground.pitch_deg, 0.0])).ToRotationMatrix())


def ground_axes(ground: Ground) -> np.ndarray:
    """R_WG of `ground`: its columns are the slope's forward direction, its cross
    direction and the ground normal, in world."""
    return ground_pose(ground).rotation().matrix()


def material(config):
    """Proximity properties with `config`'s (a config.Contact) friction, point stiffness and
    dissipation; a hydroelastic role is added by the caller."""
    props = ProximityProperties()
    # Identical properties on both sides of a contact combine to themselves in Drake's
    # rules (series springs of 2k give k), hence the factor 2 on the stiffness.
    AddContactMaterial(
        dissipation=config.hunt_crossley_dissipation,
        point_stiffness=2.0 * config.point_stiffness,
        friction=CoulombFriction(config.friction, config.friction),
        properties=props,
    )
    return props


def add_ground_and_contact(plant, scene_graph, instance, config, contact_model, ground=None):
    """Registers the ground plane (z = 0, or tilted as `ground`, a config.Ground, says),
    sets every segment's contact properties and filters self-collisions. Call before
    `plant.Finalize()`."""
    ground = ground or Ground()
    if ground.friction is not None:
        # On both sides of every contact: Drake combines two coefficients as 2ab/(a + b).
        config = dataclasses.replace(config, friction=ground.friction)
    X_WG = ground_pose(ground)
    hydro = contact_model != "point"
    compliant_segments = config.hydroelastic_compliant_side == "segments"
    ground_props = material(config)
    if hydro and not compliant_segments:
        AddCompliantHydroelasticPropertiesForHalfSpace(
            config.hydroelastic_slab_thickness, config.hydroelastic_modulus, ground_props
        )
    elif hydro:
        AddRigidHydroelasticProperties(ground_props)
    plant.RegisterCollisionGeometry(plant.world_body(), X_WG, HalfSpace(), "ground", ground_props)
    # Meshcat cannot draw a half space: a long thin box (a 600 s walk's length) shows it.
    plant.RegisterVisualGeometry(
        plant.world_body(), X_WG @ RigidTransform([490.0, 0.0, -0.01]), Box(1000.0, 4.0, 0.02), "ground_visual",
        np.array([0.6, 0.6, 0.55, 1.0]),
    )

    inspector = scene_graph.model_inspector()
    body_geometries = []
    for name in model.SEGMENT_NAMES:
        frame_id = plant.GetBodyFrameIdOrThrow(plant.GetBodyByName(name, instance).index())
        for geometry_id in inspector.GetGeometries(frame_id, Role.kProximity):
            props = material(config)
            if hydro and compliant_segments:
                AddCompliantHydroelasticProperties(
                    config.hydroelastic_resolution_hint, config.hydroelastic_modulus, props
                )
            elif hydro:
                AddRigidHydroelasticProperties(config.hydroelastic_resolution_hint, props)
            scene_graph.AssignRole(plant.get_source_id(), geometry_id, props, RoleAssign.kReplace)
            body_geometries.append(geometry_id)
    filters = CollisionFilterDeclaration().ExcludeWithin(GeometrySet(body_geometries))
    if config.legs_collide:
        legs = [[geometry_id for part in model.HARD_LEG_SEGMENTS for geometry_id in
                 plant.GetCollisionGeometriesForBody(plant.GetBodyByName(f"{side}_{part}", instance))]
                for side in model.SIDES]
        filters.AllowBetween(GeometrySet(legs[0]), GeometrySet(legs[1]))
    scene_graph.collision_filter_manager().Apply(filters)


def foot_forces(contact_results, foot_bodies, foot_geometries, ground_body, ground_geometries):
    """Total contact force (N, world) the ground puts on each foot: a (len(feet), 3) array;
    a foot's contact with the other leg (`contact.legs_collide`) is not counted.

    foot_bodies: each foot's BodyIndex; foot_geometries: each foot's set of GeometryId;
    ground_body: the ground's BodyIndex (the world's); ground_geometries: its set of GeometryId.
    """
    forces = np.zeros((len(foot_bodies), 3))
    for i in range(contact_results.num_point_pair_contacts()):
        info = contact_results.point_pair_contact_info(i)
        if ground_body not in (info.bodyA_index(), info.bodyB_index()):
            continue
        f_B = info.contact_force()  # on body B; body A feels -f_B
        for k, foot in enumerate(foot_bodies):
            if info.bodyB_index() == foot:
                forces[k] += f_B
            elif info.bodyA_index() == foot:
                forces[k] -= f_B
    for i in range(contact_results.num_hydroelastic_contacts()):
        info = contact_results.hydroelastic_contact_info(i)
        surface = info.contact_surface()
        if surface.id_M() not in ground_geometries and surface.id_N() not in ground_geometries:
            continue
        f_A = info.F_Ac_W().translational()  # on the body of geometry M; N feels -f_A
        for k, geometries in enumerate(foot_geometries):
            if surface.id_M() in geometries:
                forces[k] += f_A
            elif surface.id_N() in geometries:
                forces[k] -= f_A
    return forces


class FootContactForces(LeafSystem):
    """Contact results -> the total contact force on each foot.

    .. pydrake_system::

        name: FootContactForces
        input_ports:
        - contact_results
        output_ports:
        - foot_forces

    ``foot_forces``: 6 numbers, the right foot's force xyz then the left's (N, world).
    """

    def __init__(self, plant):
        super().__init__()
        feet = [plant.GetBodyByName(name) for name in model.FOOT_NAMES]
        self._feet = [foot.index() for foot in feet]
        self._foot_geometries = [set(plant.GetCollisionGeometriesForBody(foot)) for foot in feet]
        self._ground_body = plant.world_body().index()
        self._ground_geometries = set(plant.GetCollisionGeometriesForBody(plant.world_body()))
        self._results_port = self.DeclareAbstractInputPort(
            "contact_results", plant.get_contact_results_output_port().Allocate()
        )
        self.DeclareVectorOutputPort(
            "foot_forces", 3 * len(self._feet), self._calc, prerequisites_of_calc={self._results_port.ticket()}
        )

    def _calc(self, context, output):
        output.SetFromVector(foot_forces(self._results_port.Eval(context), self._feet, self._foot_geometries,
                                         self._ground_body, self._ground_geometries).ravel())
