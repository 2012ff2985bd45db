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

OUTLINE_ERROR_M = 0.003  # m: ~p99 of how far a true outline reaches beyond its perceived footprint (realistic noise)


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
