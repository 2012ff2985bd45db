"""Which of two near catalogue outlines an object is: the IoU gain about its measured midpoint.

A five-pointed star and a five-petalled flower share their symmetry and their outer and inner
radii (the star's notches lie at 0.42 of its tips, the flower's at 0.44); the star's edges
are straight and its tips sharp, the flower's petals round. Seen through the camera, whose
samples lie about 2 mm apart at 0.7 m, the star loses what is narrower than a sample: the
last few millimetres of its 36-degree tips go unseen, and the closing of the observed
raster (:func:`lgmcts.perception.fit.observed_raster`) rounds its notches. A star thus looks
rounder than it is, more like a flower; a flower, round already, never looks like a star. The
IoU difference between the two outlines fitted to the same view does not centre on 0 between
the classes: on the development scenes the star's IoU minus the flower's is +0.020 on average
for stars (as low as -0.022 for small stars far from the camera) and -0.050 for flowers
(never above -0.022). The plain rule "the higher IoU names it" called one small far star in
eight a flower.

For each such pair, ``NEAR_OUTLINES`` holds the midpoint between the two classes' mean IoU
gains and the spread (standard deviation) within a class, measured on the development
scenes (223 stars and 222 flowers: elgr-v1 dev tasks 0-199 seen as ``bench run --perceive
realistic --seed 0`` sees them first, and small stars and flowers far from the camera, layouts
100-129 of ``tests/perception/test_perception_names.py``'s kind). :func:`near_outline_evidence`
is the gain about the midpoint in units of the spread (positive: the first outline);
:func:`choose_outline` names the object by its sign and reports the other name as ambiguous
when it lies within ``NEAR_AMBIGUOUS_Z`` of 0 (on those scenes: 2 stars of 223 on the wrong
side, both reported; 23 of the 445 reported). Pairs not in the table keep the IoU rule (another
outline within ``OUTLINE_AMBIGUOUS_IOU`` of the best is reported as ambiguous).

The region's solidity (area over that of its convex hull: 0.61 for stars, 0.70 for flowers on
average) was tried as a second measure and left out: the stars that look like flowers are as
solid as flowers (the same rounding), and adding it put 4 stars instead of 2 on the wrong side.

>>> round(near_outline_evidence("star", "flower", iou_gain=0.020), 1)  # a star's mean
2.5
>>> round(near_outline_evidence("flower", "star", iou_gain=0.050), 1)  # a flower's
2.5
"""

from __future__ import annotations

# (first, second): (midpoint, spread) of the IoU gain of the first over the second. Dev (223 stars,
# 222 flowers): star minus flower +0.020 (sd 0.017) for stars, -0.050 (sd 0.010) for flowers.
NEAR_OUTLINES = {("star", "flower"): (-0.015, 0.014)}
NEAR_AMBIGUOUS_Z = 1.0  # evidence closer to 0 than this: both names are reported
OUTLINE_AMBIGUOUS_IOU = 0.01  # other pairs: another outline this close in IoU to the best is reported


def near_pair(a: str, b: str) -> bool:
    """Whether outlines ``a`` and ``b`` are a pair of :data:`NEAR_OUTLINES` (either order)."""
    return (a, b) in NEAR_OUTLINES or (b, a) in NEAR_OUTLINES


def near_outline_evidence(first: str, second: str, *, iou_gain: float) -> float:
    """Evidence (in spreads, positive: ``first``) that the object is ``first`` rather than
    ``second``, a pair of :data:`NEAR_OUTLINES` (either order); ``iou_gain``: IoU of ``first``
    minus that of ``second``, both fitted to the same view."""
    if (first, second) not in NEAR_OUTLINES:
        return -near_outline_evidence(second, first, iou_gain=-iou_gain)
    mid, spread = NEAR_OUTLINES[(first, second)]
    return (iou_gain - mid) / spread


def choose_outline(ious: dict[str, float]) -> tuple[str, tuple[str, ...]]:
    """(name, ambiguous) among fitted outlines ``ious`` (name -> IoU with the observed region):
    the best by IoU, unless its rival of :data:`NEAR_OUTLINES` has the evidence of
    :func:`near_outline_evidence` (the best's lead is below the pair's midpoint); ``ambiguous``
    names the other when the evidence lies within ``NEAR_AMBIGUOUS_Z`` of 0, or, for other
    pairs, an outline within ``OUTLINE_AMBIGUOUS_IOU`` of the best.

    >>> choose_outline({"flower": 0.81, "star": 0.80, "pentagon": 0.75})  # a flower's lead below the midpoint
    ('star', ('flower',))
    >>> choose_outline({"flower": 0.80, "star": 0.805})
    ('star', ())
    >>> choose_outline({"flower": 0.86, "star": 0.80})
    ('flower', ())
    >>> choose_outline({"hexagon": 0.90, "pentagon": 0.895})
    ('hexagon', ('pentagon',))
    """
    order = sorted(ious, key=lambda k: -ious[k])
    best = order[0]
    for other in order[1:]:
        if not near_pair(best, other):
            continue
        z = near_outline_evidence(best, other, iou_gain=ious[best] - ious[other])
        name, rival = (best, other) if z > 0 else (other, best)
        return name, ((rival,) if abs(z) < NEAR_AMBIGUOUS_Z else ())
    close = tuple(k for k in order[1:] if ious[k] >= ious[best] - OUTLINE_AMBIGUOUS_IOU)
    return best, close[:1]
