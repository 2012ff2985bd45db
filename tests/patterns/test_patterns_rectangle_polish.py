"""The fast paths of the rectangle fit against plain versions written here: the terms of the
score (every centre's distance to the boundary, every corner's gap) from a per-centre loop, the
polish against the loop its docstring describes (alive starts, pruning, every stop rule), and the
two-stage lower bound against the full one."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from lgmcts.patterns import RECT_MIN_SIDE_M, RECT_TOL_M
from lgmcts.patterns import rectangle as rect_mod
from lgmcts.patterns import rectangle_polish as rp

STORED = json.loads((Path(__file__).parents[1] / "data" / "rectangle_fit_old_verdicts.json").read_text())


def plain_terms(x: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Every term (n + 4,) of rectangle ``x = (theta, u0, u1, v0, v1)``, one centre at a time."""
    theta, u0, u1, v0, v1 = x
    c, s = math.cos(theta), math.sin(theta)
    uv = [(px * c + py * s, py * c - px * s) for px, py in pts]
    out = []
    for pu, pv in uv:
        if u0 <= pu <= u1 and v0 <= pv <= v1:
            out.append(min(pu - u0, u1 - pu, pv - v0, v1 - pv))
        else:
            out.append(math.hypot(max(u0 - pu, pu - u1, 0.0), max(v0 - pv, pv - v1, 0.0)))
    for cu, cv in ((u0, v0), (u1, v0), (u1, v1), (u0, v1)):
        out.append(min(math.hypot(pu - cu, pv - cv) for pu, pv in uv))
    return np.array(out)


def random_case(rng: np.random.Generator, n: int, n_starts: int) -> tuple[np.ndarray, np.ndarray]:
    """Centres (some on a 1 cm grid, so some coincide) and rectangles around them, some of them
    the bounding boxes (a centre on two sides at once: ties of the nearest side)."""
    pts = rng.uniform(-0.15, 0.15, (n, 2))
    if rng.uniform() < 0.3:
        pts = np.round(pts, 2)
    x = np.c_[rng.uniform(0.0, math.pi / 2, n_starts), -0.1 + rng.normal(0, 0.03, n_starts),
              0.1 + rng.normal(0, 0.03, n_starts), -0.08 + rng.normal(0, 0.03, n_starts),
              0.09 + rng.normal(0, 0.03, n_starts)]
    if rng.uniform() < 0.3:
        p = rp.rotate(rp.frame(pts), x[:, 0])
        x[:, 1], x[:, 2], x[:, 3], x[:, 4] = p[0].min(0), p[0].max(0), p[1].min(0), p[1].max(0)
    return pts, x


def test_the_terms_are_every_centres_distance_and_every_corners_gap():
    rng = np.random.default_rng(21)
    for _ in range(300):
        pts, x = random_case(rng, int(rng.integers(1, 13)), int(rng.integers(1, 7)))
        f, rows = rp.terms(x, pts)
        assert f.shape == (len(x), len(pts) + 4) and rows.shape == (len(x), len(pts) + 4, 6)
        for k in range(len(x)):
            assert np.allclose(f[k], plain_terms(x[k], pts), rtol=0.0, atol=1e-15)
        assert np.all(rows[..., 5] == -1.0)
        # a corner term depends on its own two sides only, a centre term on at most two sides
        corner_sides = np.abs(rows[:, len(pts):, 1:5]) > 0
        allowed = np.zeros((4, 4), dtype=bool)
        allowed[np.arange(4), rp.CORNER_U] = allowed[np.arange(4), rp.CORNER_V] = True  # (corner, side)
        assert not np.any(corner_sides & ~allowed)
        assert np.all((np.abs(rows[:, :len(pts), 1:5]) > 0).sum(axis=2) <= 2)


def plain_polish(starts, f, pts, tol_m):
    """The loop of :func:`rectangle_polish.polish` as its docstring tells it, with an alive mask
    and gathers throughout. Returns the best score and rectangle, and how many iterations moved
    only some of the starts, and how many start-iterations it ran."""
    x, f = np.array(starts, dtype=float), np.array(f, dtype=float)
    per = len(rp.NEWTON_ACTIVE) * len(rp.NEWTON_DAMPING)
    alive = np.ones(len(x), dtype=bool)
    best, partial, rows = float(f.min()), 0, 0
    for it in range(rp.NEWTON_ITERATIONS):
        if best <= tol_m or best > tol_m + rp.NEWTON_GIVE_UP_M[it]:
            break
        if it == rp.NEWTON_PRUNE_AT:
            keep = np.argsort(f, kind="stable")[:rp.NEWTON_KEEP]
            x, f, alive = x[keep], f[keep], alive[keep]
        idx = np.flatnonzero(alive)
        if len(idx) == 0:
            break
        rows += len(idx)
        cand = rp.newton_steps(x[idx], pts, min_side_m=RECT_MIN_SIDE_M)
        fc = rp.scores(cand, pts, min_side_m=RECT_MIN_SIDE_M).reshape(len(idx), per)
        fc[np.isnan(fc)] = np.inf
        k = fc.argmin(axis=1)
        fk = fc[np.arange(len(idx)), k]
        better = fk < f[idx]
        if not better.any():
            break
        partial += not better.all()
        x[idx[better]] = cand[(np.arange(len(idx)) * per + k)[better]]
        f[idx[better]] = fk[better]
        alive[idx[~better]] = False
        gain, best = best - float(f.min()), float(f.min())
        if best - tol_m > rp.NEWTON_STALL_RATIO * gain * (rp.NEWTON_ITERATIONS - 1 - it):
            break
    i = int(np.argmin(f))
    return float(f[i]), x[i], partial, rows


def test_the_polish_is_the_loop_its_docstring_describes(monkeypatch):
    # the polish as the fit calls it (its starts on the stored cases), and from random starts
    calls = []
    real = rp.polish

    def recording(starts, f, pts, tol_m, p=None, **kwargs):
        calls.append((np.array(starts), np.array(f), pts, tol_m))
        return real(starts, f, pts, tol_m, p, **kwargs)

    monkeypatch.setattr(rp, "polish", recording)
    for case in STORED["cases"]:
        rect_mod.fit_rectangle(np.array(case["points"]))
    monkeypatch.undo()
    rng = np.random.default_rng(22)
    for _ in range(60):
        pts, x = random_case(rng, int(rng.integers(4, 13)), int(rng.integers(1, 7)))
        f = rp.scores(x, pts, min_side_m=RECT_MIN_SIDE_M)
        calls += [(x, f, pts, RECT_TOL_M), (x, f, pts, 0.0)]
        # a copy of the first start said to score what its best step scores: the first moves, the
        # copy stops (its steps are no better) while the search goes on
        first = rp.scores(rp.newton_steps(x[:1], pts, min_side_m=RECT_MIN_SIDE_M), pts, min_side_m=RECT_MIN_SIDE_M)
        if first.min() < f[0]:
            f2 = np.r_[f[0], first.min(), f[1:]]
            calls.append((np.vstack([x[:1], x]), f2, pts, float(f2.min()) - 2e-3))  # a tolerance close by
    partial = 0
    steps = rp.newton_steps
    for x, f, pts, tol_m in calls:
        want, want_x, moved_some, want_rows = plain_polish(x, f, pts, tol_m)
        rows = []
        monkeypatch.setattr(rp, "newton_steps", lambda x, *a, **k: rows.append(len(x)) or steps(x, *a, **k))
        got, got_x = rp.polish(x, f, pts, tol_m, min_side_m=RECT_MIN_SIDE_M)
        monkeypatch.undo()
        assert got == want and np.array_equal(got_x, want_x)
        assert sum(rows) == want_rows  # a start that did not move is not stepped again
        partial += moved_some
    assert len(calls) > 200 and partial > 10  # the path where only some starts move was taken


def test_the_two_stage_bound_decides_as_the_full_bound():
    rng = np.random.default_rng(23)
    sets = [np.array(c["points"]) for c in STORED["cases"][:120]]
    sets += [rng.uniform(-0.2, 0.2, (int(rng.integers(3, 13)), 2)) for _ in range(60)]
    for pts in sets:
        centre = pts.mean(axis=0)
        full = rect_mod._lower_bound(pts, centre)
        for tol_m in (full - 1e-9, full + 1e-9, full - 1e-4, full + 1e-4, RECT_TOL_M):
            assert rect_mod._bound_exceeds(pts, centre, tol_m) is bool(full > tol_m), (full, tol_m)
        # the coarse bound is itself a bound: never above the full one plus its larger correction
        coarse, radius = rect_mod._bound_and_radius(pts, centre, rect_mod._BOUND_COARSE)
        h = math.pi / 2.0 / rect_mod._BOUND_ANGLES
        assert full <= coarse + (rect_mod._BOUND_COARSE - 1) * radius * h / 2.0 + 1e-12


def test_the_public_linear_algebra_gives_the_same_steps(monkeypatch):
    # numpy's private gufuncs and its public functions: the same numbers; a factor that fails is NaN
    rng = np.random.default_rng(24)
    a = rng.normal(size=(5, 8, 6))
    gram = a @ a.transpose(0, 2, 1) + 1e-10 * np.eye(8)
    gram[2] = -np.eye(8)  # not positive definite
    rhs = rng.normal(size=(5, 8, 6))
    private = rp._cholesky_solve(gram, rhs)
    public = rp._public_cholesky_solve(gram, rhs)
    assert np.isnan(private[2]).all() and np.isnan(public[2]).all()
    keep = [0, 1, 3, 4]
    assert np.array_equal(private[keep], public[keep]) and np.isfinite(public[keep]).all()
    pts, x = random_case(rng, 9, 4)
    want = rp.newton_steps(x, pts, min_side_m=RECT_MIN_SIDE_M)
    monkeypatch.setattr(rp, "_LAPACK", None)
    assert np.array_equal(rp.newton_steps(x, pts, min_side_m=RECT_MIN_SIDE_M), want)
    assert np.array_equal(rp._public_cholesky_solve(gram[keep], rhs[keep]), private[keep])  # no failure: one batch


def test_the_lower_bound_is_at_most_half_of_any_bounding_boxs_score():
    # the reason the fit asks the bound only above _BOUND_BOX_RATIO tolerances
    rng = np.random.default_rng(25)
    sets = [np.array(c["points"]) for c in STORED["cases"][:150]]
    sets += [rng.uniform(-s, s, (int(rng.integers(3, 13)), 2)) for s in (0.05, 0.2, 0.8) for _ in range(40)]
    closest = math.inf
    for pts in sets:
        centred = pts - pts.mean(axis=0)
        bound = rect_mod._lower_bound(centred, centred.mean(axis=0))
        thetas = np.concatenate([rect_mod._candidate_angles(centred), rng.uniform(0.0, math.pi / 2.0, 40)])
        _, box_scores = rect_mod._boxes_at(thetas, rp.frame(centred))
        assert bound <= box_scores.min() / rect_mod._BOUND_BOX_RATIO + 1e-12
        closest = min(closest, box_scores.min() / rect_mod._BOUND_BOX_RATIO - bound)
    assert closest < 2e-3  # the inequality is nearly tight on some sets: the ratio could not be smaller


def test_skipping_the_bound_below_twice_the_tolerance_changes_no_fit(monkeypatch):
    rng = np.random.default_rng(26)
    sets = [np.array(c["points"]) for c in STORED["cases"]]
    for _ in range(300):  # rectangles 6-30 cm with every centre moved up to 1-6 cm: the band of the bound
        w, h = rng.uniform(0.06, 0.3, 2)
        n = int(rng.integers(4, 11))
        t = rng.uniform(0.0, 4.0, n)
        t[:4] = (0.0, 1.0, 2.0, 3.0)
        side, f = t.astype(int) % 4, t % 1.0
        start = np.array([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)])
        pts = start[side] + f[:, None] * (start[(side + 1) % 4] - start[side])
        sets.append(pts + rng.uniform(0.01, 0.06) * rng.uniform(-1.0, 1.0, pts.shape))
    fits = [rect_mod.fit_rectangle(p) for p in sets]
    asked = []
    real = rect_mod._bound_exceeds
    monkeypatch.setattr(rect_mod, "_BOUND_BOX_RATIO", 0.0)  # always ask the bound
    monkeypatch.setattr(rect_mod, "_bound_exceeds", lambda *a: asked.append(real(*a)) or asked[-1])
    for pts, fit in zip(sets, fits):
        want = rect_mod.fit_rectangle(pts)
        assert want.score == fit.score and np.array_equal(want.corners, fit.corners)
    assert sum(asked) > 5  # the bound did decide some fits (above twice the tolerance)


def test_the_measure_of_a_fit_is_the_plain_terms():
    # rect_mod._measure (the returned fit's distances) against the per-centre loop: centres inside,
    # outside, on a side (the bounding boxes), repeated; rectangles inverted (u1 < u0) too
    rng = np.random.default_rng(27)
    for _ in range(300):
        pts, x = random_case(rng, int(rng.integers(1, 13)), 3)
        x[2] = x[2, [0, 2, 1, 4, 3]]  # sides swapped: an inverted rectangle
        for params in x:
            boundary, gaps, nearest, cu, cv = rect_mod._measure(params, pts)
            want = plain_terms(params, pts)
            assert np.allclose(boundary, want[:len(pts)], rtol=0, atol=1e-12)
            assert np.allclose(gaps, want[len(pts):], rtol=0, atol=1e-12)
            uv = rp.rotate(rp.frame(pts), np.array([params[0]]))[:, :, 0]
            corner_gaps = np.hypot(uv[0][None] - cu[:, None], uv[1][None] - cv[:, None])
            assert np.array_equal(cu, params[[1, 2, 2, 1]]) and np.array_equal(cv, params[[3, 3, 4, 4]])
            assert np.allclose(corner_gaps[np.arange(4), nearest], gaps, rtol=0, atol=1e-12)  # its nearest centre


def test_the_scores_are_the_largest_term_plus_the_shortfall_penalty():
    # the penalty is added only when a side is short: rectangles with none, one or both sides short
    rng = np.random.default_rng(28)
    seen = set()
    for _ in range(300):
        pts, x = random_case(rng, int(rng.integers(1, 13)), 6)
        width = rng.uniform(0.0, 2.0 * RECT_MIN_SIDE_M, (len(x), 2)) * (rng.uniform(size=(len(x), 2)) < 0.3)
        short = width > 0.0
        x[:, 2::2] = np.where(short, x[:, 1::2] + width, x[:, 2::2])
        want = [plain_terms(r, pts).max() + rp.SHORT_PENALTY * np.maximum(RECT_MIN_SIDE_M - (r[2::2] - r[1::2]), 0.0).sum()
                for r in x]
        got = rp.scores(x, pts, min_side_m=RECT_MIN_SIDE_M)
        assert np.allclose(got, want, rtol=0, atol=1e-12)
        seen.add(bool((x[:, 2::2] - x[:, 1::2] < RECT_MIN_SIDE_M).any()))
    assert seen == {True, False}  # batches with and without a short side


def test_the_bound_near_the_coarse_minimum_answers_as_the_full_bound(monkeypatch):
    # _bound_exceeds asks the full orientations round the coarse bound's smallest before the full
    # bound: every answer is the full bound's, and some are given without it
    rng = np.random.default_rng(29)
    sets = [np.array(c["points"]) for c in STORED["cases"][:120]]
    sets += [rng.uniform(-0.2, 0.2, (int(rng.integers(3, 13)), 2)) for _ in range(60)]
    full_asked = []
    real = rect_mod._lower_bound
    monkeypatch.setattr(rect_mod, "_lower_bound", lambda *a: full_asked.append(1) or real(*a))
    early = 0
    for pts in sets:
        centre = pts.mean(axis=0)
        full = real(pts, centre)
        coarse, radius = rect_mod._bound_and_radius(pts, centre, rect_mod._BOUND_COARSE)
        slack = (rect_mod._BOUND_COARSE - 1) * radius * (math.pi / 2.0 / rect_mod._BOUND_ANGLES) / 2.0
        for tol_m in (full - 1e-9, full, full + 1e-9, full + 1e-5, full - 1e-5):
            before = len(full_asked)
            assert rect_mod._bound_exceeds(pts, centre, tol_m) is bool(full > tol_m), (full, tol_m)
            # not settled by the coarse bound, and yet no full bound: the neighbourhood said no
            early += coarse + slack + rect_mod._BOUND_ROUNDING_M > tol_m and len(full_asked) == before
    assert early > 50
