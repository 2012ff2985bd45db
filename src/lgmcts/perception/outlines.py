"""Which of two near catalogue outlines an object is: the evidence beyond the IoU.

A five-pointed star and a five-petalled flower share their symmetry and their outer and inner
radii (the star's notches lie at 0.42 of its tips, the flower's at 0.44); the star's edges
are straight and its tips sharp, the flower's petals round. Seen through the camera, whose
samples lie about 2 mm apart at 0.7 m, the star loses what is narrower than a sample: the
last few millimetres of its 36-degree tips go unseen, and the closing of the observed
raster (:func:`lgmcts.perception.fit.observed_raster`) rounds its notches. A star thus looks
rounder than it is, more like a flower; a flower, round already, never looks like a star. The
IoU difference between the two outlines fitted to the same view does not centre on 0: on the
development scenes the star's IoU minus the flower's is about +0.02 for stars (as low as
-0.016 for small stars far from the camera) and -0.05 for flowers (never above -0.02). The
plain rule "the higher IoU names it" thus calls one small far star in eight a flower.

For each such pair, ``NEAR_OUTLINES`` holds two measures, each as the midpoint between the
two classes' means and the spread (standard deviation) within a class, measured on the
development scenes (elgr-v1 dev tasks seen as ``bench run --perceive realistic`` sees them,
noise seeds 0-2, and small stars and flowers far from the camera):

* the IoU gain of the first (pointed) outline over the second;
* the solidity of the observed region (its area over that of its convex hull): a star's deep
  notches leave it about 0.61, a flower's about 0.69, whatever their size.

:func:`near_outline_evidence` sums the two in units of their spreads (positive: the first
outline); the solidity is not used when over a third of the boundary is where the view ends
(``OPEN_SOLIDITY``, or objects on top hide part of it: the region's hull is not the object's), and the IoU gain then
counts twice. :func:`choose_outline` names the object by the sign of the sum and reports the
other name as ambiguous when the sum lies within ``NEAR_AMBIGUOUS_Z`` of 0. Pairs not in the
table keep the IoU rule (another outline within ``OUTLINE_AMBIGUOUS_IOU`` of the best is
reported as ambiguous).

>>> round(near_outline_evidence("star", "flower", iou_gain=0.020, solidity=0.610), 1)  # a star's means
3.9
>>> round(near_outline_evidence("flower", "star", iou_gain=0.050, solidity=0.696), 1)  # a flower's
3.9
"""

from __future__ import annotations

import cv2
import numpy as np

# (first, second): {"iou_gain": (midpoint, spread), "solidity": (midpoint, spread)}; the first is the
# pointed (less solid) outline. Dev (190 stars, 163 flowers): IoU gain +0.020 (sd 0.017) for stars,
# -0.050 (sd 0.010) for flowers; solidity 0.610 (sd 0.037) and 0.696 (sd 0.023).
NEAR_OUTLINES = {("star", "flower"): {"iou_gain": (-0.015, 0.014), "solidity": (0.653, 0.030)}}
NEAR_AMBIGUOUS_Z = 1.0  # evidence sums closer to 0 than this: both names are reported
OUTLINE_AMBIGUOUS_IOU = 0.01  # other pairs: another outline this close in IoU to the best is reported
OPEN_SOLIDITY = 0.35  # of the boundary next to unknown parts: the solidity of what is seen is not the object's
# (dev: stars and flowers with 0.25 to 0.30 of it open keep the solidity of those seen whole)


def solidity(observed: np.ndarray) -> float | None:
    """Area of the largest region of a 0/1 image over the area of its convex hull (raster pixels);
    None for an empty image.

    >>> img = np.zeros((20, 20), np.uint8); img[5:15, 5:15] = 1
    >>> round(solidity(img), 2)
    1.23
    """
    found, _ = cv2.findContours(np.ascontiguousarray(observed, np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not found:
        return None
    hull = cv2.contourArea(cv2.convexHull(max(found, key=cv2.contourArea)))
    return float(np.count_nonzero(observed)) / hull if hull > 0 else None


def near_outline_evidence(first: str, second: str, *, iou_gain: float, solidity: float | None) -> float:
    """Evidence (in spreads, positive: ``first``) that the object is ``first`` rather than
    ``second``, a pair of :data:`NEAR_OUTLINES` (either order). ``iou_gain``: IoU of ``first``
    minus that of ``second``; ``solidity``: of the observed region (None: not to be judged, the
    IoU gain counts twice)."""
    if (first, second) not in NEAR_OUTLINES:
        return -near_outline_evidence(second, first, iou_gain=-iou_gain, solidity=solidity)
    (g_mid, g_sd), (s_mid, s_sd) = NEAR_OUTLINES[(first, second)]["iou_gain"], NEAR_OUTLINES[(first, second)]["solidity"]
    z_iou = (iou_gain - g_mid) / g_sd
    return 2 * z_iou if solidity is None else z_iou + (s_mid - solidity) / s_sd


def near_pair(a: str, b: str) -> bool:
    """Whether outlines ``a`` and ``b`` are a pair of :data:`NEAR_OUTLINES` (either order)."""
    return (a, b) in NEAR_OUTLINES or (b, a) in NEAR_OUTLINES


def choose_outline(ious: dict[str, float], *, solidity: float | None) -> tuple[str, tuple[str, ...]]:
    """(name, ambiguous) among fitted outlines ``ious`` (name -> IoU with the observed region):
    the best by IoU, unless its nearest rival in :data:`NEAR_OUTLINES` (within the table's
    reach, 3 spreads of its IoU gain) has the evidence of :func:`near_outline_evidence`;
    ``ambiguous`` names the other when the evidence lies within ``NEAR_AMBIGUOUS_Z`` of 0, or,
    for other pairs, an outline within ``OUTLINE_AMBIGUOUS_IOU`` of the best.

    >>> choose_outline({"star": 0.80, "flower": 0.81, "pentagon": 0.75}, solidity=0.60)
    ('star', ())
    >>> choose_outline({"star": 0.80, "flower": 0.81, "pentagon": 0.75}, solidity=None)
    ('star', ('flower',))
    >>> choose_outline({"star": 0.80, "flower": 0.82, "pentagon": 0.75}, solidity=0.70)
    ('flower', ())
    >>> choose_outline({"hexagon": 0.90, "pentagon": 0.895}, solidity=0.95)
    ('hexagon', ('pentagon',))
    """
    order = sorted(ious, key=lambda k: -ious[k])
    best = order[0]
    for other in order[1:]:
        if not near_pair(best, other):
            continue
        (g_mid, g_sd) = NEAR_OUTLINES.get((best, other), NEAR_OUTLINES.get((other, best)))["iou_gain"]
        if ious[best] - ious[other] > abs(g_mid) + 3 * g_sd:
            break  # too far apart in IoU for the other evidence to overturn
        z = near_outline_evidence(best, other, iou_gain=ious[best] - ious[other], solidity=solidity)
        name, rival = (best, other) if z > 0 else (other, best)
        return name, ((rival,) if abs(z) < NEAR_AMBIGUOUS_Z else ())
    close = tuple(k for k in order[1:] if ious[k] >= ious[best] - OUTLINE_AMBIGUOUS_IOU)
    return best, close[:1]
