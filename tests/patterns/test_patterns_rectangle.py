import math

import numpy as np
import pytest

from lgmcts.goals import Goal
from lgmcts.patterns import RECT_TOL_M, check_rectangle, fit_rectangle

from pattern_scenes import rot, scene_at

SQUARE = [(0.4, -0.1), (0.6, -0.1), (0.6, 0.1), (0.4, 0.1)]
RECT8 = [(0.35, -0.15), (0.65, -0.15), (0.65, 0.15), (0.35, 0.15), (0.5, -0.15), (0.5, 0.15), (0.65, 0.0), (0.35, 0.0)]


def goal(n):
    return Goal("rectangle", tuple(range(n)))


@pytest.mark.parametrize("angle", [0.0, 0.25, math.pi / 4, 1.0, 1.5])
@pytest.mark.parametrize("pts", [SQUARE, RECT8], ids=["square4", "rect8"])
def test_rectangles_of_any_orientation_pass(pts, angle):
    r = check_rectangle(goal(len(pts)), scene_at(rot(pts, angle)))
    assert r.ok, r.reason
    assert r.metrics["score_m"] < 1e-6


@pytest.mark.parametrize("angle", [0.0, 0.4])
def test_side_midpoint_offset_boundary(angle):
    # Four corners of a 0.2 m square and a fifth centre pushed out of the bottom side by e.
    # Moving that side out by e/2 balances the fifth centre's boundary distance (e/2) against
    # the corners' distance to the moved corners (e/2): the best fit scores e/2.
    for e, ok in ((2 * RECT_TOL_M - 0.001, True), (2 * RECT_TOL_M + 0.001, False)):
        pts = np.array(SQUARE + [(0.5, -0.1 - e)])
        r = check_rectangle(goal(5), scene_at(rot(pts, angle)))
        assert r.ok is ok, (e, r.reason, r.metrics)
    assert "tolerance 0.020 m" in r.reason or "corner" in r.reason


def test_missing_corner_fails_with_corner_reason():
    # an L of six centres on two sides: no centre near the fourth corner
    pts = [(0.4, -0.1), (0.5, -0.1), (0.6, -0.1), (0.4, 0.0), (0.4, 0.1), (0.5, 0.1)]
    r = check_rectangle(goal(6), scene_at(pts))
    assert not r.ok
    assert "no object is within 0.020 m of the rectangle corner at (" in r.reason, r.reason
    assert "the nearest, object" in r.reason


def test_centre_in_the_middle_fails_with_boundary_reason():
    pts = SQUARE + [(0.5, 0.0)]
    r = check_rectangle(goal(5), scene_at(pts))
    assert not r.ok
    assert "object 4 is 0.1000 m from the boundary" in r.reason


def test_collinear_centres_are_not_a_rectangle():
    r = check_rectangle(goal(4), scene_at([(0.5, -0.3 + 0.2 * k) for k in range(4)]))
    assert not r.ok and "a rectangle needs sides of at least" in r.reason


def test_parallelogram_fails():
    pts = [(0.4, -0.1), (0.6, -0.1), (0.7 - 0.02, 0.1), (0.5 - 0.02, 0.1)]  # parallelogram
    assert not check_rectangle(goal(4), scene_at(pts)).ok


def test_fit_is_deterministic():
    rng = np.random.default_rng(0)
    pts = np.array(RECT8) + rng.normal(0, 0.012, size=(8, 2))
    a, b = fit_rectangle(pts), fit_rectangle(pts)
    assert a.score == b.score and np.array_equal(a.corners, b.corners)


@pytest.mark.parametrize("noise_m", [0.009, 0.018])
def test_no_false_negatives_when_a_witness_rectangle_exists(noise_m):
    # Members on a random rectangle, each moved by at most noise_m: that rectangle scores at most
    # noise_m <= RECT_TOL_M, so the check must find a rectangle within tolerance.
    rng = np.random.default_rng(int(noise_m * 1e4))
    for _ in range(150):
        n = int(rng.integers(4, 11))
        w, h = rng.uniform(0.08, 0.35, size=2)
        corners = np.array([(0, 0), (w, 0), (w, h), (0, h)])
        extra = []
        for _ in range(n - 4):
            side = int(rng.integers(4))
            a, b = corners[side], corners[(side + 1) % 4]
            extra.append(a + rng.uniform(0.2, 0.8) * (b - a))
        pts = np.vstack([corners, np.array(extra).reshape(-1, 2)])
        ang = rng.uniform(0, 2 * np.pi, size=n)
        pts = pts + (noise_m * np.sqrt(rng.uniform(0, 1, size=n)))[:, None] * np.c_[np.cos(ang), np.sin(ang)]
        pts = rot(pts - pts.mean(axis=0) + (0.5, 0.0), rng.uniform(0, np.pi))
        r = check_rectangle(goal(n), scene_at(pts))
        assert r.ok, (r.reason, pts.tolist())
