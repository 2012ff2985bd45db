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
* **Wall bands** (:func:`wall_band`): a segment whose top spreads over centimetres of height, that
  hugs a higher one and whose highest cells reach that one's top is that one's side wall, seen in
  a colour of its own (in shade): left out.
* **Overlapping at one level** (:func:`overlapping_pairs`): two segments at one level and of a near
  colour whose fitted footprints overlap by more than ``OVERLAP_JOIN_M2`` (more than a fit error:
  ``perceive`` pushes smaller overlaps apart) cannot both be solids there. When their union fits
  one shape about as well as the worse of the two (``OVERLAP_JOIN_MIN_IOU``,
  ``OVERLAP_JOIN_IOU_SLACK``) they are one object (a far knife cut across by noisy colour edges
  into a 125 mm and a 100 mm piece); otherwise both stay and the overlap is warned about. Footprints
  that mostly coincide (IoU ``SAME_PLACE_IOU``) are candidates whatever their colours (the two
  sides of a bowl's rim under a bowl on it, one in shade, named orange and brown).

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
OVERLAP_JOIN_M2 = 60e-6  # fitted footprints at one level overlapping more than this (past fit error) ...
OVERLAP_JOIN_MIN_IOU = 0.85  # ... are one object when their union fits this well ...
OVERLAP_JOIN_IOU_SLACK = 0.02  # ... and at most this much worse than the worse of the two
SAME_PLACE_IOU = 0.5  # footprints at one level overlapping this much (IoU) are candidates whatever their colours
FLAT_TOP_SPREAD_M = 0.005  # interquartile range of a flat top's cell heights: <= 2.5 mm on rims (dev), 13 mm on a wall band
WALL_BAND_SPREAD_M = 2 * FLAT_TOP_SPREAD_M  # a segment spreading more along a higher one ...
BAND_TOP_PERCENTILE = 90  # ... whose highest cells reach that one's top is its wall readings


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


def wall_band(seg: Segment, tv: TopView, region, higher: list) -> str | None:
    """Why ``seg`` is a band of wall readings along a higher segment (a phrase for the warning),
    or None. ``higher``: (region, top m) of the segments higher than it nearby. A band: its
    top-view cells spread by more than ``WALL_BAND_SPREAD_M`` (interquartile range; every shape we
    perceive is flat-topped, a wall's cells hold whatever height of it was seen highest),
    ``region`` hugs those regions (:func:`~lgmcts.perception.stacks.rim_of`) and the highest of its
    cells (the ``BAND_TOP_PERCENTILE``) reach the top of one it hugs, within ``HEIGHT_STEP_M``:
    the shaded side of a ring on a tower, read as a 19 x 10 mm object at 29 mm between the 18 mm
    and 36 mm tops, its highest cells at 37 mm. A support's rim with its walls below spreads as
    much, but its highest cells are its own top, below what rests on it (a plate's at 72 mm
    under a plate at 89 mm)."""
    spread = top_spread_m(seg, tv)
    if spread <= WALL_BAND_SPREAD_M or region is None:
        return None
    hugged = rim_of(region, [g for g, _ in higher])
    if not hugged:
        return None
    high = float(np.percentile(tv.height[seg.cells[:, 0], seg.cells[:, 1]], BAND_TOP_PERCENTILE))
    if not any(abs(high - t) <= HEIGHT_STEP_M for g, t in higher if any(g is h for h in hugged)):
        return None
    return (f"its top spreads over {spread * 1000:.0f} mm of height (a flat top spreads under "
            f"{FLAT_TOP_SPREAD_M * 1000:.0f} mm) up to the top of a higher segment it lies along")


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


def overlapping_pairs(segs: list[Segment], fits: dict, regions: dict, tv: TopView) -> list[tuple[int, int]]:
    """Pairs ``(a, b)`` of fitted segment ids (``a`` the smaller region) whose tops are within
    ``HEIGHT_STEP_M / 2``, median colours within ``GROW_COLOR_DE`` (any colours when the footprints'
    IoU is ``SAME_PLACE_IOU`` or more) and fitted footprints overlap by more than
    ``OVERLAP_JOIN_M2``, largest overlaps first: candidates for one object
    (:func:`join_overlapping` keeps a join only when the union fits)."""
    live = [s for s in segs if s.id in fits and regions.get(s.id) is not None]
    col = {s.id: np.median(tv.lab[s.cells[:, 0], s.cells[:, 1]], axis=0) for s in live}
    fps = {s.id: footprint_at(fits[s.id].shape, fits[s.id].pose) for s in live}
    out = []
    for i, a in enumerate(live):
        for b in live[i + 1:]:
            if abs(a.top_m - b.top_m) >= HEIGHT_STEP_M / 2 or not shapely.intersects(fps[a.id], fps[b.id]):
                continue
            area = fps[a.id].intersection(fps[b.id]).area
            same_place = area >= SAME_PLACE_IOU * fps[a.id].union(fps[b.id]).area
            if not same_place and float(colour_distance(col[a.id], col[b.id])) >= GROW_COLOR_DE:
                continue
            if area > OVERLAP_JOIN_M2:
                small, big = (a.id, b.id) if regions[a.id].area <= regions[b.id].area else (b.id, a.id)
                out.append((area, small, big))
    return [(x, y) for _, x, y in sorted(out, key=lambda t: -t[0])]


def join_overlapping(segs: list[Segment], fits: dict, regions: dict, tv: TopView, fit_segment,
                     cells_polygon) -> list[Segment]:
    """Join each pair of :func:`overlapping_pairs` whose union, refitted by ``fit_segment``, fits
    by ``OVERLAP_JOIN_MIN_IOU`` and within ``OVERLAP_JOIN_IOU_SLACK`` of the worse piece; other
    pairs stay apart. ``fits`` and ``regions`` are updated; the new list of segments is returned
    (arguments as :func:`join_same_level`)."""
    live = {s.id: s for s in segs if s.id in fits}
    for a, b in overlapping_pairs(list(live.values()), fits, regions, tv):
        if a not in live or b not in live:
            continue
        join_if_it_fits(live, fits, regions, b, a, tv, fit_segment, cells_polygon,
                        min_iou=OVERLAP_JOIN_MIN_IOU, slack=OVERLAP_JOIN_IOU_SLACK)
    return [live.get(s.id, s) for s in segs if s.id in live or s.id not in fits]


def join_if_it_fits(live: dict, fits: dict, regions: dict, keep: int, drop: int, tv: TopView, fit_segment,
                    cells_polygon, *, min_iou: float, slack: float, hull: bool = False) -> bool:
    """Join segment ``drop`` into ``keep`` (the union keeps ``keep``'s id) when the union, refitted by
    ``fit_segment``, fits by ``min_iou`` and within ``slack`` of the worse of the two pieces; ``live``,
    ``fits`` and ``regions`` (by segment id) are updated in place, and nothing changes otherwise.
    ``hull``: the union's region is its convex hull (the gap between the pieces is unseen: unknown,
    not empty). Returns whether the pieces were joined."""
    sk, sd = live[keep], live[drop]
    cells = np.r_[sk.cells, sd.cells]
    joined = Segment(id=keep, pixels=np.r_[sk.pixels, sd.pixels], cells=cells,
                     top_m=float(np.median(tv.height[cells[:, 0], cells[:, 1]])))
    old_region = regions[keep]
    region = cells_polygon(cells, tv)
    regions[keep] = region.convex_hull if hull else region
    fit = fit_segment(joined)
    if fit is None or fit.iou < max(min_iou, min(fits[keep].iou, fits[drop].iou) - slack):
        regions[keep] = old_region
        return False
    fits[keep] = fit
    live[keep] = joined
    del live[drop], fits[drop]
    return True


__all__ = ["FLAT_TOP_SPREAD_M", "MIN_OBJECT_AREA_M2", "MIN_OBJECT_WIDTH_M", "footprint_width_m", "join_if_it_fits", "join_overlapping",
           "join_same_level", "overlapping_pairs", "same_level_pairs", "too_little", "top_spread_m",
           "wall_band"]
