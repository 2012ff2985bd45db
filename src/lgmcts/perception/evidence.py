"""Which segments are objects: the evidence a segment must carry, and pieces of one object.

Segmentation (:mod:`lgmcts.perception.segment`) finds regions of one height and colour; not
every region is an object. Two rules here, both physical (sizes in metres from the fitted
footprint, never pixel counts, which fall with distance from the camera):

* **Minimum evidence** (:func:`too_little`): a fitted footprint narrower than
  ``MIN_OBJECT_WIDTH_M`` or smaller than ``MIN_OBJECT_AREA_M2`` is not an object: the band of
  wall readings along a box's edge (1 mm wide), the few pixels a mask keeps of an object hidden
  behind another. The smallest objects in our catalogue are the tops of towers, scaled to fit
  within what they stand on: down to a 4 mm square (16 mm^2, fitted about 6 x 6 mm); a real
  small object far from the camera has few pixels but its footprint keeps its size. Such a
  segment is reported by its id and left out.
* **One object per place and level** (:func:`same_level_pairs`): two solids cannot fill the
  same place at the same height. A segment whose region lies for the most part
  (``INSIDE_SHARE``) inside another's fitted footprint, its top within ``HEIGHT_STEP_M / 2``
  of that one's and of a near colour (``GROW_COLOR_DE``: the two sides of a rim differ in shading), is a piece of it: the rim of a bowl
  seen in two pieces either side of the box on it, one of them cut off by unseen cells. Two
  such segments that are both rims of the same higher one are pieces of one rim, and a small
  rim piece (``Segment.rim_only``) joins whatever its colour (its few cells blend with the wall
  below them).

>>> from lgmcts.perception.fit import FootprintFit
>>> from lgmcts.scene.pose import Pose2D
>>> from lgmcts.scene.shapes import Box, Cylinder
>>> sliver = FootprintFit(Box((0.001, 0.103, 1.0)), Pose2D(0.3, 0.0, 0.0), "box", 0.63, {})
>>> too_little(sliver)
'its fitted footprint is 1 mm wide (no object is narrower than 3 mm)'
>>> too_little(FootprintFit(Box((0.004, 0.004, 1.0)), Pose2D(0.6, 0.3, 0.0), "box", 0.9, {})) is None
True
"""

from __future__ import annotations

import numpy as np
import shapely

from lgmcts.perception.fit import FootprintFit
from lgmcts.perception.segment import GROW_COLOR_DE, HEIGHT_STEP_M, Segment, TopView, colour_distance
from lgmcts.perception.stacks import rim_of
from lgmcts.scene.shapes import footprint_at

MIN_OBJECT_WIDTH_M = 0.003  # narrower footprints are wall bands or slivers (a tower's top may be a 4 mm square)
MIN_OBJECT_AREA_M2 = 12e-6  # smaller footprints (a 4 mm disc) are too little evidence of an object
INSIDE_SHARE = 0.6  # of a segment's region inside another's footprint at its level: a piece of it
SAME_LEVEL_IOU_LOSS = 0.05  # a whole refitted with its piece keeps the refit unless it fits this much worse
FLAT_TOP_SPREAD_M = 0.005  # interquartile range of a flat top's cell heights: <= 2.5 mm on rims (dev), 13 mm on a wall band


def top_spread_m(seg: Segment, tv: TopView) -> float:
    """The interquartile range (m) of the heights of the segment's top-view cells: a millimetre
    or two on a flat top (every shape we perceive is flat-topped), centimetres on a band of wall
    readings, whose cells hold whatever height of the wall was seen highest."""
    h = tv.height[seg.cells[:, 0], seg.cells[:, 1]]
    q25, q75 = np.percentile(h, [25, 75])
    return float(q75 - q25)


def footprint_width_m(fit: FootprintFit) -> float:
    """The narrowest width (m) of the fitted footprint: the short side of its minimum-area
    rectangle (a box's short side, a disc's diameter)."""
    fp = footprint_at(fit.shape, fit.pose)
    rect = fp.minimum_rotated_rectangle
    xy = np.asarray(rect.exterior.coords)[:4]
    sides = np.hypot(*(np.roll(xy, -1, axis=0) - xy).T)
    return float(sides.min())


def too_little(fit: FootprintFit) -> str | None:
    """Why the fitted footprint is too little to be an object (a phrase for the warning), or
    None when it may be one: narrower than ``MIN_OBJECT_WIDTH_M`` or smaller in area than
    ``MIN_OBJECT_AREA_M2``."""
    width = footprint_width_m(fit)
    if width < MIN_OBJECT_WIDTH_M:
        return (f"its fitted footprint is {width * 1000:.0f} mm wide (no object is narrower than "
                f"{MIN_OBJECT_WIDTH_M * 1000:.0f} mm)")
    area = footprint_at(fit.shape, fit.pose).area
    if area < MIN_OBJECT_AREA_M2:
        return (f"its fitted footprint is {area * 1e6:.0f} mm^2 (no object is smaller than "
                f"{MIN_OBJECT_AREA_M2 * 1e6:.0f} mm^2)")
    return None


def same_level_pairs(segs: list[Segment], fits: dict, regions: dict, tv: TopView,
                     hugs: dict | None = None, any_colour: set | None = None) -> list[tuple[int, int]]:
    """Pairs ``(piece, whole)`` of segment ids (both in ``fits``) where ``piece`` is part of
    ``whole``: their tops are within ``HEIGHT_STEP_M / 2``, their median colours within
    ``GROW_COLOR_DE``, and ``INSIDE_SHARE`` of the piece's region (``regions``: shapely polygons
    by id) lies inside the whole's fitted footprint, or both are rims of the same higher segment
    (``hugs``: segment id -> ids of the higher segments whose rim it is, as
    :func:`lgmcts.perception.stacks.rim_of` finds; two pieces of a ring's rim either side of the
    square on it, their fits each off the other). The whole is the larger region. Pieces in
    ``any_colour`` (weak evidence: a small rim piece, its colour blended with the wall below it)
    join whatever their colour. Each piece is listed once (with the largest whole), largest
    wholes first."""
    hugs = hugs or {}
    any_colour = any_colour or set()
    live = [s for s in segs if s.id in fits and regions.get(s.id) is not None]
    col = {s.id: np.median(tv.lab[s.cells[:, 0], s.cells[:, 1]], axis=0) for s in live}
    fps = {s.id: footprint_at(fits[s.id].shape, fits[s.id].pose) for s in live}
    best: dict[int, int] = {}
    for a in live:
        ra = regions[a.id]
        for b in live:
            rb = regions[b.id]
            if a.id == b.id or rb.area <= ra.area or abs(a.top_m - b.top_m) >= HEIGHT_STEP_M / 2:
                continue
            if a.id not in any_colour and float(colour_distance(col[a.id], col[b.id])) >= GROW_COLOR_DE:
                continue
            one_rim = bool(set(hugs.get(a.id, ())) & set(hugs.get(b.id, ())))
            if not one_rim and (not shapely.intersects(ra, fps[b.id])
                                or ra.intersection(fps[b.id]).area < INSIDE_SHARE * ra.area):
                continue
            if a.id not in best or regions[best[a.id]].area < rb.area:
                best[a.id] = b.id
    return sorted(best.items(), key=lambda p: -regions[p[1]].area)


def join_same_level(segs: list[Segment], fits: dict, regions: dict, tv: TopView, fit_segment, cells_polygon, *,
                    reach_m: float) -> list[Segment]:
    """Join each piece of :func:`same_level_pairs` to the segment whose footprint holds it at its
    level (two solids do not fill one place at one height): the joined segment is refitted by
    ``fit_segment`` (Segment -> FootprintFit | None), its region made by ``cells_polygon``
    ((M, 2) cells, TopView -> polygon), and keeps the whole's fit when the refit is more than
    ``SAME_LEVEL_IOU_LOSS`` worse. A segment is a rim of the higher ones within ``reach_m`` that
    :func:`~lgmcts.perception.stacks.rim_of` finds it hugs. ``fits`` and ``regions`` (by segment id)
    are updated; the new list of segments is returned."""
    live = {s.id: s for s in segs if s.id in fits}
    hugs = {}  # the higher segments each one is a rim of
    for s in live.values():
        if regions[s.id] is None:
            continue
        zone = regions[s.id].buffer(reach_m)
        hugs[s.id] = [o.id for o in live.values() if o.top_m > s.top_m + HEIGHT_STEP_M and regions[o.id] is not None
                      and regions[o.id].intersects(zone) and rim_of(regions[s.id], [regions[o.id]])]
    weak = {s.id for s in live.values() if s.rim_only}
    for a, b in same_level_pairs(list(live.values()), fits, regions, tv, hugs, any_colour=weak):
        if a not in live or b not in live:
            continue
        sa, sb = live[a], live[b]
        joined = Segment(id=b, pixels=np.r_[sb.pixels, sa.pixels], cells=np.r_[sb.cells, sa.cells], top_m=sb.top_m)
        old_region = regions[b]
        regions[b] = cells_polygon(joined.cells, tv)
        fit = fit_segment(joined)
        if fit is not None and fit.iou >= fits[b].iou - SAME_LEVEL_IOU_LOSS:
            fits[b] = fit
            live[b] = joined
        else:  # the piece is the whole's all the same; its fit stays
            regions[b] = old_region
            live[b] = Segment(id=b, pixels=joined.pixels, cells=sb.cells, top_m=sb.top_m)
        del live[a], fits[a]
    return [live.get(s.id, s) for s in segs if s.id in live or s.id not in fits]


__all__ = ["FLAT_TOP_SPREAD_M", "MIN_OBJECT_AREA_M2", "MIN_OBJECT_WIDTH_M", "footprint_width_m", "join_same_level",
           "same_level_pairs", "too_little", "top_spread_m"]
