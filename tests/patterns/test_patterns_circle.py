import math

import numpy as np
import pytest

from lgmcts.goals import Goal
from lgmcts.patterns import CIRCLE_MAX_GAP_FACTOR, CIRCLE_MIN_RADIUS_M, CIRCLE_TOL_M, check_circle

from pattern_scenes import scene_at


def ring(n, radius=0.12, centre=(0.5, 0.0), phase=0.2, angles=None):
    ang = np.linspace(0, 2 * math.pi, n, endpoint=False) + phase if angles is None else np.asarray(angles)
    return np.c_[centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang)]


def goal(n):
    return Goal("circle", tuple(range(n)))


@pytest.mark.parametrize("n", [3, 4, 6, 8])
def test_even_rings_pass(n):
    r = check_circle(goal(n), scene_at(ring(n)))
    assert r.ok, r.reason
    assert r.metrics["radius_m"] == pytest.approx(0.12)


def test_collinear_centres_fail_cleanly():
    r = check_circle(goal(4), scene_at([(0.5, -0.3 + 0.1 * k) for k in range(4)]))
    assert not r.ok and "collinear" in r.reason


def test_radial_offset_boundary():
    # 8 members; one pushed out radially by e. The algebraic fit absorbs part of it, so find the
    # residual from the check itself and compare against the tolerance on both sides.
    def residual(e):
        pts = ring(8)
        pts[0] += e * (pts[0] - [0.5, 0.0]) / 0.12
        return check_circle(goal(8), scene_at(pts))

    lo, hi = 0.0, 0.1  # bisection for the offset whose residual equals the tolerance
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if residual(mid).metrics["max_residual_m"] < CIRCLE_TOL_M else (lo, mid)
    inside, outside = residual(lo - 1e-4), residual(hi + 1e-4)
    assert inside.ok and not outside.ok
    assert "from the fitted circle" in outside.reason and "tolerance 0.020 m" in outside.reason
    assert 0.02 < hi < 0.04  # the fit moves towards the outlier but not all the way


def test_minimum_radius_boundary():
    ok = check_circle(goal(3), scene_at(ring(3, radius=CIRCLE_MIN_RADIUS_M + 0.0005)))
    small = check_circle(goal(3), scene_at(ring(3, radius=CIRCLE_MIN_RADIUS_M - 0.0005)))
    assert ok.ok
    assert not small.ok and "radius 0.0395 m, below the minimum 0.040 m" in small.reason


def test_objects_bunched_on_one_side_fail_the_gap_rule():
    n = 6
    even = 2 * math.pi / n
    limit = CIRCLE_MAX_GAP_FACTOR * even
    # five members evenly on an arc so that the remaining gap is just under / over the limit
    for gap, ok in ((limit - 0.01, True), (limit + 0.01, False)):
        step = (2 * math.pi - gap) / (n - 1)
        r = check_circle(goal(n), scene_at(ring(n, angles=np.arange(n) * step)))
        assert r.ok is ok, r.reason
        assert r.metrics["max_gap_rad"] == pytest.approx(gap)
    assert "largest angular gap" in r.reason


def test_three_points_on_a_short_arc_fail_the_gap_rule():
    r = check_circle(goal(3), scene_at(ring(3, angles=[0.0, 0.4 * math.pi, 0.8 * math.pi])))
    assert not r.ok and "not spread around" in r.reason
