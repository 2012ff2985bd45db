import numpy as np
import pytest

from lgmcts.goals import Goal
from lgmcts.patterns import TOWER_TOL_M, PriorContext, check_tower, get_pattern
from lgmcts.scene import Pose2D
from lgmcts.scene.grid import Grid

from pattern_scenes import WS, scene_at

GOAL = Goal("tower", (2, 0, 1))  # bottom to top: 2, then 0, then 1


def tower_scene(offset=0.0, on=(2, 0, None)):
    return scene_at([(0.5 + offset, 0.1), (0.5 + 2 * offset, 0.1), (0.5, 0.1)], on=list(on))


def test_proper_stack_passes():
    r = check_tower(GOAL, tower_scene(0.01))
    assert r.ok, r.reason
    assert r.metrics["max_offset_m"] == pytest.approx(0.01)


def test_offset_boundary():
    assert check_tower(GOAL, tower_scene(TOWER_TOL_M - 0.0005)).ok
    r = check_tower(GOAL, tower_scene(TOWER_TOL_M + 0.0005))
    assert not r.ok and "object 0 is 0.0155 m off the centre of object 2" in r.reason and "0.015 m" in r.reason


def test_on_must_name_the_member_below():
    r = check_tower(GOAL, tower_scene(0.0, on=(None, 0, None)))
    assert not r.ok and "object 0 rests on the table, not on object 2" in r.reason


def test_bottom_must_be_on_the_table():
    s = scene_at([(0.5, 0.1)] * 4, on=[2, 0, 3, None])
    r = check_tower(GOAL, s)
    assert not r.ok and "bottom of the tower, object 2, rests on object 3" in r.reason


def test_prior_stacks_on_the_member_below_in_order():
    spec = get_pattern("tower")
    s = scene_at([(0.4, 0.0), (0.6, 0.2), (0.55, -0.1)], yaws=[0.0, 0.0, 0.7])
    assert spec.ready(GOAL, 2, (), s) and not spec.ready(GOAL, 0, (), s) and not spec.ready(GOAL, 1, (2,), s)
    assert spec.ready(GOAL, 1, (2, 0), s)
    ctx = PriorContext(GOAL, 0, ((2, s.pose(2)),), s)
    assert spec.support(ctx) == 2
    assert spec.support(PriorContext(GOAL, 2, (), s)) is None
    grid = Grid(WS)
    d = spec.density(ctx, grid)
    assert d.shape == grid.shape and d.sum() == 1.0
    assert d[grid.index_of(0.55, -0.1)] == 1.0
    assert spec.yaw_hint(ctx) == pytest.approx(0.7)
    assert spec.sample(ctx, np.random.default_rng(0)) == Pose2D(0.55, -0.1, 0.7)


def test_first_member_density_keeps_footprint_inside():
    spec = get_pattern("tower")
    s = scene_at([(0.5, 0.0)] * 3)
    grid = Grid(WS)
    d = spec.density(PriorContext(GOAL, 2, (), s), grid)
    X, Y = grid.mesh
    r = s.obj(2).radius
    inside = (X - r > WS.x[0]) & (X + r < WS.x[1]) & (Y - r > WS.y[0]) & (Y + r < WS.y[1])
    assert d.sum() > 0.8 * inside.sum()
    assert not np.any(d[~inside])


def test_first_member_prior_keeps_the_widest_member_inside():
    # a narrow base (object 2, a 4 cm block) under a wide top (object 1, 8 x 3 cm): every member
    # stands at the base's centre, so the base keeps the top's bounding disc on the table
    from pattern_scenes import BLOCK
    from lgmcts.scene import Box

    spec = get_pattern("tower")
    s = scene_at([(0.5, 0.0)] * 3, shapes=[BLOCK, Box((0.08, 0.03, 0.04)), BLOCK])
    ctx = PriorContext(GOAL, 2, (), s)
    grid = Grid(WS)
    d = spec.density(ctx, grid)
    X, Y = grid.mesh
    r = max(s.obj(i).radius for i in GOAL.objects)
    assert r > s.obj(2).radius + 0.01
    inside = (X - r > WS.x[0]) & (X + r < WS.x[1]) & (Y - r > WS.y[0]) & (Y + r < WS.y[1])
    assert d.sum() > 0.8 * inside.sum() and not np.any(d[~inside])
    for seed in range(50):
        p = spec.sample(ctx, np.random.default_rng(seed))
        assert WS.x[0] + r <= p.x <= WS.x[1] - r and WS.y[0] + r <= p.y <= WS.y[1] - r
