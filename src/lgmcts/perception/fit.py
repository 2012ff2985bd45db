"""Footprint fits: a box, a cylinder or a prism, with its pose, from an object's points.

Each object's points are projected on the table (x, y in the world frame). Three models are
fitted, and scored by intersection over union (IoU) with the observed region:

* box: OpenCV's minimum-area rectangle of the points (``cv2.minAreaRect``);
* cylinder: a least-squares circle through the points' convex hull;
* prism: the outlines of the kitting catalogue (:mod:`lgmcts.scene.catalogue`), scaled to the
  observed area, turned over their symmetry period (8 degree steps on a 2 mm raster; the
  outlines within ``SHORTLIST_IOU`` of the best are refined on the 1 mm raster at 2 degree
  steps with three scales, then 1/2 and 1/6 degree) and placed by centroid (a round outline
  under objects on top also at the centre of the circle fitted to its points, the better kept: the
  seen centroid of a tower's lower member lies off its own, away from the shadow of what rests
  on it, and the outline placed there fitted worse than the circle; such outlines are then
  moved, scaled and turned locally, as the circle they are weighed against is); where
  ``OPEN_BOUNDARY`` of the boundary is where the view ends, the best are then moved, scaled
  and turned locally: the seen centroid and area are not the object's);
  the best gives the name ("star") and the object frame of that shape, and another outline
  within ``outlines.OUTLINE_AMBIGUOUS_IOU`` of it is named in ``ambiguous``; between outlines that look
  alike through the camera (a star and a flower) :func:`lgmcts.perception.outlines.choose_outline`
  weighs the IoU gain about the midpoint measured between the two classes, not 0. When no outline fits,
  the observed outline itself, simplified (``cv2.approxPolyDP``; its largest piece if it crosses
  itself), framed at its centroid; when objects on top hide much of it, the outline of what is
  seen together with the covered part of its convex hull (the visible part alone is not its
  footprint). A partly covered object whose visible outline (away from the covered and unseen
  parts) is a circle's arc, to within ``ARC_MAX_RESIDUAL`` sample spacings (the median
  residual: measured on the development scenes, 0.3 to 0.5 for covered cylinders, 0.55 and more
  for covered hexagons, pentagons, letters and boxes) over at least ``ARC_MIN_SPAN_DEG``, is
  that circle's cylinder.

The simplest model within ``SIMPLER_MARGIN`` of the best IoU wins (box, then cylinder, then
prism), but a box within ``FACE_CHECK_GAP`` of the circle must also beat it on the top face alone
(:func:`face_rejects_box`): where no table reading surrounds an object, its box's corners are
unknown, not empty, and cost the box nothing. A cylinder and a regular outline (hexagon, pentagon, ...) of ``n``-fold symmetry overlap
too well for either score alone to tell them apart under a millimetre of edge noise; when their
IoUs are within ``ROUND_GAP_IOU``, two pieces of evidence are added, each in units of its spread:
the IoU gain of the outline over the circle (the circle's centre and radius first moved by IoU,
:func:`refined_circle_iou`, as the outline's pose is), and its corners (the ``n``-th harmonic of the
boundary's radius about the centre, a least-squares fit, as a fraction of the outline's: about 0
for a circle, about 0.85 for an outline seen through the raster). ``ROUND_EVIDENCE`` holds the
midpoint between the two classes and the spread of each measure within a class, measured on the
development scenes (the corners: catalogue seed 1, elgr-v1 dev tasks 0-99: 152 discs and rings,
64 hexagons and pentagons; the IoU gain over the refined circle: catalogue seeds 1, 2, 3, 5 and 6,
kitting, crowded and stacks scenes: 181 discs and rings, 86 hexagons and pentagons, a third of
them in towers). The outline wins when the sum is positive; when it lies within
``ROUND_AMBIGUOUS_Z`` of 0 the fit names the other candidate in ``ambiguous`` (perception
warns).

A regular outline (``REGULAR_OUTLINES``: triangle, pentagon, hexagon) fitted by IoU is then
turned about its centroid to the phase of its corners on the observed boundary, the boundary next
to covered or unknown parts left out (:func:`harmonic_pose`): the walls the camera sees on the near
side widen the observed region there by up to a sample spacing, and the IoU turns the outline
towards them; the phase of the n-th harmonic does not move with a shift or a uniform growth
(with the top face's points, ``face_xy``, the mean of its phase and the whole region's). A
pentagon and a hexagon within ``REGULAR_GAP_IOU`` are named by their corner ratios
(:func:`regular_choice`).

The outer samples of a surface lie on average half a sample spacing inside its edge;
``spacing_m`` (about depth / fx) corrects box and cylinder sizes for it.

Where a higher object covers part of this one, the covered region is *unknown*, not empty:
``covered`` is left out of the union, so a plate under a bowl is not fitted as a ring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np
import shapely
from shapely.geometry import Polygon

from lgmcts.perception.outlines import choose_outline
from lgmcts.scene.catalogue import KITTING, kitting_shape
from lgmcts.physics.checks import yaw_period
from lgmcts.scene.pose import Pose2D, wrap_angle
from lgmcts.scene.shapes import Box, Cylinder, Prism, Shape

RASTER_M = 0.001  # resolution of the observed region
SIMPLER_MARGIN = {"box": 0.01, "cylinder": 0.005}  # IoU a simpler model may give up
HIDDEN_MARGIN = 0.02  # ... when objects on top hide over HIDDEN_FRACTION of it (outlines overfit partial views)
HIDDEN_FRACTION = 0.1
MIN_FIT_IOU = 0.6  # below: the object cannot be fitted (reported, left out)
MIN_TEMPLATE_IOU = 0.75  # below: a generic polygon instead of a catalogue outline
COARSE_STEP_DEG, FINE_STEP_DEG = 8.0, 0.5
SCALES = (0.97, 1.0, 1.03)
COARSE_FACTOR = 2  # the coarse yaw search runs on 2 mm cells
SHORTLIST_IOU = 0.1  # outlines this far below the best at coarse yaw steps are not refined
POLY_SIMPLIFY_M = 0.0015
FACE_CHECK_GAP = 0.03  # a box leading the circle by less than this is checked against the top face alone ...
FACE_MIN_POINTS = 200  # ... when it has this many readings (about a 23 mm square at 1.6 mm spacing: smaller faces
# lose their corners to the raster; dev seed 2 scene 11, a 12 mm square on a hexagon, read as a disc with 40)
CIRCLE_STEPS_M = (0.001, 0.0005)  # the circle's centre and radius moved by IoU before it is weighed against outlines
CENTRE_CANDIDATE_M = 0.0005  # a round outline is also placed at the circle's centre when it lies this far from the centroid
ROUND_GAP_IOU = 0.04  # a cylinder and a regular outline this close in IoU: the evidence below decides
ROUND_MIN_SYMMETRY = 5  # outlines of 5-fold or higher symmetry are round enough to be taken for a circle
# (midpoint, spread within a class) of the outline's IoU gain over the refined circle (IoU points) and
# of its corner ratio; dev means: discs and rings -2.1 (sd 1.2) and 0.10, hexagons and pentagons +1.6
# (sd 1.2) and 0.83. The midpoint -0.25 named 9 of the 270 round parts wrong, against 24 with the
# least-squares circle's gain about its own midpoint (0.65, spread 0.8)
ROUND_EVIDENCE = {"iou_gain": (-0.25, 1.0), "corners": (0.47, 0.18)}
ROUND_AMBIGUOUS_Z = 2.5  # evidence sums closer to 0 than this: both names are reported (dev, elgr-v1 tasks
# 0-199, noise seed 2: 14 of 242 round parts; the misnamed hexagons and discs of the dev runs lay at -1.97 to +2.16)
OPEN_BOUNDARY = 0.25  # of the boundary next to unknown parts: the object may be larger than seen
LOCAL_TOP = 2  # ... then the best refined outlines are moved locally:
LOCAL_STEPS = ((0.002, 2.0, 0.04), (0.0007, 0.7, 0.015))  # (m, deg, scale) per round
LOCAL_MAX_MOVES = 5
ARC_MAX_RESIDUAL = 0.5  # sample spacings: the median residual of a partly covered cylinder's visible arc
ARC_MIN_SPAN_DEG = 120.0  # ... which must span this much about its centre
ARC_MIN_INSIDE = 0.97  # ... and hold this share of the observed region
MIN_BOUNDARY_SEEN = 0.7  # of the boundary not next to hidden parts, to judge corners
REGULAR_OUTLINES = ("triangle", "pentagon", "hexagon")  # their yaw: the phase of the boundary's n-th harmonic
HARMONIC_MIN_SEEN = 0.5  # of the boundary away from covered and unknown parts, to take the yaw from it
HARMONIC_MIN_AMP_M = 0.0006  # the outline's n-th harmonic at its fitted scale: smaller corners are below the
# raster's resolution and the IoU yaw is kept (dev scenes: hexagons under 25 mm across, pentagons under 15 mm)
REGULAR_GAP_IOU = 0.04  # a pentagon and a hexagon this close in IoU: their corners on the boundary decide ...
REGULAR_CORNER_MARGIN = 0.12  # ... when the other's corner ratio beats the best's by this much (dev scenes,
# seeds 1 and 2, 58 pentagons and hexagons: the other's ratio was at most 0.03 above for the 56 named right,
# 0.21 and 0.61 above for the two named wrong; the midpoint)


@dataclass(frozen=True)
class FootprintFit:
    """The fitted footprint.

    Attributes:
        shape: Box / Cylinder / Prism (height filled in by the caller).
        pose: ``world_from_object``.
        kind: "box", "cylinder", a catalogue outline name ("star"), or "polygon".
        iou: IoU of the fitted footprint with the observed region (covered parts left out).
        scores: IoU per model tried.
        ambiguous: other kinds the evidence could not rule out (e.g. "cylinder" for a hexagon
            whose corners are within noise); empty when the choice is clear.
        circle_m: the circle fitted to the same points, (cx, cy, radius) (m), for a caller that
            learns more (a hole through the middle: a ring, whatever its corners say).
        outline: for a box chosen as the simpler model although a catalogue outline fitted
            better, that outline's fit, for a caller that learns more (the height: a flat part
            of kitting height is a kitting outline unless it is square,
            :func:`lgmcts.perception.naming.box_has_name`); else None.
    """

    shape: Shape
    pose: Pose2D
    kind: str
    iou: float
    scores: dict
    ambiguous: tuple[str, ...] = ()
    circle_m: tuple[float, float, float] | None = None
    outline: "FootprintFit | None" = None

    @property
    def round_outline(self) -> bool:
        """A catalogue outline round enough (``ROUND_MIN_SYMMETRY``) to be taken for a circle."""
        return self.kind in _templates() and _outline_harmonic(self.kind)[0] >= ROUND_MIN_SYMMETRY

    def as_cylinder(self) -> "FootprintFit":
        """The same fit with the circle (``circle_m``) as its footprint."""
        cx, cy, rad = self.circle_m
        return FootprintFit(Cylinder(rad, 1.0), Pose2D(cx, cy, 0.0), "cylinder", self.scores["cylinder"],
                            self.scores, (), self.circle_m)


@lru_cache(maxsize=1)
def _templates() -> dict[str, tuple[np.ndarray, float, float, np.ndarray]]:
    """Catalogue outlines at across = 1: (vertices in the object frame, area, symmetry period
    about the centroid (rad), centroid)."""
    out = {}
    for name in KITTING:
        shape = kitting_shape(name, 1.0, 1.0)
        if not isinstance(shape, Prism):  # discs, rings and squares are cylinders and boxes
            continue
        poly = Polygon(shape.polygon)
        c = np.array([poly.centroid.x, poly.centroid.y])
        centred = Prism(tuple(map(tuple, np.asarray(shape.polygon) - c)), 1.0)
        out[name] = (np.asarray(shape.polygon, dtype=np.float64), poly.area, yaw_period(centred) or 2 * math.pi, c)
    return out


class Raster:
    """A local raster of an object (working state of one fit, not a contract): ``observed`` and
    ``unknown`` (hidden) as uint8 0/1 images, pixel (row i, col j) centred at
    ``origin + (j + 0.5, i + 0.5) * cell_m`` (world, m)."""

    def __init__(self, observed: np.ndarray, unknown: np.ndarray, origin: np.ndarray, cell_m: float = RASTER_M):
        self.observed, self.unknown, self.origin, self.cell_m = observed, unknown, origin, cell_m
        self._weights = None

    def to_px(self, xy: np.ndarray) -> np.ndarray:
        return (np.asarray(xy, dtype=np.float64) - self.origin) / self.cell_m - 0.5

    def coarse(self, factor: int = 2) -> "Raster":
        """The raster at ``factor`` times the cell size (a cell is observed / unknown when most
        of its pixels are)."""
        h, w = (np.asarray(self.observed.shape) // factor) * factor

        def down(img):
            blocks = img[:h, :w].reshape(h // factor, factor, w // factor, factor).sum(axis=(1, 3), dtype=np.int32)
            return (2 * blocks >= factor * factor).astype(np.uint8)  # mean >= 0.5, in integers

        return Raster(down(self.observed), down(self.unknown), self.origin, self.cell_m * factor)

    def fill(self, polys_xy) -> np.ndarray:
        """Stack (n, h, w) of 0/1 images of polygons given as world vertices (n, k, 2) or a list."""
        out = np.zeros((len(polys_xy),) + self.observed.shape, np.uint8)
        if isinstance(polys_xy, np.ndarray):  # one conversion for the whole stack (1/16 px fixed point)
            fixed = np.round(self.to_px(polys_xy) * 16).astype(np.int32)
        else:
            fixed = [np.round(self.to_px(xy) * 16).astype(np.int32) for xy in polys_xy]
        for img, pts in zip(out, fixed):
            cv2.fillPoly(img, [pts], 1, lineType=cv2.LINE_8, shift=4)
        return out

    def ious(self, models: np.ndarray) -> np.ndarray:
        """IoU of each model image (n, h, w) with the observed region, hidden parts not counted.

        The observed and the unknown regions are disjoint, so the union is
        ``|observed| + |model - unknown| - |model & observed|`` (OpenCV counts, one thread)."""
        if self._weights is None:
            self._weights = (np.count_nonzero(self.observed), 1 - self.unknown, bool(self.unknown.any()))
        n_obs, known, any_unknown = self._weights
        out = np.zeros(len(models))
        for k, m in enumerate(models):
            inter = cv2.countNonZero(cv2.bitwise_and(m, self.observed))
            kept = cv2.countNonZero(cv2.bitwise_and(m, known)) if any_unknown else cv2.countNonZero(m)
            union = n_obs + kept - inter
            out[k] = inter / union if union > 0 else 0.0
        return out

    def rasterise(self, geom) -> np.ndarray:
        """0/1 image of a shapely (multi)polygon's exteriors."""
        img = np.zeros(self.observed.shape, np.uint8)
        for g in getattr(geom, "geoms", [geom]):
            if g.geom_type == "Polygon" and not g.is_empty:
                cv2.fillPoly(img, [np.round(self.to_px(np.asarray(g.exterior.coords)) * 16).astype(np.int32)], 1,
                             shift=4)
        return img

    def contour(self) -> np.ndarray | None:
        contours, _ = cv2.findContours(self.observed, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        return max(contours, key=cv2.contourArea) if contours else None


def observed_raster(xy: np.ndarray, spacing_m: float, unknown=None) -> Raster | None:
    """The region covered by the points (N, 2): a 1 mm raster closed over the sample spacing,
    holes filled, grown by half a spacing; ``unknown`` (a shapely geometry) rasterised beside it."""
    if len(xy) < 3:
        return None
    pad = 0.015
    lo = xy.min(axis=0) - pad
    ij = np.floor((xy - lo) / RASTER_M).astype(np.int64)
    shape = ij.max(axis=0) + int(pad / RASTER_M) + 1
    img = np.zeros((int(shape[1]), int(shape[0])), np.uint8)
    img[ij[:, 1], ij[:, 0]] = 1
    k = max(3, int(math.ceil(1.5 * spacing_m / RASTER_M)) | 1)
    img = cv2.morphologyEx(img, cv2.MORPH_CLOSE, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (k, k)))
    grow = int(round(0.5 * spacing_m / RASTER_M))
    if grow > 0:
        img = cv2.dilate(img, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * grow + 1, 2 * grow + 1)))
    contours, _ = cv2.findContours(img, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    if not contours:
        return None
    filled = np.zeros_like(img)
    cv2.drawContours(filled, contours, -1, 1, thickness=cv2.FILLED)
    r = Raster(filled, np.zeros_like(img), lo)
    if unknown is not None and not unknown.is_empty:
        r.unknown[:] = r.rasterise(unknown) & (1 - filled)
    return r


def fit_box(xy: np.ndarray, spacing_m: float) -> tuple[Pose2D, float, float]:
    """(pose, size_x, size_y) of the minimum-area rectangle, yaw in [-pi/2, pi/2)."""
    (cx, cy), (w, h), ang = cv2.minAreaRect(xy.astype(np.float32))
    yaw = math.radians(ang)
    sx, sy = w, h  # side-wall points lie on the outline: no half-spacing correction
    if sx < sy:  # the long side along the object's x axis
        sx, sy, yaw = sy, sx, yaw + math.pi / 2
    yaw = (yaw + math.pi / 2) % math.pi - math.pi / 2
    return Pose2D(float(cx), float(cy), float(yaw)), float(sx), float(sy)


def fit_circle(xy: np.ndarray, spacing_m: float) -> tuple[float, float, float]:
    """(cx, cy, radius) of the least-squares circle through the convex hull of the points."""
    hull = cv2.convexHull(xy.astype(np.float32))[:, 0, :].astype(np.float64)
    if len(hull) < 3:
        hull = xy
    a = np.c_[2 * hull, np.ones(len(hull))]
    b = (hull ** 2).sum(axis=1)
    (cx, cy, c), *_ = np.linalg.lstsq(a, b, rcond=None)
    r = math.sqrt(max(c + cx * cx + cy * cy, 1e-12))
    return float(cx), float(cy), float(r)


def harmonic(xy: np.ndarray, centre: np.ndarray, n: int) -> np.ndarray:
    """Coefficients (a, b) (m) of ``a cos(n t) + b sin(n t)`` in the radius of boundary points
    ``xy`` (N, 2) about ``centre`` at angle ``t``, fitted by least squares with the mean radius
    and the first harmonic (which absorbs a small error of the centre)."""
    d = np.asarray(xy, dtype=np.float64) - centre
    th, rad = np.arctan2(d[:, 1], d[:, 0]), np.hypot(d[:, 0], d[:, 1])
    a = np.c_[np.ones_like(th), np.cos(th), np.sin(th), np.cos(n * th), np.sin(n * th)]
    coef, *_ = np.linalg.lstsq(a, rad, rcond=None)
    return coef[3:5]


@lru_cache(maxsize=64)
def _outline_harmonic(name: str) -> tuple[int, float, float]:
    """(n, a, b) of a catalogue outline of n-fold symmetry at scale 1, yaw 0 (n = 0: none)."""
    verts, _, period, tc = _templates()[name]
    n = int(round(2 * math.pi / period))
    if n < 3:
        return 0, 0.0, 0.0
    ring = Polygon(verts).exterior
    pts = np.array([ring.interpolate(t, normalized=True).coords[0] for t in np.linspace(0, 1, 720, endpoint=False)])
    a, b = harmonic(pts, tc, n)
    return n, float(a), float(b)


def corner_ratio(r: "Raster", covered_px: np.ndarray, name: str, scale: float, yaw: float) -> float | None:
    """How much of the corners of outline ``name`` at ``scale`` and ``yaw`` the observed
    boundary has: its n-th harmonic projected on the outline's, over the outline's (1 for the
    outline itself, about 0 for a circle). None: the outline has no n-fold symmetry, or too much
    of the boundary is next to parts covered by objects on top (``covered_px``, raster 0/1)."""
    n, a0, b0 = _outline_harmonic(name)
    cont = r.contour()
    if n == 0 or cont is None or len(cont) < 4 * n:
        return None
    px = cont[:, 0, :]
    near = cv2.dilate(covered_px, np.ones((5, 5), np.uint8))[px[:, 1], px[:, 0]] > 0
    if np.mean(~near) < MIN_BOUNDARY_SEEN:
        return None
    xy = r.origin + (px[~near] + 0.5) * RASTER_M
    ys, xs = np.nonzero(r.observed)
    centre = r.origin + (np.c_[xs, ys].mean(axis=0) + 0.5) * RASTER_M
    c, s = math.cos(n * yaw), math.sin(n * yaw)
    ref = np.array([a0 * c - b0 * s, a0 * s + b0 * c])
    amp = float(np.hypot(*ref))
    return float(harmonic(xy, centre, n) @ ref) / (amp * amp * scale)


def round_evidence(iou_gain: float, corners: float | None) -> float:
    """The evidence for a round outline over a circle, in units of each measure's spread within
    a class (``ROUND_EVIDENCE``): positive for the outline. ``iou_gain``: the outline's IoU minus
    the circle's; ``corners``: :func:`corner_ratio` (None: the boundary is too hidden to judge,
    and the IoU gain counts twice).

    >>> round(round_evidence(0.016, 0.83), 1), round(round_evidence(-0.021, 0.10), 1)  # the dev means
    (3.9, -3.9)
    """
    (d_mid, d_sd), (c_mid, c_sd) = ROUND_EVIDENCE["iou_gain"], ROUND_EVIDENCE["corners"]
    z_iou = (100 * iou_gain - d_mid) / d_sd
    return 2 * z_iou if corners is None else z_iou + (corners - c_mid) / c_sd


def boundary_harmonic(r: "Raster", blocked_px: np.ndarray, n: int) -> np.ndarray | None:
    """(a, b) (m) of :func:`harmonic` of the observed region's boundary about its centroid,
    the boundary next to ``blocked_px`` (raster 0/1: covered or unknown parts, where it is not
    the object's edge) left out; None when less than ``HARMONIC_MIN_SEEN`` of it is kept."""
    cont = r.contour()
    if cont is None or len(cont) < 4 * n:
        return None
    px = cont[:, 0, :]
    near = cv2.dilate(blocked_px, np.ones((5, 5), np.uint8))[px[:, 1], px[:, 0]] > 0
    if np.mean(~near) < HARMONIC_MIN_SEEN or np.count_nonzero(~near) < 4 * n:
        return None
    xy = r.origin + (px[~near] + 0.5) * RASTER_M
    ys, xs = np.nonzero(r.observed)
    centre = r.origin + (np.c_[xs, ys].mean(axis=0) + 0.5) * RASTER_M
    return harmonic(xy, centre, n)


def regular_choice(r: "Raster", blocked_px: np.ndarray, name: str, refined: dict) -> str:
    """Pentagon or hexagon: the IoU's choice ``name`` unless the other is within
    ``REGULAR_GAP_IOU`` of it in ``refined`` (name -> (iou, scale, pose)) and has more of its own
    corners on the observed boundary, by ``REGULAR_CORNER_MARGIN``: the n-th harmonic of the
    boundary (:func:`boundary_harmonic`) over the outline's at its scale (about 1 for the
    outline itself, 0.1 to 0.4 for the other). Corners under ``HARMONIC_MIN_AMP_M`` keep the
    IoU's choice."""
    other = {"pentagon": "hexagon", "hexagon": "pentagon"}.get(name)
    if other not in refined or refined[other][0] < refined[name][0] - REGULAR_GAP_IOU:
        return name
    ratios = []
    for k in (name, other):
        n, a0, b0 = _outline_harmonic(k)
        amp = math.hypot(a0, b0) * refined[k][1]
        h = boundary_harmonic(r, blocked_px, n) if amp >= HARMONIC_MIN_AMP_M else None
        if h is None:
            return name
        ratios.append(math.hypot(*h) / amp)
    return other if ratios[1] >= ratios[0] + REGULAR_CORNER_MARGIN else name


def circular_mean_phase(yaw_a: float, yaw_b: float, n: int) -> float:
    """The mean of two yaws of an outline of n-fold symmetry (rad), taken modulo ``2 pi / n``
    (the representative of ``yaw_b`` nearest ``yaw_a``).

    >>> round(math.degrees(circular_mean_phase(math.radians(2.0), math.radians(58.0), 6)), 6)
    0.0
    """
    return yaw_a + 0.5 * wrap_angle(n * (yaw_b - yaw_a)) / n


def harmonic_pose(r: "Raster", blocked_px: np.ndarray, name: str, scale: float, pose: Pose2D,
                  face: tuple["Raster", np.ndarray] | None = None) -> Pose2D:
    """The pose of regular outline ``name`` (``REGULAR_OUTLINES``) fitted at ``scale`` and
    ``pose`` (by IoU), turned about its centroid to the yaw of its corners on the observed
    boundary: the phase of the boundary's n-th harmonic against the outline's
    (:func:`boundary_harmonic`), the representative nearest the IoU yaw. The IoU of a
    region grown by a sample spacing on the side the camera sees the walls of turns the
    outline towards that side; the phase of the corners does not move with a shift or a
    uniform growth (the mean radius and the first harmonic take them up). With ``face`` (the
    raster of the top face's readings alone and its blocked part), the phase is the mean of the
    two boundaries' (:func:`circular_mean_phase`): the whole region's is widened by the walls on
    the near side, the top face's is sparser, half a spacing inside its edge; their errors differ.
    ``pose`` unchanged when the outline's corners at this scale are under ``HARMONIC_MIN_AMP_M``
    or too little of the boundary is seen.

    >>> from lgmcts.scene.shapes import footprint_at
    >>> fp = footprint_at(kitting_shape("hexagon", 0.04), Pose2D(0.0, 0.0, 0.3))
    >>> g = np.mgrid[-0.025:0.025:0.001, -0.025:0.025:0.001].reshape(2, -1).T
    >>> r = observed_raster(g[shapely.contains_xy(fp, g[:, 0], g[:, 1])], 0.001)
    >>> round(harmonic_pose(r, np.zeros_like(r.observed), "hexagon", 0.04, Pose2D(0.0, 0.0, 0.4)).yaw, 1)
    0.3
    """
    n, a0, b0 = _outline_harmonic(name)
    if math.hypot(a0, b0) * scale < HARMONIC_MIN_AMP_M:
        return pose
    h = boundary_harmonic(r, blocked_px, n)
    if h is None:
        return pose
    yaw_h = (math.atan2(h[1], h[0]) - math.atan2(b0, a0)) / n
    h_face = boundary_harmonic(*face, n) if face is not None else None
    if h_face is not None:
        yaw_face = (math.atan2(h_face[1], h_face[0]) - math.atan2(b0, a0)) / n
        yaw_h = circular_mean_phase(yaw_h, yaw_face, n)
    yaw = pose.yaw + wrap_angle(n * (yaw_h - pose.yaw)) / n  # the representative nearest the IoU yaw
    verts, _, _, tc = _templates()[name]
    cs, sn = math.cos(pose.yaw), math.sin(pose.yaw)
    centroid = np.array([pose.x, pose.y]) + scale * np.array([cs * tc[0] - sn * tc[1], sn * tc[0] + cs * tc[1]])
    _, origin = _placed(verts, tc, centroid, np.array([scale]), np.array([yaw]))
    return Pose2D(float(origin[0, 0]), float(origin[0, 1]), wrap_angle(yaw))


def _placed(verts: np.ndarray, tc: np.ndarray, centroid: np.ndarray, scales: np.ndarray, yaws: np.ndarray):
    """World vertices (n, k, 2) and origins (n, 2) of an outline at each (scale, yaw), its centroid
    at ``centroid`` ((2,), or (n, 2): one each)."""
    cs, sn = np.cos(yaws)[:, None], np.sin(yaws)[:, None]  # rotations (c, -s; s, c), products written out
    origin = centroid - scales[:, None] * np.hstack([cs * tc[0] + -sn * tc[1], sn * tc[0] + cs * tc[1]])
    vx, vy = verts[:, 0], verts[:, 1]
    world = scales[:, None, None] * np.stack([cs * vx + -sn * vy, sn * vx + cs * vy], -1) + origin[:, None, :]
    return world, origin


def open_boundary(r: Raster) -> float:
    """The share of the observed region's boundary that borders the unknown region (hidden
    from the camera or covered): there the boundary is where the view ends, not the object."""
    cont = r.contour()
    if cont is None or not r.unknown.any():
        return 0.0
    px = cont[:, 0, :]
    return float(np.mean(cv2.dilate(r.unknown, np.ones((3, 3), np.uint8))[px[:, 1], px[:, 0]] > 0))


def visible_arc(r: Raster) -> tuple[float, float, float, float] | None:
    """The circle through the visible boundary (the region's contour away from unknown parts):
    (cx, cy, radius, median residual) (m), fitted by least squares twice, the second time
    without the boundary pixels over three median residuals off (corners, a notch); None when
    the kept boundary spans less than ``ARC_MIN_SPAN_DEG`` about the centre (a short arc fits
    any outline) or the circle leaves out part of the observed region."""
    cont = r.contour()
    if cont is None:
        return None
    px = cont[:, 0, :]
    free = cv2.dilate(r.unknown, np.ones((5, 5), np.uint8))[px[:, 1], px[:, 0]] == 0
    xy = r.origin + (px[free] + 0.5) * RASTER_M
    if len(xy) < 20:
        return None
    keep = np.ones(len(xy), bool)
    for _ in range(2):
        a = np.c_[2 * xy[keep], np.ones(int(keep.sum()))]
        (cx, cy, c), *_ = np.linalg.lstsq(a, (xy[keep] ** 2).sum(axis=1), rcond=None)
        rad = math.sqrt(max(c + cx * cx + cy * cy, 1e-12))
        res = np.abs(np.hypot(xy[:, 0] - cx, xy[:, 1] - cy) - rad)
        keep = res <= max(3 * float(np.median(res[keep])), 0.5 * RASTER_M)
    th = np.sort(np.arctan2(xy[keep, 1] - cy, xy[keep, 0] - cx))
    span = 2 * math.pi - float(np.max(np.diff(np.r_[th, th[0] + 2 * math.pi])))
    ys, xs = np.nonzero(r.observed)
    seen_xy = r.origin + (np.c_[xs, ys] + 0.5) * RASTER_M
    inside = np.hypot(seen_xy[:, 0] - cx, seen_xy[:, 1] - cy) <= rad + RASTER_M
    if span < math.radians(ARC_MIN_SPAN_DEG) or np.mean(inside) < ARC_MIN_INSIDE:
        return None
    return float(cx), float(cy), float(rad), float(np.median(res[keep]))


def _local_search(r: Raster, name: str, centroid: np.ndarray, iou: float, scale: float, yaw: float):
    """Coordinate ascent of the IoU of outline ``name`` over its centroid, scale and yaw from a
    start (``LOCAL_STEPS``, each step size until no move helps): a partly unseen object's
    observed centroid and area are not its own. Returns (iou, scale, pose, centroid)."""
    verts, _, _, tc = _templates()[name]
    c = np.asarray(centroid, dtype=np.float64)
    for step_m, step_deg, step_s in LOCAL_STEPS:
        for _ in range(LOCAL_MAX_MOVES):
            moves = np.array([(step_m, 0, 0, 0), (-step_m, 0, 0, 0), (0, step_m, 0, 0), (0, -step_m, 0, 0),
                              (0, 0, step_s, 0), (0, 0, -step_s, 0), (0, 0, 0, math.radians(step_deg)),
                              (0, 0, 0, -math.radians(step_deg))])
            cents, scales, yaws = c + moves[:, :2], scale * (1 + moves[:, 2]), yaw + moves[:, 3]
            world, _ = _placed(verts, tc, cents, scales, yaws)
            ious = r.ious(r.fill(world))
            k = int(np.argmax(ious))
            if ious[k] <= iou + 1e-9:
                break
            iou, c, scale, yaw = float(ious[k]), cents[k], float(scales[k]), float(yaws[k])
    _, origin = _placed(verts, tc, c, np.array([scale]), np.array([yaw]))
    return iou, scale, Pose2D(float(origin[0, 0]), float(origin[0, 1]), wrap_angle(yaw)), c


def _template_fit(r: Raster, area_m2: float, centroid: np.ndarray, may_open: bool = True,
                  circle_xy: np.ndarray | None = None):
    """Best catalogue outline: (iou, name, scale, pose), and {name: (iou, scale, pose)} of
    every refined outline. Every outline is tried at coarse yaw
    steps on a ``COARSE_FACTOR`` times coarser raster; those within ``SHORTLIST_IOU`` of the
    best coarse IoU are refined on the full raster. When over ``OPEN_BOUNDARY`` of the region's
    boundary borders unknown parts and nothing lies on the object (``may_open``: with objects on
    top, outlines free to move overfit what is left of the view), the object may be larger than
    what is seen and its centroid elsewhere: the best ``LOCAL_TOP`` refined outlines are then
    moved, scaled and turned by :func:`_local_search`."""
    coarse, rc = {}, r.coarse(COARSE_FACTOR)
    for name in _templates():  # all: Hu-moment shortlists (cv2.matchShapes) missed letters
        verts, area, period, tc = _templates()[name]
        s0 = math.sqrt(area_m2 / area)
        yaws = np.radians(np.arange(0.0, math.degrees(period), COARSE_STEP_DEG))
        centres = [np.asarray(centroid, dtype=np.float64)]
        if circle_xy is not None and _outline_harmonic(name)[0] >= ROUND_MIN_SYMMETRY \
                and float(np.hypot(*(np.asarray(circle_xy) - centroid))) > CENTRE_CANDIDATE_M:
            centres.append(np.asarray(circle_xy, dtype=np.float64))
        for cen in centres:
            world, _ = _placed(verts, tc, cen, np.full(len(yaws), s0), yaws)
            ious = rc.ious(rc.fill(world))
            k = int(np.argmax(ious))
            if name not in coarse or ious[k] > coarse[name][0]:
                coarse[name] = (float(ious[k]), float(yaws[k]), s0, cen)
    top = max(v[0] for v in coarse.values())
    best, refined = (0.0, None, 1.0, None), {}
    for name, (c_iou, y, sc, cen) in coarse.items():
        if c_iou < top - SHORTLIST_IOU:
            continue
        verts, _, _, tc = _templates()[name]
        for step_deg, n_steps, scales in ((2.0, 5, SCALES), (FINE_STEP_DEG, 2, (1.0,)), (FINE_STEP_DEG / 3, 1, (1.0,))):
            fy = y + np.radians(np.arange(-n_steps, n_steps + 1) * step_deg)
            grid_y, grid_s = np.tile(fy, len(scales)), np.repeat(sc * np.asarray(scales), len(fy))  # a raveled meshgrid
            world, origin = _placed(verts, tc, cen, grid_s, grid_y)
            ious = r.ious(r.fill(world))
            k = int(np.argmax(ious))
            y, sc = float(grid_y[k]), float(grid_s[k])
        refined[name] = (float(ious[k]), sc, Pose2D(float(origin[k, 0]), float(origin[k, 1]), wrap_angle(y)), y, cen)
    if may_open and open_boundary(r) >= OPEN_BOUNDARY:
        for name in sorted(refined, key=lambda n: -refined[n][0])[:LOCAL_TOP]:
            iou, sc, _, y, cen = refined[name]
            refined[name] = _local_search(r, name, cen, iou, sc, y)[:3] + (y,)
    elif circle_xy is not None:  # under objects on top: round outlines moved locally, as the circle is
        for name in [n for n in refined if _outline_harmonic(n)[0] >= ROUND_MIN_SYMMETRY]:
            iou, sc, _, y, cen = refined[name]
            refined[name] = _local_search(r, name, cen, iou, sc, y)[:3] + (y,)
    refined = {k: v[:3] for k, v in refined.items()}
    for name, v in refined.items():
        if v[0] > best[0]:
            best = (v[0], name, *v[1:])
    return best, refined


def refined_circle_iou(r: Raster, cx: float, cy: float, rad: float, iou: float) -> float:
    """The IoU of the circle ``(cx, cy, rad)`` (IoU ``iou``) after a coordinate ascent over its
    centre and radius (``CIRCLE_STEPS_M``, up to ``LOCAL_MAX_MOVES`` moves per step size): the
    outlines it is weighed against are placed by IoU, the least-squares circle is not, and under
    objects on top (its hull filled in) or in the shadow of one it gives away more than an outline."""
    ang = np.linspace(0, 2 * math.pi, 72, endpoint=False)
    unit = np.c_[np.cos(ang), np.sin(ang)]
    c = np.array([cx, cy, rad], dtype=np.float64)
    for step in CIRCLE_STEPS_M:
        for _ in range(LOCAL_MAX_MOVES):
            cand = c + step * np.array([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)])
            ious = r.ious(r.fill(cand[:, None, :2] + cand[:, None, 2:] * unit[None]))
            k = int(np.argmax(ious))
            if ious[k] <= iou + 1e-9:
                break
            iou, c = float(ious[k]), cand[k]
    return iou


def face_rejects_box(face_xy: np.ndarray | None, spacing_m: float, unknown, box_xy: np.ndarray,
                     circ_xy: np.ndarray, scores: dict) -> bool:
    """Whether the top face alone (``face_xy``, (K, 2)) says a box that fits the whole region
    about as well as the circle (within ``FACE_CHECK_GAP``) is a cylinder: the circle fits the
    face better. Where the camera saw no table around an object (a tall can, its surroundings in
    the dropouts along its edges: unknown, not penalised), the box's corners go unpunished and
    the simpler box wins; the top face of a cylinder has no corners. False without at least
    ``FACE_MIN_POINTS`` face points."""
    if face_xy is None or len(face_xy) < FACE_MIN_POINTS or scores["box"] - scores["cylinder"] > FACE_CHECK_GAP:
        return False
    rf = observed_raster(face_xy, spacing_m, unknown)
    if rf is None:
        return False
    box_iou, circle_iou = rf.ious(rf.fill([box_xy, circ_xy]))
    return bool(circle_iou > box_iou)


def fit_footprint(xy: np.ndarray, *, spacing_m: float, unknown=None, covered=None,
                  face_xy: np.ndarray | None = None) -> FootprintFit | None:
    """The best of box, cylinder and prism for the points ``xy`` (N, 2) (world, m); None when no
    model reaches ``MIN_FIT_IOU`` (the caller reports it). ``unknown``: a shapely geometry of
    what is hidden from the camera near the object (covered by objects on top, or unseen), where
    a model is not penalised; ``covered``: the part of it under objects on top, which counts
    towards the object's area and centroid; ``face_xy``: the points (K, 2) of the top face alone,
    when known (a regular outline's yaw then also takes the phase of its corners, see
    :func:`harmonic_pose`).

    Heights are not known here: shapes come with height 1 and the caller replaces it.
    """
    r = observed_raster(xy, spacing_m, unknown)
    if r is None:
        return None
    n_obs = int(np.count_nonzero(r.observed))
    scores = {}
    pose_b, sx, sy = fit_box(xy, spacing_m)
    c, s_ = math.cos(pose_b.yaw), math.sin(pose_b.yaw)
    corners = np.array([(-sx / 2, -sy / 2), (sx / 2, -sy / 2), (sx / 2, sy / 2), (-sx / 2, sy / 2)])
    box_xy = corners @ np.array([[c, -s_], [s_, c]]).T + pose_b.xy
    cx, cy, rad = fit_circle(xy, spacing_m)
    ang = np.linspace(0, 2 * math.pi, 72, endpoint=False)
    circ_xy = np.c_[cx + rad * np.cos(ang), cy + rad * np.sin(ang)]
    scores["box"], scores["cylinder"] = (float(v) for v in r.ious(r.fill([box_xy, circ_xy])))
    # the full area: the observed region plus the covered part of its hull
    hull = np.zeros_like(r.observed)
    cont = r.contour()
    if cont is not None and covered is not None and not covered.is_empty:
        cv2.fillConvexPoly(hull, cv2.convexHull(cont), 1)
        hull &= r.rasterise(covered) & (1 - r.observed)
    area_px = n_obs + np.count_nonzero(hull)
    ys, xs = np.nonzero(r.observed | hull)
    centroid = r.origin + (np.c_[xs, ys].mean(axis=0) + 0.5) * RASTER_M
    (t_iou, t_name, t_scale, t_pose), refined = _template_fit(r, area_px * RASTER_M ** 2, centroid,
                                                               may_open=covered is None or covered.is_empty,
                                                               circle_xy=None if covered is None or covered.is_empty
                                                               else np.array([cx, cy]))
    scores["prism"] = t_iou
    best = max(scores.values())
    if best < MIN_FIT_IOU:
        return None
    hidden = np.count_nonzero(hull) > HIDDEN_FRACTION * n_obs
    margin = {k: (HIDDEN_MARGIN if hidden else v) for k, v in SIMPLER_MARGIN.items()}
    if hidden and max(scores["box"], scores["cylinder"]) >= best - HIDDEN_MARGIN:
        best = max(scores["box"], scores["cylinder"])  # the better simple model, not the first one
    if not hidden and scores["box"] >= best - margin["box"] and face_rejects_box(face_xy, spacing_m, unknown, box_xy,
                                                                                circ_xy, scores):
        best = max(scores["cylinder"], scores["prism"])  # the box's corners are not on the top face: not a box
    elif scores["box"] >= best - margin["box"] and (not hidden or scores["box"] >= scores["cylinder"]):
        outline = FootprintFit(kitting_shape(t_name, t_scale, 1.0), t_pose, t_name, t_iou, scores, (), (cx, cy, rad)) \
            if t_name is not None and t_iou > scores["box"] and t_iou >= MIN_TEMPLATE_IOU else None
        return FootprintFit(Box((sx, sy, 1.0)), pose_b, "box", scores["box"], scores, outline=outline)
    # round outlines (hexagon, pentagon, ...) as close to the circle as the best outline: the corners decide
    round_fits = {k: v for k, v in refined.items() if _outline_harmonic(k)[0] >= ROUND_MIN_SYMMETRY
                  and v[0] >= max(scores["cylinder"], t_iou) - ROUND_GAP_IOU}
    corners, ambiguous = None, ()
    if round_fits and scores["cylinder"] >= t_iou - ROUND_GAP_IOU:
        covered_px = r.rasterise(covered) if covered is not None and not covered.is_empty else \
            np.zeros_like(r.observed)
        # the outline with the most of its own corners (by IoU when none can be judged) against the circle
        ratios = {k: corner_ratio(r, covered_px, k, v[1], v[2].yaw) for k, v in round_fits.items()}
        name = max(round_fits, key=lambda k: (ratios[k] is not None, ratios[k] or 0.0, round_fits[k][0]))
        evidence = round_evidence(round_fits[name][0] - refined_circle_iou(r, cx, cy, rad, scores["cylinder"]),
                                  ratios[name])
        corners = name if evidence > 0 else False
        if abs(evidence) < ROUND_AMBIGUOUS_Z:
            ambiguous = ("cylinder",) if corners else (name,)
    blocked_px = r.unknown.copy()  # where the observed boundary is not the object's edge
    if covered is not None and not covered.is_empty:
        blocked_px |= r.rasterise(covered)

    def top_face():
        """The top face alone (made when a regular outline needs it): its raster and where its
        boundary is not the object's edge; None without ``face_xy``."""
        rf = observed_raster(face_xy, spacing_m, unknown) if face_xy is not None and len(face_xy) >= 10 else None
        if rf is None:
            return None
        return rf, (rf.unknown | rf.rasterise(covered) if covered is not None and not covered.is_empty else rf.unknown)

    if corners:
        t_iou, t_scale, t_pose = refined[corners]
        if corners in REGULAR_OUTLINES:
            corners = regular_choice(r, blocked_px, corners, refined)
            t_iou, t_scale, t_pose = refined[corners]
            t_pose = harmonic_pose(r, blocked_px, corners, t_scale, t_pose, top_face())
        return FootprintFit(kitting_shape(corners, t_scale, 1.0), t_pose, corners, t_iou, scores, ambiguous,
                            (cx, cy, rad))
    if corners is False or scores["cylinder"] >= best - margin["cylinder"]:
        return FootprintFit(Cylinder(rad, 1.0), Pose2D(cx, cy, 0.0), "cylinder", scores["cylinder"], scores,
                            ambiguous, (cx, cy, rad))
    if hidden and (arc := visible_arc(r)) is not None and arc[3] <= ARC_MAX_RESIDUAL * spacing_m:
        # partly covered, and what is seen of the outline is a circle's arc: a cylinder (the IoU of a
        # partial view favours outlines and polygons, free to take the shape of what is left)
        ax, ay, arad = arc[:3]
        iou = float(r.ious(r.fill([np.c_[ax + arad * np.cos(ang), ay + arad * np.sin(ang)]]))[0])
        return FootprintFit(Cylinder(arad, 1.0), Pose2D(ax, ay, 0.0), "cylinder", iou, scores, (), arc[:3])
    if t_iou >= MIN_TEMPLATE_IOU:  # which of near outlines (a star or a flower): lgmcts.perception.outlines
        t_name, close = choose_outline({k: v[0] for k, v in refined.items()})
        if t_name in REGULAR_OUTLINES:
            chosen = regular_choice(r, blocked_px, t_name, refined)
            if chosen != t_name:  # the corners overruled the IoU: the IoU's choice stays a credible reading
                close = (t_name,) + tuple(k for k in close if k != chosen)
                t_name = chosen
        t_iou, t_scale, t_pose = refined[t_name]
        if t_name in REGULAR_OUTLINES:
            t_pose = harmonic_pose(r, blocked_px, t_name, t_scale, t_pose, top_face())
        return FootprintFit(kitting_shape(t_name, t_scale, 1.0), t_pose, t_name, t_iou, scores, close,
                            (cx, cy, rad))
    if hidden:  # the outline of what is seen is the visible part only: add the covered part of its hull
        found, _ = cv2.findContours(r.observed | hull, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        cont = max(found, key=cv2.contourArea)
    poly = cv2.approxPolyDP(cont, POLY_SIMPLIFY_M / RASTER_M, True)[:, 0, :].astype(np.float64)
    pts = r.origin + (poly + 0.5) * RASTER_M
    region = _largest_polygon(shapely.make_valid(Polygon(pts)) if len(pts) >= 3 else Polygon())
    if region is None:
        return None
    region = shapely.geometry.polygon.orient(region)
    iou = float(r.ious(r.rasterise(region)[None])[0])
    if iou < MIN_FIT_IOU:
        return None
    cen = region.centroid
    verts = [(round(x - cen.x, 6), round(y - cen.y, 6)) for x, y in region.exterior.coords[:-1]]
    return FootprintFit(Prism(tuple(verts), 1.0), Pose2D(cen.x, cen.y, 0.0), "polygon", iou, scores)


def _largest_polygon(geom) -> Polygon | None:
    """The largest polygon (holes dropped) of a geometry, e.g. of a simplified outline that
    crosses itself (``make_valid`` cuts it in pieces at the crossings); None if it has none."""
    polys = [g for g in getattr(geom, "geoms", [geom]) if g.geom_type == "Polygon" and g.area > 0]
    polys += [p for g in getattr(geom, "geoms", []) if g.geom_type == "MultiPolygon" for p in g.geoms]
    if not polys:
        return None
    return Polygon(max(polys, key=lambda g: g.area).exterior)
