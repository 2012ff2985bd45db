"""The bounded rectangle fit against the verdicts of the previous fit (Nelder-Mead polishing,
stored in tests/data) and against an independent shapely check of every rectangle it accepts."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from lgmcts.goals import Goal
from lgmcts.patterns import RECT_MIN_SIDE_M, RECT_TOL_M, check_rectangle, fit_rectangle
from lgmcts.patterns import rectangle as rect_mod
from lgmcts.patterns import rectangle_polish as rp

from pattern_scenes import scene_at

GOLDEN = json.loads((Path(__file__).parents[1] / "data" / "rectangle_fit_old_verdicts.json").read_text())
CASES = [(np.array(c["points"]), c["old_ok"], c["old_score_m"]) for c in GOLDEN["cases"]]
AGREE_MARGIN_M = 5e-5  # old passes with a score this close to the tolerance may go either way


def passes(fit) -> bool:
    return bool(min(fit.sides) >= RECT_MIN_SIDE_M - 1e-9 and fit.boundary.max() <= RECT_TOL_M
                and fit.corner_gaps.max() <= RECT_TOL_M)


def assert_witness(pts: np.ndarray, fit) -> None:
    """The returned corners form a rectangle with sides >= RECT_MIN_SIDE_M, every centre within
    RECT_TOL_M of its boundary and a centre within RECT_TOL_M of each corner (shapely)."""
    c = fit.corners
    sides = [float(np.hypot(*(c[(k + 1) % 4] - c[k]))) for k in range(4)]
    assert min(sides) >= RECT_MIN_SIDE_M - 1e-9
    for k in range(4):  # right angles
        a, b = c[(k + 1) % 4] - c[k], c[(k + 2) % 4] - c[(k + 1) % 4]
        assert abs(a @ b) <= 1e-9 * max(1e-12, np.hypot(*a) * np.hypot(*b))
    ring = Polygon(c).exterior
    for x, y in pts:
        assert ring.distance(Point(x, y)) <= RECT_TOL_M + 1e-12
    for x, y in c:
        assert min(Point(x, y).distance(Point(p)) for p in pts) <= RECT_TOL_M + 1e-12


def test_the_stored_cases_cover_passes_failures_and_the_hard_band():
    hard = GOLDEN["cases"][:260]
    assert sum(c["old_ok"] for c in hard) > 100 and sum(not c["old_ok"] for c in hard) > 80
    assert sum(abs(c["old_score_m"] - RECT_TOL_M) < 5e-4 for c in hard) > 20  # near the tolerance


def test_every_arrangement_the_old_fit_passed_still_passes():
    missed = []
    for pts, old_ok, old_score in CASES:
        if old_ok and not passes(fit_rectangle(pts)):
            missed.append(old_score)
    assert all(RECT_TOL_M - s < AGREE_MARGIN_M for s in missed), missed
    assert len(missed) <= 2, missed


def test_every_pass_is_witnessed_by_the_returned_rectangle():
    newly = 0
    for pts, old_ok, _ in CASES:
        fit = fit_rectangle(pts)
        if passes(fit):
            assert_witness(pts, fit)
            newly += not old_ok
    assert newly <= 10  # old misses (local minima of Nelder-Mead) that the new search finds


def test_clear_old_failures_still_fail():
    for pts, old_ok, old_score in CASES:
        if not old_ok and old_score > 1.5 * RECT_TOL_M:
            assert not passes(fit_rectangle(pts)), old_score


def test_lower_bound_is_below_every_rectangle_score():
    rng = np.random.default_rng(5)
    for pts, _, old_score in CASES:
        bound = rect_mod._lower_bound(pts)
        assert bound <= old_score + 1e-12 and bound <= fit_rectangle(pts).score + 1e-12
        # and below the score of random rectangles near the points (any orientation and size)
        for _ in range(8):
            theta = rng.uniform(0, math.pi)
            c, s = math.cos(theta), math.sin(theta)
            pu, pv = pts @ [c, s], pts @ [-s, c]
            u = np.sort(rng.uniform(pu.min() - 0.03, pu.max() + 0.03, 2))
            v = np.sort(rng.uniform(pv.min() - 0.03, pv.max() + 0.03, 2))
            boundary, gaps, *_ = rect_mod._measure(np.array([theta, u[0], u[1], v[0], v[1]]), pts)
            assert bound <= max(boundary.max(), gaps.max()) + 1e-12


def test_the_fit_is_bounded(monkeypatch):
    calls = []
    real = rp.scores

    def counting(x, *args, **kwargs):
        calls.append(len(x))
        return real(x, *args, **kwargs)

    monkeypatch.setattr(rp, "scores", counting)
    starts = rect_mod._SCAN_KEEP + rect_mod._BOX_KEEP
    biggest = max(rect_mod._BOX_KEEP * 2 + rect_mod._SCAN_ANGLES,
                  starts * len(rp.NEWTON_ACTIVE) * len(rp.NEWTON_DAMPING))
    worst = 0
    for pts, _, _ in CASES:
        calls.clear()
        fit_rectangle(pts)
        worst = max(worst, len(calls))
        assert max(calls, default=0) <= biggest
    assert 1 + rp.NEWTON_ITERATIONS >= worst > 2  # some case did search, none beyond the bound


def test_a_start_with_two_members_sharing_a_centre_is_judged_quickly_and_fails():
    # five members, two stacked (same centre), the rest loosely spread: no rectangle
    pts = [(0.45, -0.12), (0.61, 0.04), (0.52, 0.21), (0.37, 0.03), (0.45, -0.12)]
    r = check_rectangle(Goal("rectangle", tuple(range(5))), scene_at(pts))
    assert not r.ok and r.metrics["score_m"] > RECT_TOL_M


@pytest.mark.parametrize("seed", range(4))
def test_noisy_rectangles_within_the_tolerance_pass_with_a_witness(seed):
    rng = np.random.default_rng(100 + seed)
    for _ in range(40):
        n = int(rng.integers(4, 9))
        w, h = rng.uniform(0.07, 0.3, size=2)
        corners = np.array([(0, 0), (w, 0), (w, h), (0, h)])
        extra = [corners[s] + rng.uniform(0.2, 0.8) * (corners[(s + 1) % 4] - corners[s])
                 for s in rng.integers(0, 4, size=n - 4)]
        pts = np.vstack([corners, np.array(extra).reshape(-1, 2)])
        ang = rng.uniform(0, 2 * math.pi, size=n)
        pts = pts + (0.019 * np.sqrt(rng.uniform(0, 1, size=n)))[:, None] * np.c_[np.cos(ang), np.sin(ang)]
        fit = fit_rectangle(pts)
        assert passes(fit)
        assert_witness(pts, fit)


def test_a_repeated_centre_keeps_the_lower_bound_and_the_verdict():
    # the fit searches over the distinct centres; the lower bound keeps the mean of all of them
    rng = np.random.default_rng(5)
    for pts, _, _ in CASES[:60]:
        stacked = np.vstack([pts, pts[:1], pts[-1:]])
        distinct = rect_mod._distinct(stacked)
        assert np.array_equal(distinct, pts) or len(np.unique(pts, axis=0)) < len(pts)
        assert rect_mod._lower_bound(distinct, stacked.mean(axis=0)) == rect_mod._lower_bound(stacked)
        order = rng.permutation(len(stacked))
        fit, ref = fit_rectangle(stacked[order]), fit_rectangle(pts)
        assert passes(fit) == passes(ref)
