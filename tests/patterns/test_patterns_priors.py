"""Properties of the sequential priors: completed patterns pass their checks (>= 99%)."""

import numpy as np
import pytest

from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import CurvePattern, PriorContext, check_goals, get_pattern
from lgmcts.patterns.curve import PRIOR_NOISE_SIGMA_M, PRIOR_NOISE_TRUNC
from lgmcts.scene import Pose2D
from lgmcts.scene.grid import Grid

from pattern_scenes import BIG_BLOCK, CAN, L_PRISM, SHAPES, WS, empty_table, place_sequentially

DRAWS = 150
CASES = [("line", n) for n in (2, 3, 5, 8)] + [("circle", n) for n in (3, 4, 6, 8)] + \
        [("rectangle", n) for n in (4, 5, 6, 8)] + [("tower", n) for n in (2, 3, 5)] + [("spatial", n) for n in (1, 2)]
SHAPE_SETS = {"blocks": (BIG_BLOCK,), "mixed": SHAPES}


def make_goal(pattern, n, draw):
    if pattern == "spatial":
        rel = [("left",), ("front",), ("right", "behind"), ("left", "front")][draw % 4]
        return Goal("spatial", tuple(range(n)), rel, anchor=n)
    return Goal(pattern, tuple(range(n)))


def start_scene(pattern, n, shapes, rng):
    if pattern != "spatial":
        return empty_table(n, shapes)
    s = empty_table(n + 1, shapes)
    return s.with_pose(n, Pose2D(float(rng.uniform(0.47, 0.53)), float(rng.uniform(-0.25, 0.25)), 0.4))


@pytest.mark.parametrize("via_grid", [False, True], ids=["sample", "grid"])
@pytest.mark.parametrize("shapes", list(SHAPE_SETS), ids=list(SHAPE_SETS))
@pytest.mark.parametrize("pattern,n", CASES)
def test_completed_patterns_pass_their_checks(pattern, n, shapes, via_grid):
    rng = np.random.default_rng(1000 + n)
    failures = []
    for draw in range(DRAWS):
        goal = make_goal(pattern, n, draw)
        s = place_sequentially(goal, start_scene(pattern, n, SHAPE_SETS[shapes], rng), rng, via_grid=via_grid)
        if s is None:
            failures.append("empty density")
            continue
        if pattern == "spatial" and n > 1:  # several objects in one sector may overlap: f_free's job
            r = get_pattern(pattern).check(goal, s)
            ok, why = r.ok, r.reason
        else:
            rep = check_goals(GoalSet((goal,)), s)
            ok, why = rep.ok, rep.failures
        if not ok:
            failures.append(why)
    assert len(failures) <= 0.01 * DRAWS, failures[:3]


@pytest.mark.parametrize("pattern", ["line", "circle", "rectangle", "tower", "spatial"])
def test_same_seed_same_samples(pattern):
    goal = make_goal(pattern, 4, 0)
    runs = []
    for _ in range(2):
        rng = np.random.default_rng(7)
        s = place_sequentially(goal, start_scene(pattern, 4, SHAPES, rng), rng, via_grid=False)
        runs.append([s.pose(i) for i in goal.objects])
    assert runs[0] == runs[1]


def contexts(pattern, n=5):
    """Contexts at k = 0, 1, 2 of one sampled arrangement."""
    rng = np.random.default_rng(3)
    goal = make_goal(pattern, n, 0)
    s = place_sequentially(goal, start_scene(pattern, n, (CAN,), rng), rng, via_grid=False)
    placed = [(i, s.pose(i)) for i in goal.objects]
    return goal, s, [PriorContext(goal, goal.objects[k], tuple(placed[:k]), s) for k in range(3)]


@pytest.mark.parametrize("pattern", ["line", "circle", "rectangle", "tower", "spatial"])
def test_densities_are_read_only_non_negative_grid_arrays(pattern):
    grid = Grid(WS)
    goal, s, ctxs = contexts(pattern)
    spec = get_pattern(pattern)
    for ctx in ctxs:
        d = spec.density(ctx, grid)
        assert d.shape == grid.shape and d.dtype == float
        assert np.all(d >= 0) and d.sum() > 0
        assert not d.flags.writeable
        assert spec.density(ctx, grid) is d  # cached


@pytest.mark.parametrize("pattern", ["line", "circle", "rectangle"])
def test_curve_density_is_a_narrow_gaussian_on_the_curve(pattern):
    grid = Grid(WS)
    goal, s, ctxs = contexts(pattern)
    spec = get_pattern(pattern)
    ctx = ctxs[2]
    nominal = spec.nominal(ctx)
    d = spec.density(ctx, grid)
    X, Y = grid.mesh
    dist = np.hypot(X - nominal[0], Y - nominal[1])
    assert dist[d > 0].max() <= PRIOR_NOISE_TRUNC * PRIOR_NOISE_SIGMA_M + 1e-12
    assert d[grid.index_of(*nominal)] == d.max()
    assert spec.yaw_hint(ctx) is not None


@pytest.mark.parametrize("pattern", ["line", "circle", "rectangle"])
def test_second_member_band_keeps_members_apart(pattern):
    grid = Grid(WS)
    goal, s, ctxs = contexts(pattern)
    spec = get_pattern(pattern)
    ctx = ctxs[1]
    p0 = ctx.placed[0][1]
    d = spec.density(ctx, grid)
    X, Y = grid.mesh
    dist = np.hypot(X - p0.x, Y - p0.y)
    assert dist[d > 0].min() >= 2 * s.obj(0).radius + 0.005
    assert 0 < (d > 0).sum() < 0.2 * d.size


def test_first_member_density_excludes_dead_ends():
    # 8 cans in a line need about 0.6 m: the middle of the table cannot start one
    grid = Grid(WS)
    s = empty_table(8, (BIG_BLOCK,))
    goal = Goal("line", tuple(range(8)))
    d = get_pattern("line").density(PriorContext(goal, 0, (), s), grid)
    assert d[grid.index_of(0.5, 0.0)] == 0 and d[grid.index_of(0.5, -0.3)] > 0
    small = get_pattern("line").density(PriorContext(Goal("line", (0, 1)), 0, (), s), grid)
    assert small[grid.index_of(0.5, 0.0)] > 0


def test_prism_members_use_their_bounding_radius():
    s = empty_table(4, (L_PRISM,))
    spec = get_pattern("circle")
    lo, _ = spec.spacing_band(4, s.obj(0).radius)
    assert lo >= 2 * s.obj(0).radius


@pytest.mark.parametrize("pattern", ["line", "circle", "rectangle"])
@pytest.mark.parametrize("n", [4, 7])
def test_affine_fast_path_matches_the_generic_tests(pattern, n, monkeypatch):
    from lgmcts.patterns import curve

    spec = get_pattern(pattern)
    grid = Grid(WS)
    r, starts = 0.03, ((0.4, -0.3), (0.5, 0.0), (0.62, 0.3))

    def masks(margin):
        monkeypatch.setattr(curve, "FIT_MARGIN_M", margin)
        first = curve._first_density.__wrapped__(spec, n, r, grid)
        return [first] + [curve._second_density.__wrapped__(spec, n, r, p0, grid) for p0 in starts]

    m = curve.FIT_MARGIN_M
    fast, fast_strict = masks(m), masks(m + 1e-7)
    monkeypatch.setattr(curve, "_affine_maps", lambda *_: None)
    slow, slow_strict = masks(m), masks(m + 1e-7)
    assert sum(f.sum() for f in fast) > 0
    for f, fs, s, ss in zip(fast, fast_strict, slow, slow_strict):
        # equal up to floating-point ties on the boundary: each strict mask lies inside the other
        assert np.all(fs <= s) and np.all(ss <= f)


class FixedSpacingLine(CurvePattern):
    """A user pattern that is not affine in p1: members 0.1 m apart along p0 -> p1."""

    name = "fixed_line"
    key_phrases = ("a line with 10 cm gaps",)
    min_objects = 2

    def positions(self, p0, p1, n):
        p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
        u = p1 - p0
        u = u / np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), 1e-12)
        return p0[..., None, :] + 0.1 * np.arange(n)[:, None] * u[..., None, :]

    def tangents(self, p0, p1, n):
        u = np.asarray(p1, dtype=float) - np.asarray(p0, dtype=float)
        return np.repeat(np.arctan2(u[..., 1], u[..., 0])[..., None], n, axis=-1)

    def spacing_band(self, n, radius_m):
        return 0.098, 0.102

    def check(self, goal, scene):
        return get_pattern("line").check(goal, scene)


def test_non_affine_user_curve_uses_the_generic_path():
    from lgmcts.patterns import curve

    spec = FixedSpacingLine()
    assert curve._affine_maps(spec, 5) is None
    grid = Grid(WS)
    goal = Goal("fixed_line", tuple(range(5)))
    s = empty_table(5, (CAN,))
    rng = np.random.default_rng(5)
    placed = []
    for oid in goal.objects:
        ctx = PriorContext(goal, oid, tuple(placed), s)
        d = spec.density(ctx, grid)
        assert d.sum() > 0
        pose = spec.sample(ctx, rng)
        s = s.with_pose(oid, pose)
        placed.append((oid, pose))
    assert spec.check(goal, s).ok
    assert check_goals(GoalSet((Goal("line", goal.objects),)), s).ok
