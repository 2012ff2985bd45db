"""Named tolerances and the checks run after every executed action.

After an action settles, in this order (the first failure is the reason reported):

1. ``outside_table``: the moved object's footprint leaves the workspace by more than
   ``TABLE_EDGE_TOL_M``, or it fell below the table top.
2. ``toppled``: some object's up axis tilts more than ``TOPPLE_TILT_TOL_RAD``.
3. ``wrong_support``: the moved object does not rest on what the plan says (the table or
   the object named by ``on``).
4. ``off_target``: the moved object's centre is more than ``PLACE_POS_TOL_M`` from the
   target, or its yaw differs by more than ``PLACE_YAW_TOL_RAD`` modulo the shape's
   symmetry (a cylinder has any yaw, a rectangle repeats every pi, a square every pi/2,
   a regular star every 2 pi / 5, ...).
5. ``disturbed``: an object the action did not move shifted more than
   ``STAY_PUT_POS_TOL_M`` or turned more than ``STAY_PUT_YAW_TOL_RAD``.
6. ``penetration``: two objects (or an object and the table) overlap deeper than
   ``PENETRATION_TOL_M``.

7. ``unsettled``: the world was still moving when the settle cap was reached.

Executors report their own failures before these checks run: ``covered_pick`` (something
rests on the object to pick), ``grasp_failed`` (the cup cannot reach the object from
above) and ``collision`` (the object met another object before reaching its support:
its bottom was more than ``LAND_Z_TOL_M`` above the support's top at the first touch that
is not a graze shallower than ``PLACE_OVERLAP_TOL_M``; fast mode checks the same
kinematically). After the last action, ``goals_not_met`` means the settled end fails
:func:`lgmcts.patterns.check_goals`. Arm mode adds ``arm_collision`` (an arm link or the tool
rod touched an object or the table) and ``unreachable`` (no IK solution on the way), see
:mod:`lgmcts.physics.arm`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import shapely
from shapely import affinity

from lgmcts.physics.state import ObjectState, SupportMap, owner_name
from lgmcts.scene.geometry import object_footprint_at
from lgmcts.scene.model import Scene
from lgmcts.scene.shapes import Box, Cylinder, Shape

PLACE_POS_TOL_M = 0.01  # landed centre vs planned target (m)
PLACE_YAW_TOL_RAD = math.radians(8.0)  # landed yaw vs planned yaw, modulo symmetry
TOPPLE_TILT_TOL_RAD = math.radians(10.0)  # up axis vs world +z
STAY_PUT_POS_TOL_M = 0.01  # objects not moved may shift this much per action (m)
STAY_PUT_YAW_TOL_RAD = math.radians(8.0)  # ... and turn this much
PENETRATION_TOL_M = 0.002  # deepest allowed overlap of two bodies at rest (m)
LAND_Z_TOL_M = 0.004  # a lowered object has landed when its bottom is this close to the support top (m)
PLACE_OVERLAP_TOL_M = 0.001  # a placed object may brush a neighbour this deep (gripper graze, fast-mode overlap)
TABLE_EDGE_TOL_M = 0.002  # footprints may poke this far past the workspace edge (m)
FELL_BELOW_M = -0.01  # an object whose bottom is below this height (m) fell off the table
SYMMETRY_AREA_RTOL = 1e-3  # a rotation is a symmetry when it moves < this share of the area

FAILURE_CODES = ("covered_pick", "collision", "grasp_failed", "outside_table", "toppled", "wrong_support",
                 "off_target", "disturbed", "penetration", "unsettled", "goals_not_met", "arm_collision",
                 "unreachable")


@lru_cache(maxsize=256)
def yaw_period(shape: Shape) -> float:
    """Smallest yaw rotation (rad) mapping the shape's footprint onto itself; 0 for cylinders.

    >>> round(yaw_period(Box((0.05, 0.03, 0.02))), 4)
    3.1416
    """
    if isinstance(shape, Cylinder):
        return 0.0
    if isinstance(shape, Box):
        return math.pi / 2 if math.isclose(shape.size[0], shape.size[1], rel_tol=1e-6) else math.pi
    fp = shape.footprint
    for k in (12, 8, 6, 5, 4, 3, 2):
        rotated = affinity.rotate(fp, 360.0 / k, origin=(0.0, 0.0))
        if shapely.symmetric_difference(fp, rotated).area < SYMMETRY_AREA_RTOL * fp.area:
            return 2 * math.pi / k
    return 2 * math.pi


def yaw_error(shape: Shape, yaw_a: float, yaw_b: float) -> float:
    """Smallest yaw difference (rad, >= 0) between two poses of ``shape``, modulo its symmetry."""
    period = yaw_period(shape)
    if period == 0.0:
        return 0.0
    d = (yaw_a - yaw_b) % period
    return min(d, period - d)


@dataclass(frozen=True)
class ActionCheck:
    """Verdict of the post-action checks.

    Attributes:
        code: None when everything passed, else one of ``FAILURE_CODES``.
        reason: empty when passed; otherwise what failed, naming objects and numbers with units.
        metrics: measurements (m, rad) whether or not the checks passed.
    """

    code: str | None
    reason: str = ""
    metrics: dict = field(default_factory=dict)


def _describe(scene: Scene, obj_id: int | None) -> str:
    return "the table" if obj_id is None else scene.obj(obj_id).describe()


def check_action(scene: Scene, action, before: dict[int, ObjectState], after: dict[int, ObjectState],
                 supports: SupportMap, penetration: tuple[float, int, int]) -> ActionCheck:
    """Run the post-action checks (see the module docstring) on a settled state.

    Args:
        scene: the scene the model was built from (shapes, workspace, descriptions).
        action: the executed :class:`~lgmcts.planner.plan.Action`.
        before, after: object states before the action and after it settled.
        supports: support relations inferred after the action.
        penetration: ``(depth_m, a, b)`` from :func:`~lgmcts.physics.state.deepest_penetration`.
    """
    oid = action.object
    obj = scene.obj(oid)
    st = after[oid]
    pos_err = math.hypot(st.pose.x - action.to_pose.x, st.pose.y - action.to_pose.y)
    yaw_err = yaw_error(obj.shape, st.pose.yaw, action.to_pose.yaw)
    moved_others = {i: (before[i].pose.distance_to(after[i].pose),
                        yaw_error(scene.obj(i).shape, before[i].pose.yaw, after[i].pose.yaw))
                    for i in after if i != oid}
    worst_tilt = max(after, key=lambda i: after[i].tilt_rad)
    metrics = {"position_error_m": pos_err, "yaw_error_rad": yaw_err, "tilt_rad": st.tilt_rad,
               "max_tilt_rad": after[worst_tilt].tilt_rad,
               "max_disturbance_m": max((d for d, _ in moved_others.values()), default=0.0),
               "max_penetration_m": penetration[0],
               "landed_on": None if oid in supports.unsupported else supports.on.get(oid),
               "supported": oid not in supports.unsupported}
    name = obj.describe()

    footprint = object_footprint_at(obj, st.pose)
    ws = scene.workspace
    minx, miny, maxx, maxy = footprint.bounds
    t = TABLE_EDGE_TOL_M
    outside = minx < ws.x[0] - t or maxx > ws.x[1] + t or miny < ws.y[0] - t or maxy > ws.y[1] + t
    if st.bottom_z < FELL_BELOW_M or outside:
        where = "fell off the table" if st.bottom_z < FELL_BELOW_M else "ends partly outside the table"
        return ActionCheck("outside_table", f"{name} {where} (centre at x {st.pose.x:.3f} m, y {st.pose.y:.3f} m; "
                                            f"workspace x {list(ws.x)}, y {list(ws.y)}).", metrics)
    if after[worst_tilt].tilt_rad > TOPPLE_TILT_TOL_RAD:
        return ActionCheck("toppled", f"{_describe(scene, worst_tilt)} toppled: tilted "
                                      f"{math.degrees(after[worst_tilt].tilt_rad):.0f} deg "
                                      f"(limit {math.degrees(TOPPLE_TILT_TOL_RAD):.0f} deg).", metrics)
    if oid in supports.unsupported or supports.on.get(oid) != action.on:
        landed = "nothing" if oid in supports.unsupported else _describe(scene, supports.on.get(oid))
        return ActionCheck("wrong_support", f"{name} rests on {landed}, the plan put it on "
                                            f"{_describe(scene, action.on)}.", metrics)
    if pos_err > PLACE_POS_TOL_M or yaw_err > PLACE_YAW_TOL_RAD:
        return ActionCheck("off_target", f"{name} landed {pos_err * 1000:.1f} mm and "
                                         f"{math.degrees(yaw_err):.1f} deg from its target (limits "
                                         f"{PLACE_POS_TOL_M * 1000:.0f} mm, {math.degrees(PLACE_YAW_TOL_RAD):.0f} deg).",
                           metrics)
    for i, (dist, dyaw) in sorted(moved_others.items()):
        if dist > STAY_PUT_POS_TOL_M or dyaw > STAY_PUT_YAW_TOL_RAD:
            return ActionCheck("disturbed", f"moving {name} disturbed {_describe(scene, i)}: it shifted "
                                            f"{dist * 1000:.1f} mm and turned {math.degrees(dyaw):.1f} deg (limits "
                                            f"{STAY_PUT_POS_TOL_M * 1000:.0f} mm, "
                                            f"{math.degrees(STAY_PUT_YAW_TOL_RAD):.0f} deg).", metrics)
    depth, a, b = penetration
    if depth > PENETRATION_TOL_M:
        return ActionCheck("penetration", f"{owner_name(scene, a)} and {owner_name(scene, b)} interpenetrate by "
                                          f"{depth * 1000:.1f} mm (limit {PENETRATION_TOL_M * 1000:.0f} mm).", metrics)
    return ActionCheck(None, "", metrics)

