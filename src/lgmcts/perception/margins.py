"""How far to trust a perceived footprint: the clearance a plan made on a perceived scene keeps.

A perceived footprint is a fit to a noisy height map: the true outline of the object can reach
a little beyond it (a corner cut, a centre or a yaw slightly off). ``OUTLINE_ERROR_M`` bounds
how far, for the default D455-like camera with ``realistic`` noise (:mod:`lgmcts.perception.noise`:
about 1-2 mm depth noise at 0.7 m, 1 mm quantisation, missing edge readings): on the first 40
tasks of the development split of ``elgr-v1`` (341 objects seen whole), the distance from the
true outline's farthest point outside the perceived footprint to that footprint has median
1.4 mm, p95 2.7 mm, p99 3.3 mm, maximum 3.65 mm (``benchmarks/perceive_losses.py --outline``).

A plan on a perceived scene inflates every footprint by that error: two objects whose
perceived footprints keep a gap ``g`` keep at least ``g - 2 * OUTLINE_ERROR_M`` in truth, so
the planner is given the clearance it keeps on true scenes plus twice the error
(:func:`perceived_clearance_m`). The moved object's own error is covered too: it is moved by
the rigid motion planned for its perceived frame, which carries its true outline along with it.

>>> round(perceived_clearance_m(0.003), 6)
0.009
>>> from shapely.geometry import box
>>> round(outline_excess_m(box(0, 0, 0.05, 0.05), box(0.001, 0, 0.05, 0.05)), 6)  # 1 mm cut off one side
0.001
"""

from __future__ import annotations

import math

from shapely.geometry import Polygon

from lgmcts.scene.shapes import Prism

OUTLINE_ERROR_M = 0.003  # m: ~p99 of how far a true outline reaches beyond its perceived footprint (realistic noise)
ROBUST_SAMPLES = 64  # joint draws of the perceived poses' errors a robust plan must survive
CENTROID_TOL_M = 1e-4  # m: a footprint centroid this close to the frame's origin leaves no doubt about it


def perceived_clearance_m(clearance_m: float) -> float:
    """The placement clearance (m) for a plan on a perceived scene: ``clearance_m`` (what the
    planner keeps between true footprints) plus ``2 * OUTLINE_ERROR_M`` (each of the two
    footprints may be that much too small)."""
    return float(clearance_m) + 2.0 * OUTLINE_ERROR_M


def outline_excess_m(true_fp: Polygon, seen_fp: Polygon) -> float:
    """How far (m) the true footprint reaches outside the perceived one: the largest distance
    from a point of ``true_fp`` to ``seen_fp`` (0 when it lies inside; inf when they do not meet).
    Both in the world frame."""
    if not true_fp.intersects(seen_fp):
        return math.inf
    return float(true_fp.hausdorff_distance(true_fp.intersection(seen_fp)))


def frame_alternatives(obj) -> tuple:
    """Other world poses (:class:`~lgmcts.scene.Pose2D`) the object's own frame could have, seen
    from above: a footprint that a rotation of ``k * yaw_period`` about its centroid maps onto
    itself looks the same at every such turn, so a camera cannot tell which of them is the
    object's frame. When the centroid is not the frame's origin (a triangle, a star, a
    pentagon), each turn puts the origin elsewhere (up to 12 mm for a 58 mm triangle); the goal
    checks judge origins. Empty for shapes with no such turn or with the origin at the centroid.
    """
    from lgmcts.physics.checks import yaw_period  # deferred: keeps this module light for the bench's imports
    from lgmcts.scene.pose import Pose2D, wrap_angle

    if not isinstance(obj.shape, Prism):  # boxes and cylinders turn about their origin, the centroid
        return ()
    c = obj.shape.footprint.centroid
    if math.hypot(c.x, c.y) < CENTROID_TOL_M:
        return ()
    period = yaw_period(Prism(tuple((x - c.x, y - c.y) for x, y in obj.shape.polygon), obj.shape.height))
    if not 0.0 < period < 2 * math.pi - 1e-9:
        return ()
    (cx, cy), = obj.pose.transform_points([[c.x, c.y]])
    out = []
    for k in range(1, int(round(2 * math.pi / period))):
        yaw = wrap_angle(obj.pose.yaw + k * period)
        cs, sn = math.cos(yaw), math.sin(yaw)
        out.append(Pose2D(float(cx - (cs * c.x - sn * c.y)), float(cy - (sn * c.x + cs * c.y)), yaw))
    return tuple(out)


def holds_in_every_frame(scene, goals, *, seed: int = 0, samples: int = ROBUST_SAMPLES,
                         shift_m: float = OUTLINE_ERROR_M) -> bool:
    """Whether ``goals`` hold on ``scene`` (a planned end state, in perceived frames) for the poses
    the goal objects may truly have: a placement with a margin inside each pattern's tolerance
    that covers what the camera cannot tell (the goal checks themselves are the patterns' own,
    with their own tolerances).

    Checked: the scene as planned; each goal object in each of its :func:`frame_alternatives`
    (one object at a time); and ``samples`` joint draws (seeded by ``seed``) in which every goal
    object takes a random one of its frames and is shifted by ``shift_m`` (m) in a random
    direction (the error of a perceived centre, as :data:`OUTLINE_ERROR_M` bounds it).
    Objects resting on another are left as they are (their support carries them)."""
    import numpy as np  # deferred with the goal checks

    from lgmcts.patterns import check_goals  # deferred: the goal checks only for plans on perceived scenes
    from lgmcts.scene.pose import Pose2D

    if not check_goals(goals, scene).ok:
        return False
    ids = sorted({i for g in goals.goals for i in (*g.objects, *((g.anchor,) if g.anchor is not None else ()))
                  if scene.has(i) and scene.obj(i).on is None})
    frames = {i: (scene.obj(i).pose,) + frame_alternatives(scene.obj(i)) for i in ids}
    for i in ids:
        for pose in frames[i][1:]:
            if not check_goals(goals, scene.with_pose(i, pose, None)).ok:
                return False
    rng = np.random.default_rng(seed)
    for _ in range(samples):
        moved = scene
        for i in ids:
            p = frames[i][int(rng.integers(len(frames[i])))]
            a = float(rng.uniform(0.0, 2 * math.pi))
            moved = moved.with_pose(i, Pose2D(p.x + shift_m * math.cos(a), p.y + shift_m * math.sin(a), p.yaw), None)
        if not check_goals(goals, moved).ok:
            return False
    return True
