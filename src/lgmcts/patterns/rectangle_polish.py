"""The score of a rectangle fit and its batched Gauss-Newton polish (used by :mod:`lgmcts.patterns.rectangle`).

A rectangle is ``(theta, u0, u1, v0, v1)``: the sides ``u0 <= u <= u1`` and ``v0 <= v <= v1``
in the frame at ``theta`` (``u = x cos theta + y sin theta``, ``v = y cos theta - x sin theta``).
Its score for the centres ``pts`` (n, 2) is the worst of each centre's distance to the boundary
and each corner's distance to its nearest centre, plus ``SHORT_PENALTY`` per metre a side falls
short of ``min_side_m`` (:func:`scores`). :func:`polish` minimises it from a few starts at once:
each iteration takes the exact gradients of every term (:func:`terms`), the least-squares steps
that equalise the 2 to 8 largest terms, whole and damped (:func:`newton_steps`), and moves each
start to its best candidate. For 4-12 centres the arrays are tiny and the cost is the number of
numpy calls, not arithmetic: the centres' rotations are computed once per rectangle and passed
along (``p``, :func:`rotate`), the term rows live in one buffer, and the 8 x 8 factorisations
call LAPACK's gufuncs without numpy.linalg's wrappers (numpy's private ``_umath_linalg``;
without it, the public functions, same numbers).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
try:  # the gufuncs under numpy.linalg, without its ~5 us wrappers (private: see _public_cholesky_solve)
    from numpy.linalg import _umath_linalg as _LAPACK
except ImportError:  # pragma: no cover - a numpy without the module takes the public functions
    _LAPACK = None

SHORT_PENALTY = 100.0  # score per metre a side falls short of min_side_m in the search
NEWTON_ACTIVE = (2, 3, 4, 5, 6, 7, 8)  # numbers of largest terms a Gauss-Newton step equalises
NEWTON_M = np.array(NEWTON_ACTIVE)
NEWTON_DAMPING = np.array([1.0, 0.5, 0.25])  # fractions of each step tried
NEWTON_RIDGE = 1e-10  # regularises the normal equations of the steps (their rows are O(1))
NEWTON_ITERATIONS = 5  # at most this many Gauss-Newton iterations
NEWTON_PRUNE_AT = 2  # from this iteration ...
NEWTON_KEEP = 2  # ... only this many best starts go on (earlier, or one start, loses near ties)
# give up before iteration i once the best is this far above the tolerance (m): at least twice the largest excess,
# at that iteration, of any development-set search that went on to pass (the stored cases and 3,000 constructed
# sets, seed 11 of benchmarks/check_speed.py hard_point_sets)
NEWTON_GIVE_UP_M = (math.inf, 6.6e-3, 2e-3, 1.3e-3, 1e-3)
NEWTON_STALL_RATIO = 24.0  # ~twice the largest excess / (gain x iterations left) of a development search that passed
_MIN, _MAX = np.minimum.reduce, np.maximum.reduce  # as ndarray.min/max, without their Python wrappers
CORNER_U = np.array([0, 1, 1, 0])  # side index (u0, u1) of each corner's u coordinate
CORNER_V = np.array([2, 2, 3, 3])  # side index (v0, v1) of each corner's v coordinate
_SUM, _ACCUMULATE = np.add.reduce, np.add.accumulate  # as sum and cumsum, without their Python wrappers
_DAMPING = NEWTON_DAMPING[:, None]
_SIDES = np.arange(4)[:, None, None]
_SIDE_SIGN = np.array([-1.0, 1.0, -1.0, 1.0])[:, None, None]  # d e / d (u0, u1, v0, v1) of each side's offset
_CORNER_UV = np.array([CORNER_U, CORNER_V])[:, :, None]  # (u/v, corner, 1): the sides at each corner
_CORNER_ROW = np.tile(np.arange(-4, 0), 2)  # the corner terms are the last 4 rows of a term buffer ...
_CORNER_COL = 2 + _CORNER_UV.ravel()  # ... and their sides' columns in it ...
_CORNER_SIGN = np.array([-1.0, 1.0, -1.0, 1.0])[_CORNER_UV]  # ... with d e / d side
_PS_AXIS = np.array([0, 0, 1, 1, 1, 1, 0, 0])  # (pu, pv) of each side's offset, then of its d e / d theta ...
_PS_SIGN = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, -1.0, 1.0])[:, None, None]  # ... times this sign
_X_SIGN = np.array([1.0, -1.0, 1.0, -1.0])  # (u0, -u1, v0, -v1): e = sign p - sign side
UV_CORNER = np.array([0, 2, 3, 1])  # the corners in (u side, v side) order (u0 v0, u0 v1, u1 v0, u1 v1) -> 0..3
_CORNER_PS = np.concatenate([_CORNER_UV, _CORNER_UV + 4])  # (4, corner, 1): rows of e, then of d e / d theta
_ZERO = np.zeros(())  # 0-d zero: cheaper in ufunc calls than a Python float
_CORNER_MASK = np.zeros((2, 2, 4, 1))  # (u/v, side of that axis, corner, 1): d side / d e of each corner's gap
_CORNER_MASK[0, CORNER_U, np.arange(4), 0] = [-1.0, 1.0, 1.0, -1.0]
_CORNER_MASK[1, CORNER_V - 2, np.arange(4), 0] = [-1.0, -1.0, 1.0, 1.0]


def frame(pts: np.ndarray) -> np.ndarray:
    """``q`` (2, 2, n, 1) with ``q[0] = (px, py)`` and ``q[1] = (py, -px)``: the centres in the
    frame at ``theta`` are ``q[0] * cos(theta) + q[1] * sin(theta)`` (``(pu, pv)``, :func:`rotate`)."""
    q = np.empty((2, 2, len(pts), 1))
    q[0, :, :, 0] = pts.T
    q[1, 0, :, 0] = pts[:, 1]
    np.negative(pts[:, 0], out=q[1, 1, :, 0])
    return q


def rotate(q: np.ndarray, thetas: np.ndarray) -> np.ndarray:
    """``(pu, pv)`` (2, n, A) of the centres of frame ``q`` (:func:`frame`) at each of ``thetas`` (A,)."""
    return q[0] * np.cos(thetas) + q[1] * np.sin(thetas)  # pu = px c + py s, pv = py c - px s


def scores(x: np.ndarray, pts: np.ndarray, p: np.ndarray | None = None, *, min_side_m: float) -> np.ndarray:
    """Scores of arbitrary rectangles ``x`` (K, 5) (centres may lie outside), shape (K,);
    ``p``: the centres in their frames, ``rotate(frame(pts), x[:, 0])``, if the caller has them.

    The same quantity as ``rectangle._measure`` (``max(boundary.max(), corner_gaps.max())``) plus
    ``SHORT_PENALTY`` times the shortfall of the sides below ``min_side_m``. Laid out for
    few numpy calls on (side, axis, centre, rectangle) arrays; since ``sqrt`` is monotone, the
    largest distance of a centre outside and the largest corner gap share one square root.

    >>> pts = np.array([[-0.1, -0.05], [0.1, -0.05], [0.1, 0.05], [-0.1, 0.05]])
    >>> x = np.array([[0.0, -0.1, 0.1, -0.05, 0.05], [0.0, -0.1, 0.1, -0.06, 0.06]])
    >>> [round(float(v), 9) for v in scores(x, pts, min_side_m=0.05)]
    [0.0, 0.01]
    """
    xt = x.T
    if p is None:
        p = rotate(frame(pts), xt[0])
    n, k = p.shape[1], len(x)
    off = np.empty((2,) + p.shape)  # (lo/hi, u/v, centre, rectangle); reductions over the centres
    np.subtract(p, xt[1::2, None], out=off[0])  # pu - u0, pv - v0
    np.subtract(xt[2::2, None], p, out=off[1])  # u1 - pu, v1 - pv
    d = np.minimum(off[0], off[1])  # (u/v, centre, rectangle): >= 0 inside the slab
    inner = _MAX(np.minimum(d[0], d[1]), axis=0)  # deepest centre inside (< 0: none; the root below is >= 0)
    np.minimum(d, _ZERO, out=d)
    d *= d
    sq = np.empty((n + 4, k))  # squared distances: each centre outside, then each corner's gap
    np.add(d[0], d[1], out=sq[:n])
    off *= off
    _MIN(off[:, None, 0] + off[None, :, 1], axis=2, out=sq[n:].reshape(2, 2, k))
    f = np.maximum(inner, np.sqrt(_MAX(sq, axis=0)))
    short = min_side_m - (xt[2::2] - xt[1::2])  # u and v sides
    if not _MAX(short, axis=None) <= 0.0:  # (NaN too)
        np.maximum(short, _ZERO, out=short)
        f += SHORT_PENALTY * (short[0] + short[1])
    return f


def term_rows(x: np.ndarray, pts: np.ndarray, p: np.ndarray | None = None) -> np.ndarray:
    """The terms of :func:`terms` and their rows in one array (S, n + 4, 7): ``[f, gradient, -1]``;
    ``p`` as for :func:`scores`. A transposed view of a (7, n + 4, S) buffer: its rows are filled
    whole, without transposes."""
    n, n_starts = len(pts), len(x)
    if p is None:
        p = rotate(frame(pts), x[:, 0])
    xt = x.T
    ps = np.empty((8, n, n_starts))  # e (pu - u0, u1 - pu, pv - v0, v1 - pv), then d e / d theta (pv, -pv, -pu, pu)
    np.subtract(p, xt[1::2, None], out=ps[0:4:2])
    np.subtract(xt[2::2, None], p, out=ps[1:4:2])  # as (-pu) - (-u1): the same rounding
    ps[4:8:3] = p[::-1]
    np.negative(p[::-1], out=ps[5:7])
    e, de = ps[:4], ps[4:]  # (side, centre, start)
    bt = np.empty((7, n + 4, n_starts))  # (f / gradient / -1, term, start)
    # a centre inside: its nearest side; outside: hypot of the offsets below zero
    neg = np.minimum(e, _ZERO)
    sq = neg * neg
    out = np.sqrt(_SUM(sq, axis=0), out=bt[0, :n])
    inside = out == 0.0
    w_pts = np.divide(neg, out, out=sq, where=~inside)  # d f / d e outside ...
    np.equal(_SIDES, e.argmin(axis=0), out=w_pts, where=inside)  # ... and inside: the nearest side
    np.copyto(out, _MIN(e, axis=0), where=inside)  # the term of a centre inside: its nearest side
    _SUM(w_pts * de, axis=0, out=bt[1, :n])
    np.multiply(w_pts, _SIDE_SIGN, out=bt[2:6, :n])
    # each corner's nearest centre; the corner gap is hypot of its two offsets there
    sq = e * e
    j = (sq[:2, None] + sq[None, 2:]).reshape(4, n, n_starts).argmin(axis=1).take(UV_CORNER, axis=0)  # (corner, S)
    g = ps[_CORNER_PS, j, _arange(n_starts)]  # (u/v offset, u/v d/dtheta, corner, S) of its nearest centre
    gap = np.hypot(g[0], g[1], out=bt[0, n:])
    np.divide(g[:2], gap, out=g[:2], where=gap > 0.0)  # d gap / d (e_u, e_v) (0 at a gap of 0)
    _SUM(g[:2] * g[2:], axis=0, out=bt[1, n:])
    np.multiply(g[:2, None], _CORNER_MASK, out=bt[2:6, n:].reshape(2, 2, 4, n_starts))  # the corners' own sides
    bt[6] = -1.0
    return bt.transpose(2, 1, 0)


@lru_cache(maxsize=32)
def _arange(k: int) -> np.ndarray:
    """``numpy.arange(k)``, cached and read-only."""
    a = np.arange(k)
    a.setflags(write=False)
    return a


def terms(x: np.ndarray, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every term of the score of rectangles ``x`` (S, 5) and its gradient.

    The terms are each centre's distance to the boundary (n) and each corner's distance to its
    nearest centre (4); the score is their maximum. Each term is ``e`` or ``hypot(e_u, e_v)``
    of the signed offsets ``e`` of one centre from the sides (``pu - u0``, ``u1 - pu``,
    ``pv - v0``, ``v1 - pv``), so its gradient in ``(theta, u0, u1, v0, v1)`` is exact where the
    nearest side and the nearest centre do not change. Returns the values (S, n + 4) and the
    rows ``[gradient, -1]`` (S, n + 4, 6) of the linearised minimax problem.
    """
    buf = term_rows(x, pts)
    return buf[..., 0], buf[..., 1:]


def _cholesky_solve(gram: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``L^-1 rhs`` with ``L L^T = gram``, for (S, k, k) and (S, k, c); NaN where a ``gram`` is
    not positive definite (LAPACK's gufuncs, as numpy.linalg calls them)."""
    if _LAPACK is None:
        return _public_cholesky_solve(gram, rhs)
    with np.errstate(invalid="ignore"):
        return _LAPACK.solve(_LAPACK.cholesky_lo(gram, signature="d->d"), rhs, signature="dd->d")


def _public_cholesky_solve(gram: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """:func:`_cholesky_solve` through numpy.linalg's public functions (the same gufuncs, so the
    same numbers), for a numpy without the private module: a factor that fails raises there, so
    the batch is redone one matrix at a time and a failed one is NaN."""
    try:
        return np.linalg.solve(np.linalg.cholesky(gram), rhs)
    except np.linalg.LinAlgError:
        out = np.full(rhs.shape, np.nan)
        for i in range(len(gram)):
            try:
                out[i] = np.linalg.solve(np.linalg.cholesky(gram[i]), rhs[i])
            except np.linalg.LinAlgError:
                pass
        return out


@lru_cache(maxsize=16)
def _ridge(k: int) -> tuple[np.ndarray, np.ndarray]:
    """``NEWTON_RIDGE * I`` (k, k) and the last of the ``k`` largest terms of each ``m`` of ``NEWTON_ACTIVE``."""
    return NEWTON_RIDGE * np.eye(k), np.minimum(NEWTON_M, k) - 1


def newton_steps(x: np.ndarray, pts: np.ndarray, p: np.ndarray | None = None, *, min_side_m: float) -> np.ndarray:
    """Candidate rectangles (S * len(NEWTON_ACTIVE) * len(NEWTON_DAMPING), 5): from each of
    ``x`` (S, 5), the least-squares (minimum-norm) solution ``d`` of the linearised minimax
    problem on its ``m`` largest terms (``f_k + g_k . d = z`` for a common ``z``), for every
    ``m`` of ``NEWTON_ACTIVE``, taken whole and damped.

    One Cholesky factor serves every ``m``: with ``A A^T + eps I = L L^T`` over the ``k``
    largest terms (rows ``[g_k, -1]``), the solution on the first ``m`` rows is
    ``A_m^T (A_m A_m^T + eps I)^-1 (-f_m) = -sum_{i < m} q_i z_i`` with ``[z | Q] = L^-1 [f | A]``
    (``Q`` without its last column: the steps need only the gradient part)
    (the leading block of ``L`` factors the leading block of ``A A^T``).
    """
    buf = term_rows(x, pts, p)
    k = min(NEWTON_ACTIVE[-1], buf.shape[1])
    top = np.negative(buf[..., 0]).argsort(axis=1, kind="stable")[:, :k]  # (S, k)
    fa = buf[_arange(len(x))[:, None], top]  # (S, k, 7): [f, A]
    a = fa[..., 1:]
    ridge, last = _ridge(k)
    gram = np.matmul(a, a.transpose(0, 2, 1))
    gram += ridge
    zq = _cholesky_solve(gram, fa[..., :6])  # (S, k, 6); a factor that fails is NaN: its steps are never taken
    y = _ACCUMULATE(zq[..., :1] * zq[..., 1:], axis=1).take(last, axis=1)  # (S, M, 5): minus the steps
    cand = (x[:, None, None, :] - y[:, :, None, :] * _DAMPING).reshape(-1, 5)
    # the linear model knows nothing of min_side_m: a side stepped below it is widened
    # about its middle (the score would charge SHORT_PENALTY per metre short)
    width = cand[:, 2::2] - cand[:, 1::2]  # (N, 2): u, v
    if float(_MIN(width.ravel())) < min_side_m:  # (a NaN: no widening, as no width is below it)
        short = np.maximum(min_side_m - width, 0.0) * 0.5
        cand[:, 1::2] -= short
        cand[:, 2::2] += short
    return cand


def polish(starts: np.ndarray, f: np.ndarray, pts: np.ndarray, tol_m: float,
           p: np.ndarray | None = None, *, min_side_m: float, q: np.ndarray | None = None) -> tuple[float, np.ndarray]:
    """Gauss-Newton for the minimax score from each start (S, 5) with score ``f`` (S,), all
    starts in one batch: each iteration scores every start's :func:`newton_steps` and moves
    the start to the best where that is better; a start that did not move would compute the
    same steps again, so it stops. From iteration ``NEWTON_PRUNE_AT`` only the
    ``NEWTON_KEEP`` best starts go on. At most ``NEWTON_ITERATIONS`` iterations; stops once a
    score is within ``tol_m`` (a witness), no start moves, the best is further above ``tol_m``
    than ``NEWTON_GIVE_UP_M`` allows at this iteration, or further above it than
    ``NEWTON_STALL_RATIO`` times its last gain times the iterations left. Deterministic.
    ``p``: the centres in the starts' frames (as for :func:`scores`), and ``q``: ``frame(pts)``, if the caller has them."""
    x = np.array(starts, dtype=float)
    fl = np.asarray(f, dtype=float).tolist()  # the few starts' bookkeeping in Python: cheaper than numpy calls
    if q is None:
        q = frame(pts)
    p = rotate(q, x[:, 0]) if p is None else p  # (u/v, centre, start): moves with its start
    per = len(NEWTON_ACTIVE) * len(NEWTON_DAMPING)
    idx = list(range(len(x)))  # the starts still moving
    best = min(fl)
    for it in range(NEWTON_ITERATIONS):
        if best <= tol_m or best > tol_m + NEWTON_GIVE_UP_M[it]:
            break
        if it == NEWTON_PRUNE_AT:  # the later iterations refine only the best starts
            keep = sorted(range(len(fl)), key=fl.__getitem__)[:NEWTON_KEEP]  # a stable argsort
            x, p = x.take(keep, axis=0), p.take(keep, axis=2)
            idx = [r for r, i in enumerate(keep) if i in idx]
            fl = [fl[i] for i in keep]
        if not idx:
            break
        every = len(idx) == len(fl)
        xi, pi = (x, p) if every else (x.take(idx, axis=0), p.take(idx, axis=2))
        cand = newton_steps(xi, pts, pi, min_side_m=min_side_m)
        pc = rotate(q, cand[:, 0])
        fc = scores(cand, pts, pc, min_side_m=min_side_m).reshape(len(idx), per)
        k = fc.argmin(axis=1).tolist()
        rows = fc.tolist()
        fk = [row[c] for row, c in zip(rows, k)]
        if any(v != v for v in fk):  # argmin takes a NaN (a degenerate step): never take one
            rows = [[math.inf if v != v else v for v in row] for row in rows]
            k = [row.index(min(row)) for row in rows]
            fk = [row[c] for row, c in zip(rows, k)]
        moved = [(s, r * per + c, v) for r, (s, c, v) in enumerate(zip(idx, k, fk)) if v < fl[s]]
        if not moved:
            break
        col = [m[1] for m in moved]
        if len(moved) == len(fl):  # every start moves: the winners are the new arrays
            x, p = cand.take(col, axis=0), pc.take(col, axis=2)
        else:
            to = [m[0] for m in moved]
            x[to], p[:, :, to] = cand.take(col, axis=0), pc.take(col, axis=2)
        for s, _, v in moved:
            fl[s] = v
        idx = [m[0] for m in moved]
        low = min(fl)
        gain, best = best - low, low
        if best - tol_m > NEWTON_STALL_RATIO * gain * (NEWTON_ITERATIONS - 1 - it):
            break  # at this pace the iterations left cannot reach the tolerance
    i = fl.index(min(fl))
    return fl[i], x[i].copy()
