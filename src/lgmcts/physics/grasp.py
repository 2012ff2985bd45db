"""Where a suction cup grasps an object, and what lies above a point (the way in from above).

Both executors use these: the gripper to aim its cup, fast mode to check kinematically
what the gripper would meet physically (an object under another object's overhang cannot
be reached, nor can a target under an overhang).
"""

from __future__ import annotations

from functools import lru_cache

import mujoco
import numpy as np
import shapely
import shapely.ops

from lgmcts.physics.model import OBJECT_GEOM_GROUP, SOLID_GEOM_GROUP
from lgmcts.physics.sim import Simulation
from lgmcts.scene.shapes import Shape

GRASP_MARGIN_M = 0.008  # the object origin is the grasp point when it is this far inside the outline
_OBJECTS_ONLY = np.array([1 if g in (OBJECT_GEOM_GROUP, SOLID_GEOM_GROUP) else 0 for g in range(6)], dtype=np.uint8)


@lru_cache(maxsize=256)
def suction_point(shape: Shape) -> tuple[float, float]:
    """Grasp point on the top face, in the object frame (m).

    The object origin when it lies ``GRASP_MARGIN_M / 2`` inside the footprint, otherwise the
    footprint's pole of inaccessibility (so an L or a V is grasped on material).
    """
    fp = shape.footprint
    origin = shapely.Point(0.0, 0.0)
    if fp.contains(origin) and fp.exterior.distance(origin) > 0.5 * GRASP_MARGIN_M:
        return (0.0, 0.0)
    p = shapely.ops.polylabel(fp, tolerance=1e-4)
    return (float(p.x), float(p.y))


def object_above(sim: Simulation, obj_id: int, x: float, y: float, z: float) -> int | None:
    """Id of the first object straight above ``(x, y, z)`` (world frame, m), ignoring ``obj_id``.

    Casts a vertical ray against object geoms only (not the table, floor or gripper).
    """
    geomid = np.full(1, -1, dtype=np.int32)
    dist = mujoco.mj_ray(sim.model, sim.data, np.array([x, y, z], dtype=float), np.array([0.0, 0.0, 1.0]),
                         _OBJECTS_ONLY, 1, sim.sm.body[obj_id], geomid)
    if dist < 0 or geomid[0] < 0:
        return None
    owner = int(sim.sm.geom_owner[geomid[0]])
    return owner if owner >= 0 else None
