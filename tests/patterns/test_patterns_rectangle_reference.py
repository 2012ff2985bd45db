"""The rectangle fit against an independent brute-force reference, on random and adversarial
point sets (hypothesis), and the pieces of its Gauss-Newton polish against plain numpy.

The reference shares no code with :mod:`lgmcts.patterns.rectangle`: it parametrises a rectangle
by centre, size and orientation, scores it with point-to-segment distances, and searches a grid
of orientations (every 3 degrees) with Nelder-Mead (scipy) on the offsets at each, then in all
five parameters from the best few. Any rectangle the fit accepts is checked with shapely.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize
from shapely.geometry import Point, Polygon

from lgmcts.patterns import RECT_MIN_SIDE_M, RECT_TOL_M, fit_rectangle
from lgmcts.patterns import rectangle_polish as rp

CHANGED = json.loads((Path(__file__).parents[1] / "data" / "rectangle_fit_changed_verdicts.json").read_text())
REF_MARGIN_M = 1e-4  # the reference finds a rectangle this far inside the tolerance: the fit must pass
KINDS = ("noisy", "stacked", "pushed", "collinear", "duplicates", "few centres", "tiny", "huge")


def passes(fit) -> bool:
    return bool(min(fit.sides) >= RECT_MIN_SIDE_M - 1e-9 and fit.boundary.max() <= RECT_TOL_M
                and fit.corner_gaps.max() <= RECT_TOL_M)


def assert_witness(pts: np.ndarray, corners: np.ndarray) -> None:
    """``corners`` form a rectangle with sides >= RECT_MIN_SIDE_M, every centre within
    RECT_TOL_M of its boundary and a centre within RECT_TOL_M of each corner (shapely)."""
    sides = [float(np.hypot(*(corners[(k + 1) % 4] - corners[k]))) for k in range(4)]
    assert min(sides) >= RECT_MIN_SIDE_M - 1e-9
    for k in range(4):
        a, b = corners[(k + 1) % 4] - corners[k], corners[(k + 2) % 4] - corners[(k + 1) % 4]
        assert abs(a @ b) <= 1e-9 * np.hypot(*a) * np.hypot(*b)
    ring = Polygon(corners).exterior
    assert max(ring.distance(Point(x, y)) for x, y in pts) <= RECT_TOL_M + 1e-12
    assert max(min(Point(c).distance(Point(p)) for p in pts) for c in corners) <= RECT_TOL_M + 1e-12


def ref_corners(q: np.ndarray) -> np.ndarray:
    """Corners of the rectangle ``q = (theta, cx, cy, w, h)``, counter-clockwise."""
    theta, cx, cy, w, h = q
    c, s = math.cos(theta), math.sin(theta)
    local = np.array([(-w, -h), (w, -h), (w, h), (-w, h)]) * 0.5
    return local @ np.array([[c, s], [-s, c]]) + (cx, cy)


def ref_score(q: np.ndarray, pts: np.ndarray) -> float:
    """Worst of every centre's distance to the four sides (segments) and every corner's
    distance to its nearest centre, plus 100 per metre a side falls short of RECT_MIN_SIDE_M."""
    corners = ref_corners(q)
    a, b = corners, np.roll(corners, -1, axis=0)  # segments a -> b
    ab = b - a
    t = np.clip(((pts[:, None, :] - a) * ab).sum(-1) / (ab * ab).sum(-1).clip(1e-18), 0.0, 1.0)
    seg = np.linalg.norm(pts[:, None, :] - (a + t[..., None] * ab), axis=-1).min(axis=1)
    gap = np.linalg.norm(corners[:, None, :] - pts[None], axis=-1).min(axis=1)
    short = max(0.0, RECT_MIN_SIDE_M - abs(q[3])) + max(0.0, RECT_MIN_SIDE_M - abs(q[4]))
    return float(max(seg.max(), gap.max()) + 100.0 * short)


def reference_fit(pts: np.ndarray) -> tuple[float, np.ndarray]:
    """Brute force over orientations (every 3 degrees of [0, 90)): the bounding box there, its
    offsets polished by Nelder-Mead at that orientation; then the best four in all five
    parameters. Returns the best score and its rectangle ``(theta, cx, cy, w, h)``."""
    found = []
    for theta in np.radians(np.arange(0.0, 90.0, 3.0)):
        c, s = math.cos(theta), math.sin(theta)
        pu, pv = pts @ (c, s), pts @ (-s, c)
        mu, mv = (pu.min() + pu.max()) / 2, (pv.min() + pv.max()) / 2
        q0 = np.array([mu * c - mv * s, mu * s + mv * c, np.ptp(pu), np.ptp(pv)])
        r = minimize(lambda q: ref_score(np.r_[theta, q], pts), q0, method="Nelder-Mead",
                     options={"xatol": 1e-7, "fatol": 1e-9, "maxfev": 300})
        found.append((r.fun, np.r_[theta, r.x]))
    found.sort(key=lambda fq: fq[0])
    best = found[0]
    for _, q in found[:4]:
        r = minimize(lambda v: ref_score(v, pts), q, method="Nelder-Mead",
                     options={"xatol": 1e-8, "fatol": 1e-10, "maxfev": 2000})
        if r.fun < best[0]:
            best = (r.fun, r.x)
    return best


def hard_set(kind: str, n: int, w: float, h: float, noise_m: float, seed: int) -> np.ndarray:
    """A noisy ``w x h`` rectangle of ``n`` members (corners first), changed by ``kind``, placed
    by a random rigid motion (written again here: the benchmark's generator is not imported)."""
    rng = np.random.default_rng(seed)
    if kind == "tiny":
        w, h = 0.05 + 0.03 * w / 0.35, 0.05 + 0.03 * h / 0.35
    elif kind == "huge":
        w, h = 4.0 * w, 4.0 * h
    corners = np.array([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)])
    extra = [corners[k] + rng.uniform(0.1, 0.9) * (corners[(k + 1) % 4] - corners[k])
             for k in rng.integers(0, 4, n - 4)]
    pts = np.vstack([corners, np.array(extra).reshape(-1, 2)])
    ang = rng.uniform(0.0, 2.0 * math.pi, n)
    pts += (noise_m * np.sqrt(rng.uniform(0.0, 1.0, n)))[:, None] * np.c_[np.cos(ang), np.sin(ang)]
    if kind == "stacked":  # members resting on others: shared centres
        for _ in range(int(rng.integers(1, 3))):
            pts[int(rng.integers(1, n))] = pts[int(rng.integers(n))]
    elif kind == "pushed":
        a = rng.uniform(0.0, 2.0 * math.pi)
        pts[int(rng.integers(n))] += rng.uniform(0.02, 0.05) * np.array([math.cos(a), math.sin(a)])
    elif kind == "collinear":
        pts = np.c_[np.sort(rng.uniform(0.0, 0.3, n)), 0.002 * rng.standard_normal(n)]
    elif kind == "duplicates":
        pts = np.vstack([pts, pts[:int(rng.integers(1, 4))]])[:12]
    elif kind == "few centres":
        pts = pts[:4][rng.integers(0, 4, n)]
    th = rng.uniform(0.0, 2.0 * math.pi)
    c, s = math.cos(th), math.sin(th)
    return pts @ np.array([[c, s], [-s, c]]) + (rng.uniform(0.3, 0.7), rng.uniform(-0.3, 0.3))


def test_the_reference_scores_a_known_rectangle():
    pts = np.array([(0.0, 0.0), (0.2, 0.0), (0.2, 0.1), (0.0, 0.1), (0.1, -0.03)])
    assert ref_score(np.array([0.0, 0.1, 0.05, 0.2, 0.1]), pts) == pytest.approx(0.03)
    score, q = reference_fit(pts)
    assert score == pytest.approx(0.015, abs=1e-6)  # the bottom side moves down by half the push
    assert_witness(pts, ref_corners(q))


@settings(max_examples=16, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(KINDS), n=st.integers(4, 12), w=st.floats(0.06, 0.35), h=st.floats(0.06, 0.35),
       noise_m=st.floats(0.01, 0.03), seed=st.integers(0, 2**31 - 1))
def test_the_verdict_agrees_with_the_brute_force_reference(kind, n, w, h, noise_m, seed):
    pts = hard_set(kind, n, w, h, noise_m, seed)
    fit = fit_rectangle(pts)
    if passes(fit):
        assert_witness(pts, fit.corners)
    ref, q = reference_fit(pts)
    if ref <= RECT_TOL_M - REF_MARGIN_M:
        assert_witness(pts, ref_corners(q))  # the reference's rectangle is one
        assert passes(fit), (ref, fit.score)


@pytest.mark.parametrize("case", CHANGED["cases"], ids=[c["source"] for c in CHANGED["cases"]])
def test_every_changed_verdict_is_a_missed_rectangle_now_witnessed(case):
    # the old fit (the evolution strategy) failed these; a rectangle exists, checked with shapely
    pts = np.array(case["points"])
    assert not case["old_ok"] and case["old_score_m"] > RECT_TOL_M
    fit = fit_rectangle(pts)
    assert passes(fit)
    assert_witness(pts, fit.corners)


def test_the_term_gradients_match_finite_differences():
    rng = np.random.default_rng(3)
    for _ in range(20):
        pts = rng.uniform(-0.15, 0.15, (int(rng.integers(4, 13)), 2))
        x = np.array([rng.uniform(0, math.pi / 2), -0.1, 0.1, -0.08, 0.09]) + rng.normal(0, 0.02, (3, 5))
        f, rows = rp.terms(x, pts)
        assert np.allclose(f.max(axis=1), rp.scores(x, pts, min_side_m=RECT_MIN_SIDE_M), rtol=0, atol=1e-12)
        assert np.all(rows[..., 5] == -1.0)
        for j in range(5):
            dx = np.zeros(5)
            dx[j] = 1e-7
            num = (rp.terms(x + dx, pts)[0] - rp.terms(x - dx, pts)[0]) / 2e-7
            assert np.allclose(num, rows[..., j], atol=1e-6)


def test_the_steps_are_the_least_squares_solutions_on_the_largest_terms():
    rng = np.random.default_rng(4)
    pts = rng.uniform(-0.15, 0.15, (9, 2))
    x = np.array([[0.4, -0.12, 0.1, -0.1, 0.11], [1.1, -0.09, 0.13, -0.12, 0.08]])
    f, rows = rp.terms(x, pts)
    cand = rp.newton_steps(x, pts, min_side_m=RECT_MIN_SIDE_M)
    cand = cand.reshape(2, len(rp.NEWTON_ACTIVE), len(rp.NEWTON_DAMPING), 5)
    for s in range(2):
        top = np.argsort(-f[s], kind="stable")
        for i, m in enumerate(rp.NEWTON_ACTIVE):
            a = rows[s, top[:m]]
            y = np.linalg.lstsq(a, -f[s, top[:m]], rcond=None)[0][:5]  # minimum-norm least squares
            # (beyond 6 rows the steps solve the ridge-regularised system: within ~1e-5 of lstsq)
            for j, t in enumerate(rp.NEWTON_DAMPING):
                want = x[s] + t * y
                short = np.maximum(RECT_MIN_SIDE_M - (want[2::2] - want[1::2]), 0.0) / 2
                want[1::2] -= short
                want[2::2] += short
                assert np.allclose(cand[s, i, j], want, atol=1e-7 if m <= 6 else 1e-5)
