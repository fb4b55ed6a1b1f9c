"""The legs' hydroelastic meshes by size: how far inside their ellipsoids, how much yaw a foot holds.

    python scripts/contact_mesh.py [--config FILE] [--resolutions 0.08 0.04 0.02]
                                   [--loads 150 750] [--pitches 0 10 20] [--workers 2] [--out out/contact_mesh]

A compliant hydroelastic ellipsoid is a tetrahedral mesh whose vertices lie on the
ellipsoid, so its faces lie inside it: `foot_inside_mm` and `shank_inside_mm` are how deep
the deepest face's centroid is, for the foot's and the shank's ellipsoids.

The model's right foot (its mass and inertia about the ankle, its collision ellipsoid) alone
on the ground, with the scenario's plant (time step, SAP) and contact properties (the foot
compliant, `contact.hydroelastic_modulus`, `contact.friction`): it slides only vertically and
turns only about the ankle's vertical axis, pitched about the ankle by `--pitches` (deg, +
toe down), loaded by `--loads` (N; 750 is the body's weight) on top of its own 10.7 N. Per
case, in N·m:

- `coulomb`: what Coulomb's law lets the settled contact surface hold about that axis,
  μ·Σ p·A·r over its faces (pressure p, area A, distance r from the axis);
- `holds`: the yaw moment, ramping at 20 N·m/s after the foot has settled, when the foot
  has turned 1°.

Writes table.md and table.csv into `--out` and prints the table.
"""

import argparse
import copy
import functools
import os
import sys
from pathlib import Path

import numpy as np
from pydrake.geometry import (AddCompliantHydroelasticProperties, AddRigidHydroelasticProperties,
                              ConvertVolumeToSurfaceMesh, Ellipsoid, HalfSpace, ProximityProperties, SceneGraphConfig)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import PrismaticJoint, RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from biped_drake import contact, model, tables
from biped_drake.config import ConfigError, load_scenario

SETTLE = 1.0  # s before the moment starts
RAMP = 20.0  # N·m/s
LONGEST = 20.0  # s of ramp
SAMPLE = 0.01  # s
TURNED = np.radians(1.0)


class YawRamp(LeafSystem):
    """The moment on the yaw joint: RAMP·(t − SETTLE) after SETTLE, 0 before."""

    def __init__(self):
        super().__init__()
        self.DeclareVectorOutputPort("moment", 1, self._calc)

    def _calc(self, context, output):
        output.SetAtIndex(0, RAMP * max(0.0, context.get_time() - SETTLE))


@functools.cache
def _foot_inertia():
    """The model's right foot's spatial inertia about its frame's origin, the ankle."""
    plant = MultibodyPlant(0.0)
    model.add_biped(plant)
    plant.Finalize()
    return plant.GetBodyByName("right_foot").default_spatial_inertia()


def coulomb_moment(surface, friction):
    """μ·Σ p·A·r over a hydroelastic contact surface's faces: the moment (N·m) its friction
    can hold about the world's vertical axis through the origin."""
    mesh, pressure = ((surface.tri_mesh_W(), surface.tri_e_MN()) if surface.is_triangle()
                      else (surface.poly_mesh_W(), surface.poly_e_MN()))
    total = 0.0
    for face in range(mesh.num_elements()):
        centroid = mesh.element_centroid(face)
        total += pressure.EvaluateCartesian(face, centroid) * mesh.area(face) * np.hypot(*centroid[:2])
    return friction * total


def inside_depth(axes, resolution, modulus):
    """How deep (m) inside the ellipsoid of semi-axes `axes` the deepest face centroid of
    its compliant hydroelastic mesh lies, along the ray from the ellipsoid's centre."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.005), builder)
    body = plant.AddRigidBody("ellipsoid", SpatialInertia.SolidEllipsoidWithMass(1.0, *axes))
    props = ProximityProperties()
    AddCompliantHydroelasticProperties(resolution, modulus, props)
    geometry = plant.RegisterCollisionGeometry(body, RigidTransform(), Ellipsoid(*axes), "ellipsoid", props)
    plant.Finalize()
    surface = ConvertVolumeToSurfaceMesh(scene_graph.model_inspector().maybe_get_hydroelastic_mesh(geometry))
    centroids = np.array([surface.element_centroid(face) for face in range(surface.num_elements())])
    radii = np.linalg.norm(centroids, axis=1)
    return float(np.max(radii / np.linalg.norm(centroids / axes, axis=1) - radii))


def yaw_grip(scenario, resolution, pitch_deg, load):
    """(coulomb, holds) in N·m (see the module's docstring); holds is NaN if the foot never
    turned 1° in LONGEST s of ramp."""
    X_BG, axes = model.foot_ellipsoids()["right_foot"]
    builder = DiagramBuilder()
    # As the walk's plant (diagram.make_plant): no default hint, which would enrol the half
    # space in deformable contact.
    scene_graph_config = SceneGraphConfig()
    scene_graph_config.default_proximity_properties.resolution_hint = None
    plant_config = copy.copy(scenario.plant)
    plant_config.contact_model = "hydroelastic_with_fallback"
    plant, _ = AddMultibodyPlant(plant_config, scene_graph_config, builder)
    # The load rides on a slider above the foot, so the foot keeps its own inertia.
    slider = plant.AddRigidBody("slider", SpatialInertia(load / 9.81, np.zeros(3), UnitInertia.SolidSphere(0.01)))
    foot = plant.AddRigidBody("foot", _foot_inertia())
    plant.AddJoint(PrismaticJoint("sink", plant.world_frame(), slider.body_frame(), [0.0, 0.0, 1.0]))
    yaw = plant.AddJoint(RevoluteJoint("yaw", slider.body_frame(), foot.body_frame(), [0.0, 0.0, 1.0]))
    plant.AddJointActuator("twist", yaw)
    foot_props = contact.material(scenario.contact)
    AddCompliantHydroelasticProperties(resolution, scenario.contact.hydroelastic_modulus, foot_props)
    X_FG = RigidTransform(RotationMatrix.MakeYRotation(np.radians(pitch_deg))) @ X_BG
    plant.RegisterCollisionGeometry(foot, X_FG, Ellipsoid(*axes), "foot", foot_props)
    ground_props = contact.material(scenario.contact)
    AddRigidHydroelasticProperties(ground_props)
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(), "ground", ground_props)
    plant.Finalize()
    ramp = builder.AddSystem(YawRamp())
    builder.Connect(ramp.get_output_port(), plant.get_actuation_input_port())
    simulator = Simulator(builder.Build())
    context = plant.GetMyContextFromRoot(simulator.get_mutable_context())
    # The ankle's height where the ellipsoid's lowest point (its support along -z) is 1 mm
    # into the ground.
    touching = np.linalg.norm(axes * X_FG.rotation().matrix()[2, :]) - X_FG.translation()[2]
    plant.GetJointByName("sink").set_translation(context, touching - 0.001)
    simulator.AdvanceTo(SETTLE)
    surface = plant.get_contact_results_output_port().Eval(context).hydroelastic_contact_info(0).contact_surface()
    coulomb = coulomb_moment(surface, scenario.contact.friction)
    for k in range(1, round(LONGEST / SAMPLE) + 1):
        simulator.AdvanceTo(SETTLE + k * SAMPLE)
        if abs(yaw.get_angle(context)) > TURNED:
            return coulomb, RAMP * k * SAMPLE
    return coulomb, float("nan")


def measure(job):
    """Worker: (scenario, mesh size, pitch, loads) -> the table's row."""
    scenario, resolution, pitch, loads = job
    ellipsoids = model.collision_ellipsoids()
    row = {"mesh_m": resolution, "pitch_deg": pitch}
    for part in ("foot", "shank"):
        row[f"{part}_inside_mm"] = 1000 * inside_depth(ellipsoids[f"right_{part}"][1], resolution,
                                                       scenario.contact.hydroelastic_modulus)
    for load in loads:
        row[f"coulomb_N_m_at_{load:g}_N"], row[f"holds_N_m_at_{load:g}_N"] = yaw_grip(scenario, resolution, pitch, load)
    return {"row": row}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, help="a scenario YAML: its plant and contact")
    parser.add_argument("--resolutions", type=float, nargs="+", default=[0.08, 0.04, 0.02], help="mesh sizes, m")
    parser.add_argument("--loads", type=float, nargs="+", default=[150.0, 750.0], help="N")
    parser.add_argument("--pitches", type=float, nargs="+", default=[0.0, 10.0, 20.0], help="deg, + toe down")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", type=Path, default=Path("out/foot_torsion"))
    args = parser.parse_args()

    def jobs():
        for name in ("resolutions", "loads"):
            bad = [value for value in getattr(args, name) if not value > 0]
            if bad:
                raise ConfigError(f"--{name} must be positive, got {bad[0]:g}")
        bad = [pitch for pitch in args.pitches if not abs(pitch) < 60]
        if bad:
            raise ConfigError(f"--pitches must be within ±60°, got {bad[0]:g}")
        scenario = load_scenario(args.config)
        return [(scenario, resolution, pitch, args.loads)
                for resolution in args.resolutions for pitch in args.pitches]

    return tables.main(jobs, measure, args, "foot_torsion.py")


if __name__ == "__main__":
    sys.exit(main())
