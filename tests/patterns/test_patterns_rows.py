"""Rows of objects of different sizes (evenly gapped lines) and spatial goals with long objects."""

import math

import numpy as np
import pytest

from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import PriorContext, check_goals, get_pattern
from lgmcts.patterns.curve import PRIOR_NOISE_SIGMA_M, PRIOR_NOISE_TRUNC, SPACING_CLEARANCE_M
from lgmcts.patterns.extents import half_extent, side_by_side_offset
from lgmcts.patterns.line import LINE_REPEAT_GAP_MAX_M, LINE_TAIL_REPEAT_GAP_M
from lgmcts.patterns.spatial import check_spatial
from lgmcts.scene import Box, Cylinder, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.grid import Grid

from pattern_scenes import place_sequentially

TABLE = Workspace((0.2, 1.0), (-0.5, 0.5))  # the structformer-v1 table
PLATE = Cylinder(0.11, 0.02)
CUP = Cylinder(0.04, 0.09)
FORK = Box((0.19, 0.025, 0.013))
KNIFE = Box((0.22, 0.02, 0.013))
SPOON = Box((0.17, 0.04, 0.013))
NOISE = PRIOR_NOISE_TRUNC * PRIOR_NOISE_SIGMA_M


def table_with(shapes) -> Scene:
    return Scene(TABLE, tuple(SceneObject(k, "thing", "red", shp, Pose2D(0.6, 0.0)) for k, shp in enumerate(shapes)))


def along_gaps(scene: Scene, ids) -> list[float]:
    """Gaps (m) between consecutive footprints along the direction of the first two (placement order)."""
    p = [scene.pose(i) for i in ids]
    ang = math.atan2(p[1].y - p[0].y, p[1].x - p[0].x)
    u = np.array([math.cos(ang), math.sin(ang)])
    s = [float(np.array([q.x - p[0].x, q.y - p[0].y]) @ u) for q in p]
    e = [half_extent(scene.obj(i).shape, scene.pose(i).yaw, ang) for i in ids]
    return [s[k] - s[k - 1] - e[k - 1] - e[k] for k in range(1, len(ids))]


def test_a_plate_among_cups_fits_where_even_spacing_by_the_largest_radius_cannot():
    # even spacing by the plate's radius needs 5 * (0.22 + clearance) > 1.0 m; the row needs about 0.6 m
    s = table_with([CUP, CUP, PLATE, CUP, CUP, CUP])
    goal = Goal("line", tuple(range(6)))
    d = get_pattern("line").density(PriorContext(goal, 0, (), s), Grid(TABLE))
    assert d.sum() > 0


@pytest.mark.parametrize("via_grid", [False, True], ids=["sample", "grid"])
@pytest.mark.parametrize("shapes", [[CUP, PLATE, CUP, CUP, Box((0.12, 0.08, 0.05))], [FORK, KNIFE, SPOON],
                                    [SPOON, CUP, FORK, PLATE]], ids=["plate-cups", "utensils", "mixed"])
def test_heterogeneous_rows_pass_their_checks_and_are_evenly_gapped(shapes, via_grid):
    rng = np.random.default_rng(11)
    goal = Goal("line", tuple(range(len(shapes))))
    failures, draws = [], 100
    for _ in range(draws):
        s = place_sequentially(goal, table_with(shapes), rng, via_grid=via_grid)
        if s is None:
            failures.append("empty density")
            continue
        rep = check_goals(GoalSet((goal,)), s)
        if not rep.ok:
            failures.append(rep.failures)
            continue
        gaps = along_gaps(s, goal.objects)
        assert min(gaps) >= SPACING_CLEARANCE_M - 2 * NOISE - 1e-9
        want = gaps[0] if gaps[0] <= LINE_REPEAT_GAP_MAX_M else LINE_TAIL_REPEAT_GAP_M
        assert all(abs(g - want) <= 2 * NOISE + 1e-6 for g in gaps[1:]), gaps
    assert len(failures) <= 0.01 * draws, failures[:3]


def test_elongated_members_lie_side_by_side_along_the_row():
    rng = np.random.default_rng(2)
    s = table_with([FORK, KNIFE, SPOON, FORK])
    goal = Goal("line", (0, 1, 2, 3))
    s = place_sequentially(goal, s, rng, via_grid=False)
    ang = math.atan2(s.pose(1).y - s.pose(0).y, s.pose(1).x - s.pose(0).x)
    assert side_by_side_offset(FORK) == pytest.approx(math.pi / 2)
    for i in (1, 2, 3):  # every member after the first: tangent + pi/2, narrow side along the row
        d = (s.pose(i).yaw - ang - math.pi / 2 + math.pi) % (2 * math.pi) - math.pi
        assert abs(d) < 1e-9
        assert half_extent(s.obj(i).shape, s.pose(i).yaw, ang) == pytest.approx(s.obj(i).shape.size[1] / 2)
    span = math.hypot(s.pose(3).x - s.pose(0).x, s.pose(3).y - s.pose(0).y)
    assert span < 0.5  # side by side: far shorter than four utensils end to end (> 0.8 m)


def test_square_and_round_members_keep_the_tangent_yaw():
    assert side_by_side_offset(CUP) == 0.0 and side_by_side_offset(Box((0.05, 0.05, 0.05))) == 0.0
    assert side_by_side_offset(Box((0.03, 0.06, 0.02))) == 0.0  # already narrow along x


def test_the_second_member_may_straddle_an_object_at_a_low_weight():
    s = table_with([FORK, KNIFE, SPOON])
    s = s.with_pose(0, Pose2D(0.6, 0.2, 0.0))  # long axis along x: 12.5 mm along a row in y
    goal = Goal("line", (0, 1, 2))
    grid = Grid(TABLE)
    d = get_pattern("line").density(PriorContext(goal, 1, ((0, s.pose(0)),), s), grid)
    near = d[grid.index_of(0.6, 0.2 - 0.0125 - 0.01 - SPACING_CLEARANCE_M - 0.03)]
    far = d[grid.index_of(0.6, 0.2 - 0.0125 - 0.01 - 0.25)]  # across a plate 0.22 m wide
    assert near == d.max() > far > 0


@pytest.mark.parametrize("rel", [("right",), ("left",), ("front",), ("left", "behind")])
@pytest.mark.parametrize("shape", [KNIFE, SPOON, CUP], ids=["knife", "spoon", "cup"])
def test_spatial_prior_next_to_a_plate_uses_footprint_gaps(rel, shape):
    s = Scene(TABLE, (SceneObject(0, "thing", "red", shape, Pose2D(0.3, 0.4)),
                      SceneObject(1, "plate", "white", Cylinder(0.1, 0.02), Pose2D(0.6, 0.0))))
    goal = Goal("spatial", (0,), rel, anchor=1)
    spec = get_pattern("spatial")
    grid = Grid(TABLE)
    ctx = PriorContext(goal, 0, (), s)
    d = spec.density(ctx, grid)
    assert d.sum() > 20
    rng = np.random.default_rng(4)
    gaps = []
    for i, j in zip(*np.nonzero(d)):
        x, y = grid.sample_in_cell(i, j, rng)
        t = s.with_pose(0, Pose2D(x, y, spec.yaw(ctx, x, y, rng)))
        assert check_spatial(goal, t).ok
        assert check_goals(GoalSet((goal,)), t).ok  # no overlap with the plate, inside the table
        gaps.append(float(t.obj(0).footprint.distance(t.obj(1).footprint)))
    assert min(gaps) < 0.03  # a long object can lie right next to the anchor
    assert max(gaps) <= 0.15


def test_long_objects_turn_their_narrow_side_to_the_anchor():
    s = Scene(TABLE, (SceneObject(0, "knife", "red", KNIFE, Pose2D(0.3, 0.4)),
                      SceneObject(1, "plate", "white", PLATE, Pose2D(0.6, 0.0))))
    spec = get_pattern("spatial")
    ctx = PriorContext(Goal("spatial", (0,), ("right",), anchor=1), 0, (), s)
    assert spec.yaw_hint(ctx) == pytest.approx(-math.pi / 2 + math.pi / 2)  # long axis along x, across "right"
    round_scene = Scene(TABLE, (SceneObject(0, "cup", "red", CUP, Pose2D(0.3, 0.4)), s.obj(1)))
    assert spec.yaw_hint(PriorContext(Goal("spatial", (0,), ("right",), anchor=1), 0, (), round_scene)) is None
