"""Reachability of top-down suction picks and places, as a grid mask and as an exact check.

A pick or place of an object at ``(x, y, yaw)`` is *reachable* by an arm at a base pose when

1. the tcp pose pointing straight down at the object's top face (world z = the bottom of the
   object + its height), with the tool turned to the object's yaw, and every tcp pose on the
   vertical above it up to the travel height (``approach_m`` higher, or higher still where
   the held object must clear a taller object: :func:`travel_clearance_height`), have an IK
   solution within the joint limits
   on the arm's working branch (the shoulder / elbow / wrist branch of its home
   configuration, so the arm never flips branch between waypoints), with joint steps of at
   most ``MAX_JOINT_STEP_RAD`` between successive heights; and
2. at each of those heights no arm capsule or tool geom touches the table or any object
   other than the one being moved (MuJoCo's collision test on the capsule model of
   :mod:`lgmcts.robot.model`, objects at their poses in the planning state).

:meth:`ArmReach.mask` is the planner's f_reach: condition 1 and "no link capsule that may be
over the table comes below its top" (:meth:`ArmReach.table_clear`) for every grid cell, precomputed once per tcp height. For the UR family with a round suction
tool it does not depend on the yaw (the yaw only turns wrist 3, whose +-360 deg range always
fits) nor on the direction from the base, so it is a radial table (``RADIAL_STEP_M``) looked
up per cell; a cell counts as reachable only when every point of it is. Objects are the
exact check's business (:meth:`ArmReach.check`), because they move during planning.

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> from lgmcts.robot.ur5e import UR5E
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.04, 0.04, 0.04)), Pose2D(0.5, 0.0)),))
>>> reach = ArmReach(UR5E)
>>> reach.check(s, 0, Pose2D(0.5, 0.1, 0.3), None) is None
True
>>> "out of reach" in reach.check(s, 0, Pose2D(1.2, 0.0, 0.0), None)
True
"""

from __future__ import annotations

import math
from functools import lru_cache

import mujoco
import numpy as np
import shapely

from lgmcts.robot.base import DEFAULT_BASE, BasePose, Robot
from lgmcts.robot.kinematics import fk, fk_frames, nearest_within_limits, tool_transform, top_down_tcp
from lgmcts.robot.model import add_robot, ArmIndex
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Box, Cylinder, Prism

APPROACH_M = 0.10  # the vertical way in and out above a pick or place (m)
VERTICAL_SAMPLES = 6  # tcp heights checked from the grasp up to the approach height
MAX_JOINT_STEP_RAD = 0.5  # larger joint steps between neighbouring heights mean a branch flip
TABLE_CLEARANCE_M = 0.005  # arm capsules stay this far above the table top (m)
SEGMENT_SAMPLES = 5  # points per link capsule checked against the table
RADIAL_STEP_M = 0.001  # resolution of the radial reach table (m)
RADIAL_MAX_M = 1.2  # radial tables cover 0..this from the base axis (m) unless the table ends nearer
RADIAL_PAD_M = 0.02  # tables for a scene reach this far beyond its farthest table corner (m)
VERTICAL_STEP_M = 0.02  # tcp heights checked on a vertical are at most this far apart (m)
RISE_STEP_M = 0.01  # verticals are checked up to a multiple of this above the tcp (m)
TRAVEL_CLEARANCE_M = 0.05  # a held object clears every other object by this when carried (m);
# >= the gripper's HOVER_M + CARRY_CLEARANCE_M (physics.gripper), so the executors travel within it
EXACT_BAND_M = 0.003  # poses this close to a change of the radial table's verdict are solved by IK (m)
LOW_MARGIN_M = 0.002  # slack on the tabulated lowest link height between samples (m)
CONTACT_TOL_M = 1e-4  # arm-object contacts deeper than this count as collisions (m)
TABLE_OWNER = -1


def branch_of(robot: Robot, q) -> int:
    """Index (0..7) of the IK branch of configuration ``q`` (see :func:`lgmcts.robot.kinematics.ur_ik`)."""
    return _branch_of(robot, tuple(float(v) for v in q))


@lru_cache(maxsize=64)
def _branch_of(robot: Robot, q: tuple) -> int:
    sols = robot.ik(robot, fk(robot, np.asarray(q, dtype=float))[None])[0]
    diff = np.abs(((sols - np.asarray(q)) + math.pi) % (2 * math.pi) - math.pi).max(axis=1)
    return int(np.nanargmin(diff))


class ArmReach:
    """Reachability of an arm at a base pose (the planner's ``reach`` hook).

    Args:
        robot: the arm.
        base: its base pose in the world frame.
        approach_m: length of the vertical approach and retreat checked above each pose (m).
    """

    def __init__(self, robot: Robot, base: BasePose = DEFAULT_BASE, *, approach_m: float = APPROACH_M):
        self.robot, self.base, self.approach_m = robot, base, approach_m
        self.branch = branch_of(robot, np.asarray(robot.home_rad))
        self._base_from_world = base.base_from_world()
        self._flange_from_tcp = np.linalg.inv(tool_transform(robot))
        self._collider = None
        self._tables: dict = {}  # (z, table distance) -> radial table, in front of the process cache

    # -- kinematics on the working branch -------------------------------------------------

    def tcp_in_base(self, x: float, y: float, z: float, yaw_rad: float) -> np.ndarray:
        """Top-down tcp pose (4, 4) in the base frame for a world point and world yaw."""
        return self._base_from_world @ top_down_tcp(x, y, z, yaw_rad)

    def joints(self, tcp_base: np.ndarray, near: np.ndarray | None = None) -> np.ndarray:
        """Working-branch IK for tcp poses ``(N, 4, 4)`` (base frame): ``(N, 6)``, NaN rows where
        unreachable; each angle shifted by 2 pi multiples nearest to ``near`` within the limits."""
        near = np.asarray(self.robot.home_rad if near is None else near, dtype=float)
        flange = np.asarray(tcp_base, dtype=float).reshape(-1, 4, 4) @ self._flange_from_tcp
        q = self.robot.ik(self.robot, flange, self.branch)[:, self.branch]
        return nearest_within_limits(self.robot, q, near)

    def vertical(self, x: float, y: float, z: float, yaw_rad: float, near=None, *,
                 table_dist_m: float = 0.0, rise_m: float | None = None) -> tuple[np.ndarray | None, str]:
        """Joint configurations ``(n, 6)`` from the tcp at world height ``z`` up to ``z + rise_m``
        (default ``approach_m``); ``(None, reason)`` when some height is out of reach or the
        branch flips."""
        rise = self.approach_m if rise_m is None else rise_m
        zs = np.linspace(z, z + rise, _n_heights(rise))
        tcps = np.repeat(self.tcp_in_base(x, y, z, yaw_rad)[None], len(zs), axis=0)
        tcps[:, 2, 3] += zs - z  # the base frame's z is the world's (base yaw turns about z)
        qs = self.joints(tcps, near)
        if np.isnan(qs).any():
            r = math.hypot(*(self._base_from_world @ [x, y, z, 1.0])[:2])
            return None, (f"out of reach ({r:.3f} m from the base axis, tcp {z:.3f} m high; the {self.robot.name} "
                          f"reaches {self.reach_at(z, table_dist_m, rise):.3f} m from this height up to "
                          f"{z + rise:.3f} m)")
        if np.abs(np.diff(qs, axis=0)).max() > MAX_JOINT_STEP_RAD:
            return None, "the arm would have to change its joint branch on the vertical approach (a singularity)"
        return qs, ""

    # -- the radial table: f_reach -----------------------------------------------------------

    def table_distance(self, scene: Scene) -> float:
        """Horizontal distance (m) from the base axis to the nearest point of the table."""
        ws = scene.workspace
        dx = max(ws.x[0] - self.base.x, 0.0, self.base.x - ws.x[1])
        dy = max(ws.y[0] - self.base.y, 0.0, self.base.y - ws.y[1])
        return math.hypot(dx, dy)

    def table_clear(self, qs: np.ndarray, table_dist_m: float) -> np.ndarray:
        """Bool (N,): every moving link capsule of configurations ``qs`` (N, 6) keeps
        ``TABLE_CLEARANCE_M`` above the table top wherever it may be over the table, i.e.
        farther from the base axis than ``table_dist_m`` minus its radius (rotation-invariant,
        conservative; the fixed base column is not checked)."""
        frames = fk_frames(self.robot, qs)[..., :3, 3]  # (N, 7, 3) joint origins, base frame
        radii = np.asarray(self.robot.link_radius_m)[1:]
        t = np.linspace(0.0, 1.0, SEGMENT_SAMPLES)[None, None, :, None]
        pts = frames[:, 1:-1, None, :] + t * (frames[:, 2:, None, :] - frames[:, 1:-1, None, :])  # (N, 5, S, 3)
        radial = np.hypot(pts[..., 0], pts[..., 1])
        over = radial >= table_dist_m - radii[None, :, None]
        low = pts[..., 2] + self.base.z - radii[None, :, None] < TABLE_CLEARANCE_M
        return ~(over & low).any(axis=(1, 2))

    def _radial(self, z_world: float, table_dist_m: float, rise_m: float | None = None,
                r_max_m: float = RADIAL_MAX_M) -> tuple[np.ndarray, np.ndarray]:
        """``(ok, low)`` over radii ``k * RADIAL_STEP_M`` up to ``r_max_m`` (beyond: not
        tabulated): ``ok`` (bool) the vertical from ``z_world`` up ``rise_m`` (default
        ``approach_m``) is reachable on the working branch with every link capsule clear of the
        table top (:meth:`table_clear`) and no branch flip; ``low`` the lowest world z (m) of the
        moving link capsules on that vertical. Cached per process (robot, base, heights, table)."""
        rise = self.approach_m if rise_m is None else rise_m
        key = (round(float(z_world), 4), round(float(table_dist_m), 4), round(float(rise), 4),
               round(float(r_max_m), 2))
        hit = self._tables.get(key)
        if hit is None:
            hit = self._tables[key] = _radial_table(self.robot, self.base, self.branch, *key)
        return hit

    def _radial_ok(self, z_world: float, table_dist_m: float) -> np.ndarray:
        return self._radial(z_world, table_dist_m)[0]

    def rise(self, scene: Scene, obj_id: int, z: float) -> float:
        """How far above the tcp height ``z`` the vertical is checked: ``approach_m``, or up to the
        travel height over every other object (:func:`travel_clearance_height`), rounded up to
        ``RISE_STEP_M`` (fewer distinct tables)."""
        top = max(z + self.approach_m, travel_clearance_height(scene, obj_id))
        return math.ceil((top - z) / RISE_STEP_M - 1e-9) * RISE_STEP_M

    def table_reach_m(self, scene: Scene) -> float:
        """Farthest point of the table from the base axis (m): the radial tables stop there."""
        ws = scene.workspace
        return math.hypot(max(abs(ws.x[0] - self.base.x), abs(ws.x[1] - self.base.x)),
                          max(abs(ws.y[0] - self.base.y), abs(ws.y[1] - self.base.y))) + RADIAL_PAD_M

    def reach_at(self, z_world: float, table_dist_m: float = 0.0, rise_m: float | None = None) -> float:
        """Largest radius (m) from the base axis reachable at tcp height ``z_world`` (0 if none),
        for a table ``table_dist_m`` from the base axis, with the vertical up ``rise_m`` (default
        ``approach_m``)."""
        ok = self._radial(z_world, table_dist_m, rise_m)[0]
        idx = np.flatnonzero(ok)
        return float(idx[-1] * RADIAL_STEP_M) if len(idx) else 0.0

    def mask(self, scene: Scene, grid, obj_id: int, yaw_rad: float, on: int | None) -> np.ndarray:
        """f_reach: bool ``grid.shape`` mask of cells where ``obj_id`` placed on ``on`` (None: the
        table) at ``yaw_rad`` is reachable (condition 1 of the module docstring, every point of
        the cell). Independent of ``yaw_rad`` for this tool (see the module docstring)."""
        z = top_height(scene, obj_id, on)
        ok = self._radial(z, self.table_distance(scene), self.rise(scene, obj_id, z), self.table_reach_m(scene))[0]
        return _cell_mask(ok, grid_key(grid), self.base.x, self.base.y)

    # -- the exact check -------------------------------------------------------------------

    def check(self, scene: Scene, obj_id: int, pose: Pose2D, on: int | None) -> str | None:
        """None when ``obj_id`` can be picked / placed at ``pose`` on ``on`` (None: the table) in
        ``scene`` (objects other than ``obj_id`` and those on it at their poses; where ``obj_id``
        itself stands in ``scene`` does not matter); else why not.

        The kinematic part (condition 1) is the radial table's verdict when every sample within
        ``EXACT_BAND_M`` of the pose's radius agrees (the table is exact at its samples: a
        top-down pose's reachability depends only on its radius and height, by the symmetry of
        joint 1); near a change of verdict the vertical is solved by IK. Objects are checked with
        MuJoCo when the prefilter finds one that could touch the arm.
        """
        obj = scene.obj(obj_id)
        z = top_height(scene, obj_id, on)
        dist = self.table_distance(scene)
        where = f"at x {pose.x:.3f} m, y {pose.y:.3f} m"
        rise = self.rise(scene, obj_id, z)
        ok, low = self._radial(z, dist, rise, self.table_reach_m(scene))
        r = math.hypot(pose.x - self.base.x, pose.y - self.base.y)  # the base yaw turns about its own axis
        band = int(math.ceil(EXACT_BAND_M / RADIAL_STEP_M))
        i_lo, i_hi = max(0, int(math.floor(r / RADIAL_STEP_M)) - band), int(math.ceil(r / RADIAL_STEP_M)) + band
        qs = None
        if i_hi < len(ok) and ok[i_lo:i_hi + 1].all():
            low_z = float(low[i_lo:i_hi + 1].min())
        else:
            qs, why = self.vertical(pose.x, pose.y, z, pose.yaw, table_dist_m=dist, rise_m=rise)
            if qs is None:
                return f"the {self.robot.name} cannot reach {obj.describe()} {where}: {why}"
            if not self.table_clear(qs, dist).all():
                return f"the {self.robot.name} would touch the table reaching {obj.describe()} {where}"
            low_z = self._lowest_link_z(qs)
        skip = (obj_id, *scene.above(obj_id))
        if not self._may_hit(scene, pose, z, low_z - LOW_MARGIN_M, skip):
            return None
        if qs is None:
            qs, why = self.vertical(pose.x, pose.y, z, pose.yaw, table_dist_m=dist, rise_m=rise)
            if qs is None:  # pragma: no cover - the table said reachable
                return f"the {self.robot.name} cannot reach {obj.describe()} {where}: {why}"
        hit = self.collider(scene).first_hit(scene, qs, skip=skip)
        if hit is not None:
            return f"the {self.robot.name}'s {hit[0]} would hit {hit[1]} on the way down to {obj.describe()} {where}"
        return None

    def _lowest_link_z(self, qs: np.ndarray) -> float:
        """Lowest world z (m) of the link capsules 2..6 (not the tool, not the fixed base column)."""
        z = fk_frames(self.robot, qs)[:, :, 2, 3] + self.base.z
        low = np.minimum(z[:, 1:-1], z[:, 2:]) - np.asarray(self.robot.link_radius_m)[None, 1:]
        return float(low.min())

    def _may_hit(self, scene: Scene, pose: Pose2D, z: float, low: float, skip) -> bool:
        """Conservative prefilter: could any object outside ``skip`` touch the arm? Only objects
        reaching above the lowest link, or above the tcp within the tool's radius, can."""
        r_tool = self.robot.tool_radius_m
        for o in scene.objects:
            top = o.height if o.on is None else scene.base_z(o.id) + o.height
            if top <= z or o.id in skip:
                continue
            if top >= low or math.hypot(o.pose.x - pose.x, o.pose.y - pose.y) < o.radius + r_tool:
                return True
        return False

    def collider(self, scene: Scene) -> "ArmCollider":
        shapes = tuple((o.id, o.shape) for o in scene.objects)
        if self._collider is None or self._collider.shapes != shapes:
            self._collider = ArmCollider(self.robot, self.base, scene)
        return self._collider


def _n_heights(rise_m: float) -> int:
    """Tcp heights checked on a vertical of ``rise_m``: at least ``VERTICAL_SAMPLES``, at most
    ``VERTICAL_STEP_M`` apart."""
    return max(VERTICAL_SAMPLES, int(math.ceil(rise_m / VERTICAL_STEP_M - 1e-9)) + 1)


def travel_clearance_height(scene: Scene, obj_id: int) -> float:
    """Tcp height (m) at which ``obj_id``, held by its top face, clears every other object by
    ``TRAVEL_CLEARANCE_M`` (the executors travel and carry no higher than this, or than
    ``approach_m`` above the pick and place)."""
    skip = {obj_id, *scene.above(obj_id)}
    tops = [scene.base_z(o.id) + o.height for o in scene.objects if o.id not in skip]
    return max(tops, default=0.0) + TRAVEL_CLEARANCE_M + scene.obj(obj_id).height


@lru_cache(maxsize=1024)
def _radial_table(robot: Robot, base: BasePose, branch: int, z_world: float, table_dist_m: float,
                  rise_m: float, r_max_m: float) -> tuple[np.ndarray, np.ndarray]:
    reach = ArmReach(robot, base)
    rs = np.arange(0.0, r_max_m + RADIAL_STEP_M / 2, RADIAL_STEP_M)
    ok = np.ones(len(rs), dtype=bool)
    low = np.full(len(rs), np.inf)
    prev = None
    radii = np.asarray(robot.link_radius_m)[1:]
    for zz in np.linspace(z_world, z_world + rise_m, _n_heights(rise_m)):
        t = np.repeat(top_down_tcp(0.0, 0.0, zz - base.z, 0.0)[None], len(rs), axis=0)
        t[:, 0, 3] = rs
        q = reach.joints(t)
        good = ~np.isnan(q).any(axis=1)
        q = np.nan_to_num(q)
        good &= reach.table_clear(q, table_dist_m)
        if prev is not None:
            good &= np.abs(q - prev).max(axis=1) <= MAX_JOINT_STEP_RAD
        fz = fk_frames(robot, q)[:, :, 2, 3] + base.z
        low = np.minimum(low, (np.minimum(fz[:, 1:-1], fz[:, 2:]) - radii[None, :]).min(axis=1))
        prev = q
        ok &= good
    ok.setflags(write=False)
    low.setflags(write=False)
    return ok, low


def top_height(scene: Scene, obj_id: int, on: int | None) -> float:
    """World z (m) of ``obj_id``'s top face when it rests on ``on`` (None: the table) in ``scene``."""
    base = 0.0 if on is None else scene.base_z(on) + scene.obj(on).height
    return base + scene.obj(obj_id).height


def grid_key(grid) -> tuple:
    ws = grid.workspace
    return (float(ws.x[0]), float(ws.y[0]), float(grid.dx), float(grid.dy), int(grid.nx), int(grid.ny))


def _cell_mask(radial_ok: np.ndarray, gkey: tuple, bx: float, by: float) -> np.ndarray:
    return _cell_mask_cached(radial_ok.tobytes(), gkey, bx, by)


@lru_cache(maxsize=256)
def _cell_mask_cached(radial_bytes: bytes, gkey: tuple, bx: float, by: float) -> np.ndarray:
    ok = np.frombuffer(radial_bytes, dtype=bool)
    x0, y0, dx, dy, nx, ny = gkey
    xl = x0 + np.arange(nx) * dx - bx  # cell x-extent relative to the base axis
    yl = y0 + np.arange(ny) * dy - by
    near_x = np.where((xl <= 0) & (xl + dx >= 0), 0.0, np.minimum(np.abs(xl), np.abs(xl + dx)))
    near_y = np.where((yl <= 0) & (yl + dy >= 0), 0.0, np.minimum(np.abs(yl), np.abs(yl + dy)))
    far_x, far_y = np.maximum(np.abs(xl), np.abs(xl + dx)), np.maximum(np.abs(yl), np.abs(yl + dy))
    r_lo = np.hypot(near_y[:, None], near_x[None, :])
    r_hi = np.hypot(far_y[:, None], far_x[None, :])
    lo = np.floor(r_lo / RADIAL_STEP_M).astype(int)
    hi = np.minimum(np.ceil(r_hi / RADIAL_STEP_M).astype(int), len(ok) - 1)
    bad = np.concatenate([[0], np.cumsum(~ok)])
    mask = (bad[hi + 1] - bad[lo] == 0) & (r_hi <= (len(ok) - 1) * RADIAL_STEP_M)
    mask.setflags(write=False)
    return mask


class ArmCollider:
    """The arm's capsules and the scene's objects (as static bodies) in one MuJoCo model,
    for collision queries at given joint configurations."""

    def __init__(self, robot: Robot, base: BasePose, scene: Scene):
        self.shapes = tuple((o.id, o.shape) for o in scene.objects)
        spec = mujoco.MjSpec()
        ws = scene.workspace
        spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX,
                                pos=[(ws.x[0] + ws.x[1]) / 2, (ws.y[0] + ws.y[1]) / 2, -0.02],
                                size=[ws.width_x / 2, ws.width_y / 2, 0.02], contype=1, conaffinity=1)
        for o in scene.objects:
            body = spec.worldbody.add_body(name=f"obj{o.id}", mocap=True)
            _add_shape(spec, body, o)
        names = add_robot(spec, robot, base)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.arm = ArmIndex.of(self.model, names)
        self.mocap = {o.id: int(self.model.body_mocapid[self.model.body(f"obj{o.id}").id]) for o in scene.objects}
        owner = np.full(self.model.ngeom, -99, dtype=np.int64)
        owner[self.model.geom("table").id] = TABLE_OWNER
        for o in scene.objects:
            b = self.model.body(f"obj{o.id}").id
            owner[self.model.geom_bodyid == b] = o.id
        self.owner = owner
        self.geom_label = {g: _link_label(self.model.geom(g).name) for g in self.arm.geoms}

    def set_scene(self, scene: Scene) -> None:
        for o in scene.objects:
            k = self.mocap[o.id]
            self.data.mocap_pos[k] = (o.pose.x, o.pose.y, scene.base_z(o.id) + o.height / 2)
            self.data.mocap_quat[k] = (math.cos(o.pose.yaw / 2), 0.0, 0.0, math.sin(o.pose.yaw / 2))

    def first_hit(self, scene: Scene, qs: np.ndarray, skip=()) -> tuple[str, str] | None:
        """``(arm part, what it hits)`` for the first configuration of ``qs`` (N, 6) where an arm
        geom touches the table or an object not in ``skip``; None when all are clear."""
        self.set_scene(scene)
        m, d = self.model, self.data
        skip = set(skip)
        for q in np.atleast_2d(qs):
            d.qpos[self.arm.qpos_adr] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_collision(m, d)
            for c in d.contact[:d.ncon]:
                g1, g2 = int(c.geom1), int(c.geom2)
                if g1 not in self.arm.geoms:
                    g1, g2 = g2, g1
                if g1 not in self.arm.geoms or g2 in self.arm.geoms or c.dist > -CONTACT_TOL_M:
                    continue
                who = int(self.owner[g2])
                if who in skip:
                    continue
                what = "the table" if who == TABLE_OWNER else scene.obj(who).describe()
                return self.geom_label[g1], what
        return None


def _link_label(geom_name: str) -> str:
    labels = {"link1": "base", "link2": "upper arm", "link3": "forearm", "link4": "wrist 1", "link5": "wrist 2",
              "link6": "wrist 3", "tool_rod": "suction tool", "cup": "suction cup"}
    for k, v in labels.items():
        if k in geom_name:
            return v
    return geom_name


def _add_shape(spec: mujoco.MjSpec, body, obj) -> None:
    """The object's collision shape in ``body`` (frame at mid-height); prisms by their convex hull."""
    shape, common = obj.shape, dict(contype=1, conaffinity=1)
    if isinstance(shape, Box):
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in shape.size], **common)
    elif isinstance(shape, Cylinder):
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[shape.radius, shape.height / 2, 0.0], **common)
    elif isinstance(shape, Prism):
        hull = shapely.Polygon(shape.polygon).convex_hull
        hz = shape.height / 2
        verts = [[x, y, z] for z in (-hz, hz) for x, y in list(hull.exterior.coords)[:-1]]
        spec.add_mesh(name=f"reach_obj{obj.id}", uservert=np.asarray(verts).ravel().tolist())
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"reach_obj{obj.id}", **common)
