"""``perceive``: an RGB-D frame and its camera in, an ``lgmcts.scene/1`` scene out.

Steps (each in its own module):

1. :mod:`~lgmcts.perception.tabletop` (with :mod:`~lgmcts.perception.cloud`): back-project
   the depth image to world points; fit the table plane (RANSAC); the workspace is the table
   top's extent (or the one given), and the camera must see all of it; heights above the table.
2. :mod:`~lgmcts.perception.segment`: object pixels (above the table, inside the workspace) in
   a top-view height map; one segment per instance mask, or per height/colour plateau.
   A plateau that no shape fits well and that falls apart where it is narrowest is split
   (two touching objects of one colour and height) when every piece fits well, unless a
   higher segment may cover part of it (then its pieces are one object seen around that one).
3. Supports and heights: a segment whose centre lies over a lower segment's footprint (or,
   failing that, whose footprint overlaps a lower one's by ``SUPPORT_MIN_SHARE`` of its area)
   rests on it (``on``); its height is its top minus the support's top. Solids do not
   interpenetrate: an object whose fitted footprint overlaps a lower one's by more than
   ``SEPARATE_MAX_M2`` lies on it, so a middle member fitted off centre (seen only around what is
   on it) is the support rather than the one below it, and an object seen on the table whose side
   walls end at the top of a lower one it overlaps (within ``WALL_REST_TOL_M``) rests on that one;
   the support is then refitted as a stack's lower member.
   An object whose side walls end well above what it rests on (the table or its support: the
   ``WALL_BASE_PERCENTILE`` of its wall readings lies more than ``SHORT_GAP_M`` above it for
   objects up to ``SHORT_TOP_M`` tall, else more than ``HIDDEN_GAP_M`` above that percentile
   of walls reaching down to it) and overlapping no lower object that reaches up there stands on something the
   camera cannot see, fully hidden under it: no camera sees it from there, so it is not in the scene (its top height
   and a bound on its footprint are all that is known: no shape, colour or name, so it is not reported as an
   object); ``hidden_under`` and a warning name the object on top
   (move it aside and look again: :mod:`lgmcts.bench.perceived` does).
4. :mod:`~lgmcts.perception.fit`: box / cylinder / prism footprint with yaw and size; parts
   covered by objects on top count as unknown. A segment's readings within
   ``LOWER_SURFACE_TOL_M`` of the top of a lower segment next to it, more than
   ``LOWER_SURFACE_MIN_STEP_M`` below its own top, are left out of its fit: the top-view cells
   of its walls also hold readings of the surface it stands on (a box on a plate took the
   plate's top beside it and came out 5 mm too long; a hexagon on a hexagon turned 10 degrees
   towards the lower one's readings beside it).
5. :mod:`~lgmcts.perception.naming`: colour in CIELAB against the palette; a name from the
   labels (``{"<mask id>": "bowl"}``) or from the shape and size.

Objects are numbered 0, 1, ... in the order of their segments; with masks, mask id ``k`` becomes
object id ``k - 1`` (our renders write object id + 1). A segment that no model fits is left
out and named in ``warnings``: perception never invents an object.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import cv2
import numpy as np
import shapely
from shapely.geometry import Point, Polygon

from lgmcts.errors import PerceptionError
from lgmcts.perception.camera import CameraSpec
from lgmcts.perception.cloud import Plane
from lgmcts.perception.evidence import (FLAT_TOP_SPREAD_M, join_if_it_fits, join_overlapping, join_same_level, too_little,
                                        top_spread_m, wall_band)
from lgmcts.perception.fit import FootprintFit, fit_footprint
from lgmcts.perception.naming import box_has_name, color_name, color_rival, shape_name
from lgmcts.perception.segment import (CELL_M, COLOR_EDGE_DE, HEIGHT_STEP_M, L_WEIGHT, MIN_OBJECT_HEIGHT_M, Segment, TopView, centre_hole, lab_image, merge_fragments,
                                       object_pixels, plateaus, segments_from_masks, segments_from_plateaus, shadow_split_pairs,
                                       split_segment, top_view)
from lgmcts.perception.stacks import REST_SHARE, WALL_REST_TOL_M, fit_lower, resting_on, resting_place, rim_of, supports_under
from lgmcts.perception.tabletop import find_table_top, table_workspace, unseen_cells
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Box, Cylinder, Prism

TOP_FACE_TOL_M = 0.004  # pixels this close to the top height are the top face (colour)
FACE_FIT_TOL_M = 0.0025  # ... and this close, its top face for the phase of a regular outline's corners
SUPPORT_REACH_M = 0.003  # a stacked centre may lie this far outside its support's fitted footprint
SUPPORT_MIN_SHARE = 0.3  # ... or the object's footprint overlaps its support's by this share of its area
SATURATED = 254.0  # of 255: a channel whose top-face median is this high was clipped by the camera
# (the median of a clipped channel is 255; of an unclipped one at 250-253 under the 2.5-sigma
# noise, its value; see _balanced_lab for what a clipped channel is taken to be)
LOCAL_TABLE_PX = 25  # the table within this many pixels of an object sets its light
TABLE_REFERENCE_RGB = (226.0, 204.0, 166.0)  # our table top under the model's lights (median of a clean render)
COVER_REACH_M = 0.006  # higher segments this close to a segment may hide part of it
SPLIT_BELOW_IOU = 0.8  # a worse fit may be two touching objects of one colour and height
SPLIT_MIN_PART_IOU = 0.8
SEPARATE_MAX_M2 = 60e-6  # smaller overlaps of fitted footprints are fit errors, pushed apart
SEPARATE_STEPS_M = (0.0005, 0.001, 0.0015, 0.002, 0.003)
WALL_BAND_M = 0.0025  # readings this close to an object's outline are its side walls
WALL_BASE_PERCENTILE = 10
MIN_WALL_PIXELS = 15
HIDDEN_MAX_TOP_M = 0.06  # objects whose top is higher are not checked
SHORT_TOP_M, SHORT_GAP_M = 0.04, 0.004  # objects up to 40 mm tall: walls ending 4 mm above their rest
HIDDEN_GAP_M = 0.002  # taller objects: walls ending this far above the percentile of walls reaching their rest
UNSEEN_REACH_M = 0.03  # cells with no reading this close to a segment may hide part of it
SHADOW_JOIN_MIN_IOU = 0.85  # pieces seen apart behind a taller object are one object if they fit one this well
SHADOW_JOIN_IOU_SLACK = 0.02  # ... and at most this much worse than the worse piece (the union has more outline)
LOWER_SURFACE_TOL_M = 0.003  # a segment's readings this close to the top of a lower one next to it are that one's
LOWER_SURFACE_MIN_STEP_M = 0.012  # ... when it rises this far above it: a kitting part (18 mm) on another took
# the lower top's readings in its wall cells, up to a cell (2.5 mm) outside its edge, and turned towards them
WALL_SPLIT_GAP_M = 0.003  # wall readings this close to half an object's height are in neither band
RIM_MIN_IOU = 0.8  # a rim fitted with what rests on it filled in must fit this well ...
RIM_HOLDS_SHARE = 0.9  # ... and hold this share of what rests on it
RIM_PREFERRED_BELOW_IOU = 0.8  # a segment beside higher ones fitted alone worse than this is tried as their
# support's rim (a 37 mm disc's 4 mm crescent in front of the 29 mm disc on it fitted alone a 25 mm polygon, 0.77)
SPARSE_RETRY_FACTOR = 1.25  # a segment no model fits is fitted again at its rows' spacing along the view, this
# much wider for the readings noise drops (dev seed 104 scene 35: a far 21 mm ring fits from 1.2 to 1.6 times)
MIN_VIEW_ELEVATION_SIN = 0.3  # (the sine of the view's elevation is taken no lower: a 3.3 times wider spacing)


@dataclass(frozen=True)
class PerceivedObject:
    """How one object was perceived.

    Attributes:
        object_id: id in the perceived scene.
        segment_id: the mask id (masks given) or plateau number.
        kind: the fitted model ("box", "cylinder", "star", "polygon", ...).
        iou: fit quality (IoU with the observed region).
        top_m: top height above the table (m).
        n_pixels: image pixels of the object.
        alternatives: other names the view could not rule out (the scene names the likelier:
            ``("flower",)`` for an object named "star" whose outline fits a flower within the
            noise of this view; ``("disc",)`` for a hexagon whose corners are in doubt); empty
            when the name is clear. A caller whose instruction names one of them should look
            again (:mod:`lgmcts.bench.perceived` does) or ask, rather than trust the name.
    """

    object_id: int
    segment_id: int
    kind: str
    iou: float
    top_m: float
    n_pixels: int
    alternatives: tuple[str, ...] = ()


@dataclass(frozen=True)
class PerceptionResult:
    """The perceived scene and how it was obtained.

    Attributes:
        scene: the scene (workspace from the table or as given).
        objects: one :class:`PerceivedObject` per scene object.
        warnings: segments left out and why (by mask id / segment number).
        plane: the fitted table plane.
        time_s: wall time of :func:`perceive`.
        debug: arrays for the debug pictures (top view, segment labels per pixel).
        hidden_under: ids of objects resting on something the camera cannot see (their side walls
            end well above the table or their support: see :func:`wall_base_m`); the scene
            lacks what is under them, and ``warnings`` says so.
    """

    scene: Scene
    objects: tuple[PerceivedObject, ...]
    warnings: tuple[str, ...]
    plane: Plane
    time_s: float
    debug: dict = field(default_factory=dict, repr=False, compare=False)
    hidden_under: tuple[int, ...] = ()


def check_inputs(rgb: np.ndarray, depth_m: np.ndarray, cam: CameraSpec, masks: np.ndarray | None = None) -> None:
    """Raise :class:`PerceptionError` when the images do not match each other or the camera."""
    want = (cam.height_px, cam.width_px)
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise PerceptionError(f"the colour image has shape {rgb.shape}, expected (height, width, 3).",
                              remedy="Give an RGB image (PNG or JPEG, 8 bits per channel).")
    if rgb.shape[:2] != want:
        raise PerceptionError(f"the colour image is {rgb.shape[1]}x{rgb.shape[0]} but the camera file says "
                              f"{want[1]}x{want[0]}.", remedy="Use the camera file of the sensor and resolution "
                                                              "that took the image.")
    if depth_m.ndim != 2 or depth_m.shape != want:
        raise PerceptionError(f"the depth image has shape {depth_m.shape}, expected {want} (height, width) as in "
                              "the camera file.", remedy="Give the depth registered to the colour image, same size.")
    if masks is not None and masks.shape != want:
        raise PerceptionError(f"the mask image has shape {masks.shape}, expected {want}.",
                              remedy="Give one instance-id image (0 = background) of the colour image's size.")
    sub = depth_m[::4, ::4]  # the units check needs no more
    finite = sub[np.isfinite(sub) & (sub > 0)]
    if finite.size and float(np.median(finite)) > 20.0:
        raise PerceptionError(f"the depth readings have a median of {float(np.median(finite)):.0f}; depth must be "
                              "in metres.", remedy="Convert the depth to metres (e.g. divide millimetres by 1000).")


def _cells_polygon(cells: np.ndarray, tv: TopView) -> Polygon | None:
    """The region of top-view cells as a polygon (world frame)."""
    if len(cells) == 0:
        return None
    r0, c0 = cells.min(axis=0)
    img = np.zeros((cells[:, 0].max() - r0 + 3, cells[:, 1].max() - c0 + 3), np.uint8)
    img[cells[:, 0] - r0 + 1, cells[:, 1] - c0 + 1] = 255
    contours, _ = cv2.findContours(img, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    polys = []
    for c in contours:
        pts = c[:, 0, :].astype(np.float64)
        if len(pts) < 3:
            continue
        xy = np.c_[tv.x0 + (pts[:, 0] + c0 - 1 + 0.5) * CELL_M, tv.y0 + (pts[:, 1] + r0 - 1 + 0.5) * CELL_M]
        p = shapely.make_valid(Polygon(xy).buffer(CELL_M / 2, join_style="mitre"))
        if not p.is_empty:
            polys.append(p)
    return shapely.union_all(polys) if polys else None


def perceive(rgb: np.ndarray, depth_m: np.ndarray, cam: CameraSpec, *, masks: np.ndarray | None = None,
             labels: dict | None = None, workspace: Workspace | None = None, seed: int = 0) -> PerceptionResult:
    """Perceive the scene in one registered RGB-D frame.

    Args:
        rgb: (h, w, 3) uint8 colour image.
        depth_m: (h, w) depth in metres (camera-frame z), 0 or NaN where there is no reading.
        cam: the camera (intrinsics and ``world_from_camera`` pose).
        masks: optional (h, w) integer instance ids (0 = background) from a 2-D segmenter.
        labels: optional ``{mask id (str or int): name}`` (e.g. from an open-vocabulary detector).
        workspace: the workspace; None: the table top's extent.
        seed: seed of the RANSAC plane fit.

    Raises:
        PerceptionError: mismatched images, no table in view, or a workspace the camera does not see.
    """
    t0 = time.perf_counter()
    depth_m = np.asarray(depth_m, dtype=np.float32)
    check_inputs(rgb, depth_m, cam, masks)
    table = find_table_top(depth_m, cam, workspace=workspace, seed=seed)
    points, valid, plane, heights, table_px = table.points, table.valid, table.plane, table.heights, table.table_px
    workspace = table.workspace
    lab = lab_image(rgb)
    obj_mask = object_pixels(points, heights, workspace)
    tv = top_view(points, heights, lab, obj_mask, workspace)
    warnings: list[str] = []
    if masks is not None:
        segs, empty = segments_from_masks(np.asarray(masks).astype(np.int64), tv, obj_mask)
        warnings += [f"mask {m}: no depth readings above the table; left out" for m in empty]
        cell_labels = np.zeros(tv.height.shape, np.int32)
        for s in segs:
            cell_labels[s.cells[:, 0], s.cells[:, 1]] = s.id
    else:
        cell_labels = merge_fragments(plateaus(tv), tv)
        unseen_rc = unseen_cells(points, valid, tv.height.shape, tv.x0, tv.y0, CELL_M)
        unseen_img = np.zeros(tv.height.shape, bool)
        unseen_img[unseen_rc[:, 0], unseen_rc[:, 1]] = True
        segs = segments_from_plateaus(cell_labels, tv, points, obj_mask, unseen_img)
        cell_labels = np.zeros(tv.height.shape, np.int32)
        for s in segs:
            cell_labels[s.cells[:, 0], s.cells[:, 1]] = s.id
    regions = {s.id: _cells_polygon(s.cells, tv) for s in segs}
    if masks is not None:
        unseen_rc = unseen_cells(points, valid, tv.height.shape, tv.x0, tv.y0, CELL_M)
    unseen = _cells_polygon(unseen_rc, tv)
    flat_pts = points.reshape(-1, 3)
    flat_h = heights.ravel()
    flat_depth = depth_m.ravel()
    fits: dict[int, FootprintFit] = {}

    def near(a, b) -> bool:
        """Are regions ``a`` and ``b`` within ``COVER_REACH_M`` (bounds first: most pairs are far apart)?"""
        if a is None or b is None:
            return False
        ax0, ay0, ax1, ay1 = a.bounds
        bx0, by0, bx1, by1 = b.bounds
        if ax0 > bx1 + COVER_REACH_M or bx0 > ax1 + COVER_REACH_M or ay0 > by1 + COVER_REACH_M \
                or by0 > ay1 + COVER_REACH_M:
            return False
        return a.distance(b) < COVER_REACH_M

    def covering(s: Segment) -> list:
        """Regions of higher segments that may hide part of ``s``."""
        return [regions[o.id] for o in segs if o.top_m > s.top_m + HEIGHT_STEP_M and near(regions[o.id], regions[s.id])]

    def higher(s: Segment) -> list:
        return [regions[o.id] for o in segs if o.top_m > s.top_m + HEIGHT_STEP_M and regions[o.id] is not None]

    def lower_tops(s: Segment) -> list[float]:
        """Tops of the segments next to ``s`` more than ``LOWER_SURFACE_MIN_STEP_M`` lower (what
        it may rest on or stand beside)."""
        return [o.top_m for o in segs if o.top_m < s.top_m - LOWER_SURFACE_MIN_STEP_M
                and near(regions[o.id], regions[s.id])]

    def fit_segment(s: Segment, rests=None) -> FootprintFit | None:
        """The fit of segment ``s``; ``rests``: a geometry known to rest on it (a lower member's upper)."""
        covered = covering(s)
        h_s = flat_h[s.pixels]
        keep = h_s < s.top_m + 2 * HEIGHT_STEP_M
        for top in lower_tops(s):  # readings of a lower surface in the cells of this one's tall walls
            keep &= np.abs(h_s - top) >= LOWER_SURFACE_TOL_M
        px = s.pixels[keep]
        spacing = float(np.median(flat_depth[px])) / cam.fx if len(px) else 0.002
        covered = shapely.union_all(covered) if covered else None
        unknown = covered
        if unseen is not None and regions[s.id] is not None:
            near = unseen.intersection(regions[s.id].buffer(UNSEEN_REACH_M))
            unknown = near if covered is None else shapely.union(covered, near)
        if s.rim_only:  # no object of its own: at most the rim of a support
            return fit_rim(s, flat_pts[px, :2], spacing, unknown) if covered is not None and len(px) >= 10 else None
        upper = resting_on(flat_pts[px, :2], higher(s), COVER_REACH_M) if covered is not None and len(px) >= 10 else []
        if rests is not None and len(px) >= 10:
            upper = [rests]
        if upper:  # a lower member of a stack: what rests on it is its own, the shadow behind unknown
            upper = shapely.union_all(upper)
            if unseen is not None:
                unknown = shapely.union(unknown, unseen.intersection(upper.buffer(UNSEEN_REACH_M)))
            return fit_lower(flat_pts[px, :2], spacing_m=spacing, upper=upper, unknown=unknown)
        face_xy = flat_pts[px[np.abs(flat_h[px] - s.top_m) < FACE_FIT_TOL_M], :2]
        fit = fit_footprint(flat_pts[px, :2], spacing_m=spacing, unknown=unknown,
                            covered=covered, face_xy=face_xy) if len(px) >= 10 else None
        if fit is None and len(px) >= 10:  # rows far apart on a far top: its region at their spacing
            sparse = SPARSE_RETRY_FACTOR * along_view_spacing_m(flat_pts[px], cam, spacing)
            fit = fit_footprint(flat_pts[px, :2], spacing_m=sparse, unknown=unknown, covered=covered, face_xy=face_xy)
        if (fit is None or fit.iou < RIM_PREFERRED_BELOW_IOU) and covered is not None and len(px) >= 10:
            # fitted alone poorly or not at all beside higher ones: the rim of their support, if it fits as one
            fit = fit_rim(s, flat_pts[px, :2], spacing, unknown) or fit
        return fit

    def fit_rim(s: Segment, xy: np.ndarray, spacing: float, unknown) -> FootprintFit | None:
        """A segment too little to fit alone that hugs higher ones (``stacks.rim_of``): the rim
        of their support, fitted with them filled in (``fit_lower``); kept only when it fits
        (``RIM_MIN_IOU``) and holds ``RIM_HOLDS_SHARE`` of what rests on it. Its top must be flat
        (``evidence.top_spread_m`` within ``FLAT_TOP_SPREAD_M``): a band of wall readings along the
        edge of what is higher also hugs it."""
        if top_spread_m(s, tv) > FLAT_TOP_SPREAD_M:
            return None
        hugged = rim_of(regions[s.id], [regions[o.id] for o in segs if o.top_m > s.top_m + HEIGHT_STEP_M
                                         and near(regions[o.id], regions[s.id])])
        if not hugged:
            return None
        # with what rests on them in turn (a box on the plate: the plate's region is a ring around it)
        hull = shapely.union_all(hugged).convex_hull
        upper = shapely.union_all(hugged + [g for g in higher(s) if g.intersection(hull).area >= REST_SHARE * g.area])
        upper = upper.convex_hull
        if unseen is not None:
            unknown = shapely.union(unknown, unseen.intersection(upper.buffer(UNSEEN_REACH_M)))
        fit = fit_lower(xy, spacing_m=spacing, upper=upper, unknown=unknown)
        if fit is None or fit.iou < RIM_MIN_IOU:
            return None
        if _footprint(fit).intersection(upper).area < RIM_HOLDS_SHARE * upper.area:
            return None
        return fit

    for s in list(segs):
        fit = fit_segment(s)
        # (the pieces of an object seen around one on top of it are one object: not split)
        if masks is None and (fit is None or fit.iou < SPLIT_BELOW_IOU) and not covering(s):
            parts = split_segment(s, tv, flat_pts, first_id=max(x.id for x in segs) + 1)
            if parts:
                for p in parts:
                    regions[p.id] = _cells_polygon(p.cells, tv)
                part_fits = [fit_segment(p) for p in parts]
                if all(f is not None and f.iou >= SPLIT_MIN_PART_IOU for f in part_fits) and \
                        (fit is None or min(f.iou for f in part_fits) > fit.iou):
                    segs = [x for x in segs if x.id != s.id] + parts
                    fits.update({p.id: f for p, f in zip(parts, part_fits)})
                    continue
        if fit is None:
            warnings.append(f"{'mask' if masks is not None else 'segment'} {s.id}: no box, cylinder or prism fits "
                            f"its {len(s.pixels)} pixel(s); left out")
            continue
        fits[s.id] = fit
    if masks is None:  # one object cut in two by the shadow of a taller one in front of it
        segs = _join_shadow_split(segs, fits, regions, tv, unseen_rc, fit_segment, _cells_polygon)
        segs = join_same_level(segs, fits, regions, tv, fit_segment, _cells_polygon, reach_m=COVER_REACH_M)
        segs = join_overlapping(segs, fits, regions, tv, fit_segment, _cells_polygon)
    for s in segs:  # minimum evidence: a footprint too thin or too small for any object is none
        if s.id in fits and (why := too_little(fits[s.id])) is not None:
            warnings.append(f"{'mask' if masks is not None else 'segment'} {s.id}: {why}: too little evidence of "
                            f"an object in its {len(s.pixels)} pixel(s); left out")
            del fits[s.id]
    if masks is None:  # a band of wall readings along a higher object is none
        for s in segs:
            if s.id in fits and (why := wall_band(s, tv, regions[s.id], [(regions[o.id], o.top_m) for o in segs
                                                  if o.id in fits and o.top_m > s.top_m + HEIGHT_STEP_M
                                                  and near(regions[o.id], regions[s.id])])):
                warnings.append(f"segment {s.id}: {why}: the side wall of that one, not an object; left out")
                del fits[s.id]
    # supports: the highest lower object whose footprint holds this one's centre
    order = sorted(fits, key=lambda i: next(s.top_m for s in segs if s.id == i))
    top = {s.id: s.top_m for s in segs}
    support: dict[int, int | None] = {}
    footprints = {j: _footprint(fits[j]) for j in order}  # each footprint made and buffered once, not per pair
    reach = {j: fp.buffer(SUPPORT_REACH_M) for j, fp in footprints.items()}
    skipped = []  # (object, the middle member it rests on, found by overlap)
    for i in order:
        c = Point(fits[i].pose.x, fits[i].pose.y)
        below = [j for j in order if top[j] < top[i] - HEIGHT_STEP_M
                 and reach[j].contains(c)]
        if not below:  # a centre just off a poorly fitted support: the lower object it overlaps most
            fp = footprints[i]
            share = {j: fp.intersection(footprints[j]).area / max(fp.area, 1e-12) for j in order
                     if top[j] < top[i] - HEIGHT_STEP_M}
            below = [j for j in share if share[j] >= SUPPORT_MIN_SHARE]
        support[i] = max(below, key=lambda j: top[j]) if below else None
        above_support_m = top[support[i]] + HEIGHT_STEP_M + WALL_REST_TOL_M if support[i] is not None else None
        if above_support_m is not None and (j := resting_place(i, above_support_m, order, top, footprints,
                                                                SEPARATE_MAX_M2)) is not None and top[j] > top[support[i]]:
            support[i] = j  # a middle member overlapping it (fitted off centre) lies between it and the one found
            skipped.append((i, j))

    def refit_under(i: int, j: int) -> None:
        """Refit ``j`` as the lower member that ``i`` (and what rests on ``i``) rests on, when the
        refit holds ``i``'s centre."""
        above_i = [k for k in order if k == i or i in supports_under(k, support)]
        rests = shapely.union_all([regions[k] for k in above_i if regions[k] is not None])
        refit = fit_segment(next(x for x in segs if x.id == j), rests=rests)
        if refit is not None and _footprint(refit).buffer(SUPPORT_REACH_M).contains(Point(fits[i].pose.x, fits[i].pose.y)):
            fits[j] = refit
            footprints[j] = _footprint(refit)

    for i, j in skipped:
        refit_under(i, j)
    # an object whose walls end well above what it was seen to rest on: something hidden under it
    hidden_under = []
    obj_px = np.flatnonzero(obj_mask.ravel())
    in_segment = np.zeros(obj_mask.size, bool)
    for x in segs:
        in_segment[x.pixels] = True
    loose_px = obj_px[~in_segment[obj_px]]  # e.g. the lowest wall readings of a tall object, cut off its plateau
    two_tone = []  # (object, colour distance): walls of two colours, one object on another hidden under it
    for i in order:
        if top[i] > HIDDEN_MAX_TOP_M:  # tall walls are seen too sparsely near the table to tell
            continue
        seg_i = next(x for x in segs if x.id == i)
        walls = wall_base_m(seg_i, fits[i], np.concatenate([seg_i.pixels, loose_px]), flat_pts, flat_h)
        rests_m = top[support[i]] if support[i] is not None else MIN_OBJECT_HEIGHT_M
        # low objects: walls reach rests_m; taller ones: their percentile lies that far up the span
        if top[i] <= SHORT_TOP_M:
            limit_m = rests_m + SHORT_GAP_M
        else:
            limit_m = rests_m + WALL_BASE_PERCENTILE / 100 * (top[i] - rests_m) + HIDDEN_GAP_M
        if walls is not None and walls > limit_m and support[i] is None and \
                (j := resting_place(i, walls, order, top, footprints, SEPARATE_MAX_M2)) is not None:
            # walls ending at the top of a lower object under it: it rests on that one, seen only around
            # it (a crescent in front, fitted alone off centre): refitted as a stack's lower member
            support[i] = j
            refit_under(i, j)
            continue
        if walls is not None and walls > limit_m:
            hidden_under.append((i, walls))
        elif support[i] is None and (step := wall_colour_step(seg_i, flat_h, lab.reshape(-1, 3))) is not None:
            two_tone.append((i, step))
    id_of = {sid: (sid - 1 if masks is not None else k) for k, sid in enumerate(order)}
    if masks is None:
        id_of = {sid: k for k, sid in enumerate(sorted(fits))}
    objects, infos = [], []
    for sid in sorted(fits):
        s = next(s for s in segs if s.id == sid)
        f = fits[sid]
        base = top[support[sid]] if support[sid] is not None else 0.0
        height = max(top[sid] - base, 1e-3)
        shape = _with_height(f.shape, height)
        face = s.pixels[np.abs(flat_h[s.pixels] - s.top_m) < TOP_FACE_TOL_M]
        lab_i, light_i = _balanced_lab(rgb, face if len(face) else s.pixels, table_px)
        colour = color_name(lab_i, light=light_i)
        if (rival := color_rival(lab_i, light=light_i)) is not None:
            warnings.append(f"object {id_of[sid]}: {colour} or {rival[0]}: the two colours lie within the noise of "
                            f"the light estimate here ({rival[1]:.1f} apart in CIELAB); named the nearer")
        label = None
        if labels:
            label = labels.get(str(sid), labels.get(sid))
        hole = centre_hole(tv, f.pose.x, f.pose.y, top[sid]) if f.kind == "cylinder" or f.round_outline else False
        carries = any(v == sid for v in support.values())  # the shadow of what rests on it is no hole
        if hole and f.kind != "cylinder" and not carries:  # no catalogue outline has a hole: a ring whose edge looked cornered
            f = fits[sid] = f.as_cylinder()
            shape = _with_height(f.shape, height)
        if f.kind == "box" and f.outline is not None and not box_has_name(shape):  # a flat oblong box: an outline
            f = fits[sid] = f.outline
            shape = _with_height(f.shape, height)
        alternatives = tuple(k if k != "cylinder" else  # the circle fitted to the same points, named by its size
                             shape_name(Cylinder(f.circle_m[2] if f.circle_m else f.shape.radius, height), hole=bool(hole))
                             for k in f.ambiguous)
        if f.ambiguous:
            warnings.append(f"object {id_of[sid]}: {'a disc' if f.kind == 'cylinder' else f.kind} or "
                            f"{'a disc' if f.ambiguous[0] == 'cylinder' else f.ambiguous[0]}: the outlines "
                            "fit within the noise of this view; named the likelier")
        if hole is None:
            alternatives += ("ring",)  # a disc as far as can be seen
            warnings.append(f"object {id_of[sid]}: its centre is covered, so whether it has a hole (ring or disc) "
                            "cannot be seen")
        name = str(label) if label else (f.kind if f.kind not in ("box", "cylinder", "polygon")
                                         else shape_name(shape, hole=bool(hole)))
        on = id_of[support[sid]] if support[sid] is not None else None
        objects.append(SceneObject(id_of[sid], name, colour, shape, f.pose, on))
        infos.append(PerceivedObject(id_of[sid], sid, f.kind, round(f.iou, 4), round(top[sid], 4), len(s.pixels),
                                     () if label else tuple(a for a in alternatives if a != name)))
    scene = Scene(workspace, tuple(objects))
    for i, walls in hidden_under:
        warnings.append(f"object {id_of[i]} ({scene.obj(id_of[i]).describe()}): its walls end {walls * 1000:.0f} mm "
                        "above the table, so it rests on something the camera cannot see (an object hidden under "
                        "it); the scene lacks that object - move this one aside and look again")
    for i, de in two_tone:
        warnings.append(f"object {id_of[i]} ({scene.obj(id_of[i]).describe()}): the lower part of its walls has "
                        f"another colour (CIELAB distance {de:.0f}), so it rests on an object it almost hides; "
                        "the scene lacks that object - move this one aside and look again")
    hidden_under += [(i, 0.0) for i, _ in two_tone]
    from lgmcts.scene.geometry import find_overlaps

    scene = _separate(scene, warnings)
    for a, b, area in find_overlaps(scene):
        if scene.obj(a).on is None and scene.obj(b).on is None:  # load_scene would refuse the file
            warnings.append(f"objects {a} and {b} overlap by {area * 1e6:.0f} mm^2 on the table (a stack seen as "
                            "two loose objects?); the scene will not load until one is fixed")
    pixel_labels = np.zeros(depth_m.size, np.int32)
    for s in segs:
        if s.id in fits:
            pixel_labels[s.pixels] = id_of[s.id] + 1
    debug = {"top_view": tv, "pixel_labels": pixel_labels.reshape(depth_m.shape), "rgb": rgb}
    return PerceptionResult(scene, tuple(infos), tuple(warnings), plane, time.perf_counter() - t0, debug,
                            hidden_under=tuple(sorted(id_of[i] for i, _ in hidden_under)))


def _join_shadow_split(segs, fits, regions, tv, unseen_rc, fit_segment, cells_polygon):
    """Join pairs of :func:`~lgmcts.perception.segment.shadow_split_pairs` whose union fits one
    shape about as well as the worse of the two pieces (within ``SHADOW_JOIN_IOU_SLACK``: a far
    spoon's two pieces fit 0.922 and 0.932, their union 0.918) and by ``SHADOW_JOIN_MIN_IOU`` at
    least, the gap between them unknown: the pieces of one object seen on both sides of a
    taller one in front. ``fits`` and ``regions`` are updated; the new list of segments is
    returned."""
    unseen = np.zeros(tv.height.shape, bool)
    unseen[unseen_rc[:, 0], unseen_rc[:, 1]] = True
    live = {s.id: s for s in segs if s.id in fits}
    for a, b in shadow_split_pairs(list(live.values()), tv, unseen):
        if a not in live or b not in live:
            continue
        join_if_it_fits(live, fits, regions, a, b, tv, fit_segment, cells_polygon,  # the unseen gap: unknown
                        min_iou=SHADOW_JOIN_MIN_IOU, slack=SHADOW_JOIN_IOU_SLACK, hull=True)
    return [live.get(s.id, s) for s in segs if s.id in live or s.id not in fits]


def _balanced_lab(rgb: np.ndarray, pixels: np.ndarray, table_px: np.ndarray) -> tuple[np.ndarray, float]:
    """Median CIELAB of ``pixels`` after dividing out the light: the table around the object,
    against ``TABLE_REFERENCE_RGB``, gives a gain per channel (colour constancy from a reference
    surface: brighter or warmer light, and the light's fall-off across the table, cancel); and
    the local light relative to the whole table's (the place's brightness, for
    :func:`lgmcts.perception.naming.palette`)."""
    h, w = table_px.shape
    rows, cols = np.divmod(pixels, w)
    r0, r1 = max(0, rows.min() - LOCAL_TABLE_PX), min(h, rows.max() + LOCAL_TABLE_PX + 1)
    c0, c1 = max(0, cols.min() - LOCAL_TABLE_PX), min(w, cols.max() + LOCAL_TABLE_PX + 1)
    local = table_px[r0:r1, c0:c1]
    ref = rgb[r0:r1, c0:c1][local] if local.sum() >= 50 else rgb[table_px]
    gain = np.ones(3) if len(ref) == 0 else np.median(ref, axis=0) / np.asarray(TABLE_REFERENCE_RGB)
    px = rgb.reshape(-1, 3)[pixels].astype(np.float32)
    raw = np.median(px, axis=0)
    gain = np.maximum(gain, 0.2)
    clipped = raw >= SATURATED
    balanced = raw / gain
    if clipped.all():  # brighter than the camera can tell in every channel: full scale
        balanced = np.full(3, 255.0)
    elif clipped.any():
        # a clipped channel was at least 255 / gain bright, and (a near-white object, clipped where
        # the light is bright) no less than the brightest unclipped one: keeping it at 255 beside
        # channels divided by a gain > 1 tinted white objects blue, and named them silver
        balanced[clipped] = np.maximum(255.0 / gain[clipped], balanced[~clipped].max())
    balanced = np.clip(balanced, 0, 255)
    whole = rgb[table_px]
    light = 1.0 if len(ref) == 0 or len(whole) == 0 else float(np.mean(np.median(ref, axis=0) / np.median(whole, axis=0)))
    return lab_image(balanced.reshape(1, 1, 3).astype(np.uint8))[0, 0], light


def along_view_spacing_m(xyz: np.ndarray, cam: CameraSpec, spacing_m: float) -> float:
    """The spacing (m) of the samples on a flat top at the points ``xyz`` (N, 3, world) along the
    view: ``spacing_m`` (the pixel spacing at their depth) over the sine of the view ray's
    elevation there (a top seen at 50 degrees has its rows 1.3 times farther apart than its
    columns). Far small objects, whose few rows the raster of
    :func:`lgmcts.perception.fit.observed_raster` does not close at ``spacing_m``, are fitted
    again at this spacing (a 21 mm ring 0.66 m away, 99 readings, fitted nothing)."""
    d = np.asarray(cam.position_m, dtype=np.float64) - xyz.mean(axis=0)
    sin_elev = float(d[2] / max(np.linalg.norm(d), 1e-9))
    return spacing_m / max(sin_elev, MIN_VIEW_ELEVATION_SIN)


def wall_base_m(seg: Segment, fit: FootprintFit, obj_px: np.ndarray, flat_pts: np.ndarray,
                flat_h: np.ndarray) -> float | None:
    """How low the object's side walls reach (m above the table): the ``WALL_BASE_PERCENTILE``
    of the heights of the readings ``obj_px`` (flat indices: the segment's pixels and the object
    pixels of no segment) within ``WALL_BAND_M`` of the object's outline and below its top. An object standing on the table shows walls down to the lowest object readings
    (``MIN_OBJECT_HEIGHT_M``); one resting on a narrower support hidden under it shows walls only
    down to the support's top (below, the camera sees through the gap under it). None: too few
    wall readings to tell (the walls face away from the camera)."""
    fp = _footprint(fit)
    x0, y0, x1, y1 = fp.bounds
    xy = flat_pts[obj_px, :2]
    box = ((xy[:, 0] > x0 - WALL_BAND_M) & (xy[:, 0] < x1 + WALL_BAND_M) & (xy[:, 1] > y0 - WALL_BAND_M)
           & (xy[:, 1] < y1 + WALL_BAND_M))
    px = obj_px[box]
    h = flat_h[px]
    low = h < seg.top_m - HEIGHT_STEP_M
    px, h = px[low], h[low]
    if len(px) < MIN_WALL_PIXELS:
        return None
    near = h[shapely.distance(fp.boundary, shapely.points(flat_pts[px, :2])) < WALL_BAND_M]
    return float(np.percentile(near, WALL_BASE_PERCENTILE)) if len(near) >= MIN_WALL_PIXELS else None


def wall_colour_step(seg: Segment, flat_h: np.ndarray, flat_lab: np.ndarray) -> float | None:
    """The CIELAB distance between the lower and the upper band of an object's side walls (its
    pixels below the top, split at half its height, ``WALL_SPLIT_GAP_M`` kept clear on each
    side), when it exceeds ``COLOR_EDGE_DE``: an object seen as one tall plateau is then two,
    the lower one nearly hidden under the upper one (a disc on a flower a little wider). Both
    bands are walls, lit alike, so shading does not count. None: one colour, or fewer than
    ``MIN_WALL_PIXELS`` in a band."""
    h = flat_h[seg.pixels]
    mid = seg.top_m / 2
    low = seg.pixels[(h > MIN_OBJECT_HEIGHT_M) & (h < mid - WALL_SPLIT_GAP_M)]
    high = seg.pixels[(h > mid + WALL_SPLIT_GAP_M) & (h < seg.top_m - HEIGHT_STEP_M)]
    if len(low) < MIN_WALL_PIXELS or len(high) < MIN_WALL_PIXELS:
        return None
    d = np.median(flat_lab[low], axis=0) - np.median(flat_lab[high], axis=0)
    de = float(np.sqrt((L_WEIGHT * d[0]) ** 2 + d[1] ** 2 + d[2] ** 2))
    return de if de > COLOR_EDGE_DE else None


def _separate(scene: Scene, warnings: list[str]) -> Scene:
    """Push apart objects whose fitted footprints overlap slightly (up to ``SEPARATE_MAX_M2``):
    solid objects do not interpenetrate, so such an overlap is a fit error of a millimetre or
    two. Each pair moves apart along the line between their centres, by the smallest of
    ``SEPARATE_STEPS_M`` that clears it (objects with something on them stay); each push is
    reported in ``warnings``."""
    from lgmcts.scene.geometry import find_overlaps

    for a, b, area in find_overlaps(scene):
        if area > SEPARATE_MAX_M2:
            continue
        movable = [i for i in (a, b) if not scene.above(i)]
        if not movable:
            continue
        pa, pb = scene.pose(a), scene.pose(b)
        d = np.array([pb.x - pa.x, pb.y - pa.y])
        d = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-9 else np.array([1.0, 0.0])
        for step in SEPARATE_STEPS_M:
            trial = scene
            for i, sign in ((a, -1.0), (b, 1.0)):
                if i in movable:
                    p, shift = scene.pose(i), sign * d * step / len(movable)
                    trial = trial.with_pose(i, Pose2D(p.x + shift[0], p.y + shift[1], p.yaw), on=scene.obj(i).on)
            if not any({x, y} == {a, b} for x, y, _ in find_overlaps(trial)):
                warnings.append(f"objects {a} and {b} overlapped by {area * 1e6:.1f} mm^2 as fitted; pushed "
                                f"{step * 1000:.1f} mm apart")
                scene = trial
                break
    return scene


def _footprint(fit: FootprintFit) -> Polygon:
    from lgmcts.scene.shapes import footprint_at

    return footprint_at(fit.shape, fit.pose)


def _with_height(shape, height_m: float):
    h = round(float(height_m), 4)
    if isinstance(shape, Box):
        return Box((round(shape.size[0], 4), round(shape.size[1], 4), h))
    if isinstance(shape, Cylinder):
        return Cylinder(round(shape.radius, 4), h)
    return Prism(shape.polygon, h)


def perceive_frame(frame, **kw) -> PerceptionResult:
    """:func:`perceive` on a :class:`lgmcts.perception.render.Frame`."""
    return perceive(frame.rgb, frame.depth_m, frame.camera, **kw)


__all__ = ["PerceivedObject", "PerceptionResult", "check_inputs", "perceive", "perceive_frame", "table_workspace"]
