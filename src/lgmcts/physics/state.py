"""Read the simulated world back: object poses, tilt, contacts and support relations.

Support inference (what rests on what) uses contacts and heights: object ``a`` rests on
``b`` when they touch at a point within ``SUPPORT_Z_TOL_M`` of ``a``'s bottom face and
``b``'s top face is within the same tolerance of ``a``'s bottom; the table supports ``a``
when ``a``'s bottom is at the table top and they touch. An object with no support (fallen
to the floor, leaning, carried) is reported as *unsupported*.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Point

from lgmcts.physics.model import ARM, FLOOR, GRIPPER, TABLE
from lgmcts.physics.sim import Simulation
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D, wrap_angle

SUPPORT_Z_TOL_M = 0.004  # contact height vs bottom face, and bottom vs support top


@dataclass(frozen=True)
class ObjectState:
    """Pose of one object in the world frame.

    Attributes:
        pose: planar pose (m, rad): body origin projected on the table, yaw of the object x axis.
        z: height of the body origin (m); upright objects have ``z = bottom + height / 2``.
        tilt_rad: angle between the object's up axis and world +z.
        bottom_z, top_z: lowest and highest points of the object (m), from its bounding cylinder.
    """

    pose: Pose2D
    z: float
    tilt_rad: float
    bottom_z: float
    top_z: float


@dataclass(frozen=True)
class Contact:
    """One contact between owners ``a`` and ``b`` (object ids or TABLE/FLOOR/GRIPPER codes).

    ``depth_m`` is the penetration depth (positive when the geoms overlap); ``z`` the contact height.
    """

    a: int
    b: int
    depth_m: float
    z: float
    normal_z: float


def object_state(sim: Simulation, obj_id: int) -> ObjectState:
    """The current :class:`ObjectState` of ``obj_id``."""
    pos = sim.body_pos(obj_id)
    rot = sim.body_rot(obj_id)
    up = rot[:, 2]
    tilt = math.acos(max(-1.0, min(1.0, float(up[2]))))
    yaw = math.atan2(float(rot[1, 0]), float(rot[0, 0]))
    obj = sim.sm.scene.obj(obj_id)
    half_h, r = obj.height / 2, obj.radius
    reach = half_h * abs(math.cos(tilt)) + r * math.sin(tilt)
    return ObjectState(Pose2D(float(pos[0]), float(pos[1]), wrap_angle(yaw)), float(pos[2]), tilt,
                       float(pos[2]) - reach, float(pos[2]) + reach)


def all_states(sim: Simulation) -> dict[int, ObjectState]:
    return {i: object_state(sim, i) for i in sim.sm.ids}


def contacts(sim: Simulation) -> list[Contact]:
    """Current contacts between distinct owners (object/object, object/table, ...)."""
    d = sim.data
    n = int(d.ncon)
    if n == 0:
        return []
    owner = sim.sm.geom_owner
    geoms = np.asarray(d.contact.geom[:n])
    dist = np.asarray(d.contact.dist[:n])
    pos = np.asarray(d.contact.pos[:n])
    frame = np.asarray(d.contact.frame[:n])
    out = []
    for k in range(n):
        a, b = int(owner[geoms[k, 0]]), int(owner[geoms[k, 1]])
        if a == b:
            continue
        out.append(Contact(a, b, float(-dist[k]), float(pos[k, 2]), float(frame[k, 2])))
    return out


def deepest_penetration(sim: Simulation, *, among=None) -> tuple[float, int, int]:
    """``(depth_m, a, b)`` of the deepest overlap between two owners (gripper and arm excluded).

    Args:
        among: if given, only contacts involving one of these object ids count.

    Returns ``(0.0, -1, -1)`` when nothing overlaps.
    """
    best = (0.0, -1, -1)
    for c in contacts(sim):
        if GRIPPER in (c.a, c.b) or ARM in (c.a, c.b):
            continue
        if among is not None and c.a not in among and c.b not in among:
            continue
        if c.depth_m > best[0]:
            best = (c.depth_m, c.a, c.b)
    return best


@dataclass(frozen=True)
class SupportMap:
    """Inferred support relations.

    Attributes:
        on: object id -> id of the object it rests on, or None for the table.
        unsupported: ids resting on neither the table nor an object (fallen, leaning, carried).
    """

    on: dict
    unsupported: tuple[int, ...]

    def children(self, obj_id: int) -> tuple[int, ...]:
        """Ids resting directly on ``obj_id``."""
        return tuple(sorted(i for i, s in self.on.items() if s == obj_id))


def infer_supports(sim: Simulation, states: dict[int, ObjectState] | None = None) -> SupportMap:
    """Infer what every object rests on from the current contacts and heights."""
    states = states if states is not None else all_states(sim)
    touching: dict[int, dict[int, int]] = {i: {} for i in sim.sm.ids}
    for c in contacts(sim):
        for top, below in ((c.a, c.b), (c.b, c.a)):
            if top < 0 or below in (GRIPPER, FLOOR, ARM):
                continue
            if abs(c.z - states[top].bottom_z) <= SUPPORT_Z_TOL_M:
                touching[top][below] = touching[top].get(below, 0) + 1
    on: dict[int, int | None] = {}
    unsupported = []
    for i in sim.sm.ids:
        st = states[i]
        cands = []
        for below, count in touching[i].items():
            if below == TABLE:
                if abs(st.bottom_z) <= SUPPORT_Z_TOL_M:
                    cands.append((2, count, TABLE))
            elif abs(states[below].top_z - st.bottom_z) <= SUPPORT_Z_TOL_M:
                fp = sim.sm.scene.obj(below).shape.footprint
                local = _to_object_frame(states[below].pose, st.pose.x, st.pose.y)
                cands.append((1 if fp.buffer(1e-6).contains(Point(local)) else 0, count, below))
        if not cands:
            unsupported.append(i)
            continue
        best = max(cands)[2]
        on[i] = None if best == TABLE else best
    return SupportMap(on, tuple(unsupported))


def _to_object_frame(pose: Pose2D, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    dx, dy = x - pose.x, y - pose.y
    return (c * dx + s * dy, -s * dx + c * dy)


def read_scene(sim: Simulation, states: dict[int, ObjectState] | None = None,
               supports: SupportMap | None = None) -> Scene:
    """The simulated arrangement as a :class:`Scene` (unsupported objects count as on the table)."""
    states = states if states is not None else all_states(sim)
    supports = supports if supports is not None else infer_supports(sim, states)
    scene = sim.sm.scene
    objs = [o.moved(states[o.id].pose, supports.on.get(o.id)) for o in scene.objects]
    return scene.with_objects(objs)


def owner_name(scene: Scene, owner: int) -> str:
    """Human label of a contact owner: an object's description, "the table", "the floor", ..."""
    if owner >= 0 and scene.has(owner):
        return scene.obj(owner).describe()
    return {TABLE: "the table", FLOOR: "the floor", GRIPPER: "the gripper", ARM: "the arm"}.get(owner, f"object {owner}")
