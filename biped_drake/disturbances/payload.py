"""The payload: a point mass carried by a body (a backpack on the HAT, say).

`Payload` is the scenario's `!Payload` item and its checks; `Payload.add_to_plant`, before
`Finalize`, welds each payload to its segment as a body of its own.
"""

import dataclasses
from typing import List

import numpy as np
from pydrake.geometry import Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.tree import SpatialInertia, UnitInertia

from biped_drake import model
from biped_drake.errors import require

PAYLOAD_DENSITY = 1000.0  # kg/m³, of the sphere that shows a payload in the replay (water)
MAX_OFFSET = 2.0  # m: a payload is carried, within a body height of its segment


@dataclasses.dataclass
class Payload:
    """A point mass carried by a body (a backpack on the HAT, say)."""

    body: str = "hat"  # segment name
    mass: float = 0.0  # kg
    offset: List[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, body frame

    def check(self, where):
        """Raises ConfigError naming the first field of this payload (at `where`) out of bounds."""
        require(self.body in model.SEGMENT_NAMES,
                f"{where}.body: unknown body {self.body!r}; known: {', '.join(model.SEGMENT_NAMES)}")
        require(self.mass > 0, f"{where}.mass must be > 0 kg, got {self.mass}")
        require(len(self.offset) == 3, f"{where}.offset needs 3 coordinates (m), got {len(self.offset)}")
        distance = float(np.linalg.norm(self.offset))
        require(distance <= MAX_OFFSET, f"{where}.offset must lie within {MAX_OFFSET:g} m of the segment's origin "
                                        f"(a load the body carries), got {distance:g} m")

    @staticmethod
    def add_to_plant(plant, instance, payloads):
        """Adds each of `payloads` to `plant` (not yet finalized, registered with a
        SceneGraph): a body of the payload's mass (kg) concentrated at its origin, welded
        to the named segment at `offset` (m, segment frame). Returns the new bodies.

        A welded body rather than a changed segment inertia: the segments keep the SDF's
        (Winter's) inertias, which the segment table, the actuators' J0 and the tests read;
        a weld adds no degree of freedom, so q, v and the log keep their shapes. The plant's
        totals (CalcTotalMass, the centre of mass the HAT controller reads) include it.
        """
        bodies = []
        for payload in payloads:
            segment = plant.GetBodyByName(payload.body, instance)
            body = plant.AddRigidBody(
                f"{payload.body}_payload_{len(bodies)}", instance,
                SpatialInertia(payload.mass, np.zeros(3), UnitInertia(0.0, 0.0, 0.0)),
            )
            plant.WeldFrames(segment.body_frame(), body.body_frame(), RigidTransform(payload.offset))
            radius = (3.0 * payload.mass / (4.0 * np.pi * PAYLOAD_DENSITY)) ** (1.0 / 3.0)
            plant.RegisterVisualGeometry(body, RigidTransform(), Sphere(radius), body.name(),
                                         np.array([0.85, 0.45, 0.1, 1.0]))
            bodies.append(body)
        return bodies
