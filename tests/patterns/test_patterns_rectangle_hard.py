"""The rectangle check on the hard cases: members stacked on one another (shared centres), near
misses on both sides of the tolerance, degenerate inputs, and invariance of the verdict under
permutations of the members and rigid motions of the table (hypothesis).

Near misses use an arrangement whose best score is known in closed form: the four corners of a
``w x h`` rectangle and a member pushed ``e`` out of the bottom side's middle. The best rectangle
moves that side out by ``e / 2`` (the minimax line through the side's three centres), which puts
the two bottom corners ``e / 2`` from their centres: it scores ``e / 2``, so the check passes for
``e < 2 RECT_TOL_M`` and fails above. A member stacked on a corner member adds a second centre
at the same place and changes nothing.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lgmcts.goals import Goal
from lgmcts.patterns import RECT_MIN_SIDE_M, RECT_TOL_M, check_rectangle, fit_rectangle

from pattern_scenes import scene_at

MARGIN_M = 0.001  # near misses sit this far either side of the tolerance
FIT_SLACK_M = 5e-5  # the fit is a bounded search: its score may sit this far above the optimum


def pushed(w: float, h: float, e: float, *, stacked: int | None = None) -> np.ndarray:
    """Corners of a ``w x h`` rectangle at the origin, a member ``e`` below the bottom side's middle,
    and (``stacked``) a copy of corner ``stacked``: a member resting on it, sharing its centre."""
    pts = [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (w / 2, -e)]
    if stacked is not None:
        pts.append(pts[stacked])
    return np.array(pts)


def placed(pts: np.ndarray, angle: float, dx: float, dy: float, order=None) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    out = pts @ np.array([[c, s], [-s, c]]) + np.array([0.5 + dx, dy])
    return out if order is None else out[list(order)]


def verdict(pts) -> bool:
    return check_rectangle(Goal("rectangle", tuple(range(len(pts)))), scene_at(pts)).ok


@pytest.mark.parametrize("stacked", [None, 0, 2])
@pytest.mark.parametrize("w,h", [(0.2, 0.15), (0.12, 0.3)])  # sides well above e (a small square has others)
def test_near_misses_either_side_of_the_tolerance(w, h, stacked):
    inside = pushed(w, h, 2 * RECT_TOL_M - 2 * MARGIN_M, stacked=stacked)
    outside = pushed(w, h, 2 * RECT_TOL_M + 2 * MARGIN_M, stacked=stacked)
    fit = fit_rectangle(placed(inside, 0.3, 0.0, 0.0))
    assert fit.score <= RECT_TOL_M - MARGIN_M + FIT_SLACK_M  # the closed-form optimum is found
    assert verdict(placed(inside, 0.3, 0.0, 0.0))
    assert not verdict(placed(outside, 0.3, 0.0, 0.0))
    assert fit_rectangle(placed(outside, 0.3, 0.0, 0.0)).score >= RECT_TOL_M + MARGIN_M - 1e-9  # no better exists


def test_a_corner_member_pushed_out_diagonally():
    # a 0.2 m square of 8 members with one corner member moved by (d, d): half a tolerance is absorbed
    # (the corner within d sqrt(2) < tol), 2.5 tolerances cannot be (the sides' other members pin them)
    sq = np.array([(0.0, 0.0), (0.2, 0.0), (0.2, 0.2), (0.0, 0.2), (0.1, 0.0), (0.2, 0.1), (0.1, 0.2), (0.0, 0.1)])
    for d, ok in ((0.5 * RECT_TOL_M, True), (2.5 * RECT_TOL_M, False)):
        pts = sq.copy()
        pts[2] += d
        assert verdict(placed(pts, 0.7, 0.0, 0.0)) is ok, d


def test_a_start_with_stacked_members_is_judged_and_fails():
    # five scattered members, a sixth stacked on the second (its centre), as on a start with a stack
    pts = np.array([(0.41, -0.2), (0.58, -0.05), (0.47, 0.12), (0.36, 0.02), (0.62, 0.22), (0.58, -0.05)])
    r = check_rectangle(Goal("rectangle", tuple(range(6))), scene_at(pts))
    assert not r.ok and r.metrics["score_m"] > RECT_TOL_M


def test_two_stacks_and_one_pile_are_not_rectangles():
    pile = np.array([(0.5, 0.0)] * 5)
    r = check_rectangle(Goal("rectangle", tuple(range(5))), scene_at(pile))
    assert not r.ok and "a rectangle needs sides of at least" in r.reason
    two = np.array([(0.4, 0.0), (0.4, 0.0), (0.6, 0.1), (0.6, 0.1)])  # two stacks of two: a segment
    assert not verdict(two)
    three = np.array([(0.4, 0.0), (0.4, 0.0), (0.6, 0.0), (0.6, 0.2)])  # three distinct centres, 4 members
    assert not verdict(three)


def test_a_tiny_rectangle_below_the_minimum_side_fails_on_the_side():
    pts = np.array([(0.5, 0.0), (0.5 + RECT_MIN_SIDE_M / 2, 0.0), (0.5 + RECT_MIN_SIDE_M / 2, 0.1), (0.5, 0.1)])
    # the centres are 2.5 cm apart across: the fit may widen the rectangle to 5 cm (1.25 cm each side)
    assert verdict(pts)
    narrow = np.array([(0.5, 0.0), (0.5, 0.0), (0.5, 0.1), (0.5, 0.1)])  # zero width: 2.5 cm > tol each side
    assert not verdict(narrow)


MOTIONS = st.tuples(st.floats(0.0, 2 * math.pi), st.floats(-0.05, 0.05), st.floats(-0.1, 0.1))


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(motion=MOTIONS, e_frac=st.sampled_from([0.0, 0.5, 0.9, 1.1, 1.5]), stacked=st.sampled_from([None, 1, 3]),
       order=st.permutations(range(6)))
def test_the_verdict_is_invariant_under_permutations_and_rigid_motions(motion, e_frac, stacked, order):
    pts = pushed(0.2, 0.12, 2 * RECT_TOL_M * e_frac, stacked=stacked if stacked is not None else 0)
    moved = placed(pts, *motion, order=order)
    assert verdict(moved) is (e_frac < 1.0), (motion, e_frac, order)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), motion=MOTIONS)
def test_noisy_rectangles_keep_their_verdict_when_moved_and_reordered(seed, motion):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 9))
    w, h = rng.uniform(0.08, 0.3, size=2)
    corners = np.array([(0, 0), (w, 0), (w, h), (0, h)])
    extra = [corners[s] + rng.uniform(0.2, 0.8) * (corners[(s + 1) % 4] - corners[s])
             for s in rng.integers(0, 4, n - 4)]
    pts = np.vstack([corners, np.array(extra).reshape(-1, 2)])
    ang = rng.uniform(0, 2 * math.pi, size=n)
    pts = pts + (0.015 * np.sqrt(rng.uniform(0, 1, size=n)))[:, None] * np.c_[np.cos(ang), np.sin(ang)]
    assert verdict(placed(pts, 0.0, 0.0, 0.0))  # every member within 1.5 cm of a rectangle: a pass
    assert verdict(placed(pts, *motion, order=rng.permutation(n)))
