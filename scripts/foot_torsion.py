"""How much yaw a foot holds on the ground: its hydroelastic mesh's grip, by mesh size.

    python scripts/foot_torsion.py [--config FILE] [--resolutions 0.08 0.04 0.02]
                                   [--loads 150 750] [--pitches 0 10 20] [--workers 2] [--out out/foot_torsion]

The foot's collision ellipsoid, with the scenario's contact properties (compliant segments,
`contact.hydroelastic_modulus`, `contact.friction`), alone on the ground: it slides only
vertically and turns only about the vertical axis through the ankle (5 cm behind the
ellipsoid's centre, as in the model), pitched about the ankle by `--pitches` (deg, + toe
down), loaded by `--loads` (N; 750 is the body's weight). A yaw moment about that axis
ramps at 20 N·m/s from 1 s; the table gives the moment (N·m) when the foot's yaw rate
passes 0.5 rad/s: what the stance foot can hold before it spins. Writes table.md and
table.csv into `--out` and prints the table.
"""

import argparse
import os
import sys
from pathlib import Path

import numpy as np
from pydrake.geometry import (AddCompliantHydroelasticProperties, AddRigidHydroelasticProperties, Ellipsoid, HalfSpace,
                              SceneGraphConfig)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import PrismaticJoint, RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from biped_drake import contact, model, tables
from biped_drake.config import ConfigError, load_scenario

RAMP = 20.0  # N·m/s
SPINNING = 0.5  # rad/s


class YawRamp(LeafSystem):
    """The moment on the yaw joint: RAMP·(t − 1 s) from 1 s, 0 before (the foot settles)."""

    def __init__(self):
        super().__init__()
        self.DeclareVectorOutputPort("moment", 1, self._calc)

    def _calc(self, context, output):
        output.SetAtIndex(0, RAMP * max(0.0, context.get_time() - 1.0))


def yaw_capacity(contact_config, resolution, pitch_deg, load):
    """The yaw moment (N·m) at which the foot starts to spin; NaN if it holds 20 s of ramp."""
    X_BG, axes = model.foot_ellipsoids()["right_foot"]
    builder = DiagramBuilder()
    scene_graph_config = SceneGraphConfig()
    scene_graph_config.default_proximity_properties.resolution_hint = None
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.005, discrete_contact_approximation="sap",
                                                      contact_model="hydroelastic_with_fallback"),
                                 scene_graph_config, builder)
    # The load rides on a massive slider; the foot itself is nearly massless.
    slider = plant.AddRigidBody("slider", SpatialInertia(load / 9.81, np.zeros(3), UnitInertia.SolidSphere(0.01)))
    foot = plant.AddRigidBody("foot", SpatialInertia(0.01, np.zeros(3), UnitInertia.SolidEllipsoid(*axes)))
    plant.AddJoint(PrismaticJoint("sink", plant.world_frame(), slider.body_frame(), [0.0, 0.0, 1.0]))
    yaw = plant.AddJoint(RevoluteJoint("yaw", slider.body_frame(), foot.body_frame(), [0.0, 0.0, 1.0]))
    plant.AddJointActuator("twist", yaw)
    foot_props = contact.material(contact_config)
    AddCompliantHydroelasticProperties(resolution, contact_config.hydroelastic_modulus, foot_props)
    # The foot's frame is the ankle's; the ellipsoid sits where the model has it (5 cm
    # forward of the ankle), pitched about the ankle's axis.
    X_FG = RigidTransform(RotationMatrix.MakeYRotation(np.radians(pitch_deg))) @ X_BG
    plant.RegisterCollisionGeometry(foot, X_FG, Ellipsoid(*axes), "foot", foot_props)
    ground_props = contact.material(contact_config)
    AddRigidHydroelasticProperties(ground_props)
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(), "ground", ground_props)
    plant.Finalize()
    ramp = builder.AddSystem(YawRamp())
    builder.Connect(ramp.get_output_port(), plant.get_actuation_input_port())
    simulator = Simulator(builder.Build())
    context = plant.GetMyContextFromRoot(simulator.get_mutable_context())
    # Start 1 mm into the ground at the ellipsoid's lowest point (its support along -z).
    lowest = np.linalg.norm(axes * X_FG.rotation().matrix()[2, :]) - X_FG.translation()[2]
    plant.GetJointByName("sink").set_translation(context, lowest - 0.001)
    t = 1.0
    simulator.AdvanceTo(t)
    while t < 21.0:
        t += 0.01
        simulator.AdvanceTo(t)
        if abs(yaw.get_angular_rate(context)) > SPINNING:
            return RAMP * (t - 1.0)
    return float("nan")


def measure(job):
    """Worker: (contact config, mesh size, pitch, loads) -> the table's row."""
    contact_config, resolution, pitch, loads = job
    row = {"mesh_m": resolution, "pitch_deg": pitch}
    for load in loads:
        row[f"holds_N_m_at_{load:g}_N"] = yaw_capacity(contact_config, resolution, pitch, load)
    return {"row": row}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, help="a scenario YAML: its contact properties")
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
        contact_config = load_scenario(args.config).contact
        return [(contact_config, resolution, pitch, args.loads)
                for resolution in args.resolutions for pitch in args.pitches]

    return tables.main(jobs, measure, args, "foot_torsion.py")


if __name__ == "__main__":
    sys.exit(main())
