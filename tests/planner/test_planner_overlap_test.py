"""The planner's placement checks (blockers, validate_plan, plan_to_poses' target check) use the one
overlap test of lgmcts.scene.geometry: they agree with it, pair by pair, on a catalogue of poses."""

import itertools
import math

import numpy as np
import pytest

from lgmcts.errors import GoalError
from lgmcts.planner import Action, Plan, PlannerConfig, plan_to_poses, validate_plan
from lgmcts.planner.state import PlanState, blockers
from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace
from lgmcts.scene.geometry import CLEARANCE_TOL_M, OVERLAP_AREA_TOL, footprint_at

L_SHAPE = ((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02), (-0.02, 0.02))
SHAPES = (Box((0.04, 0.04, 0.04)), Box((0.06, 0.02, 0.03)), Cylinder(0.025, 0.05), Prism(L_SHAPE, 0.02))


def _definition(a, b, clearance_m):
    """The overlap test, written out with shapely's scalar methods."""
    if clearance_m > CLEARANCE_TOL_M:
        return a.distance(b) < clearance_m - CLEARANCE_TOL_M
    return a.intersection(b).area > OVERLAP_AREA_TOL


def _scene(seed=5, n=12):
    rng = np.random.default_rng(seed)
    objs = []
    while len(objs) < n:
        o = SceneObject(len(objs), "thing", "red", SHAPES[len(objs) % len(SHAPES)],
                        Pose2D(float(rng.uniform(0.36, 0.64)), float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-3, 3))))
        if all(not _definition(o.footprint, q.footprint, 0.0) for q in objs):
            objs.append(o)
    return Scene(Workspace(), tuple(objs))


@pytest.mark.parametrize("clearance_m", (0.0, 0.003, 0.02))
def test_blockers_are_exactly_the_objects_the_overlap_test_names(clearance_m):
    scene = _scene()
    state = PlanState(scene, ())
    rng = np.random.default_rng(1)
    seen = 0
    for _ in range(150):
        obj = scene.obj(int(rng.integers(len(scene.objects))))
        pose = Pose2D(float(rng.uniform(0.36, 0.64)), float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-3, 3)))
        fp = footprint_at(obj.shape, pose)
        got = blockers(state, obj.id, pose, clearance_m=clearance_m)
        want = tuple(o.id for o in scene.objects if o.id != obj.id and _definition(fp, o.footprint, clearance_m))
        assert got == want
        seen += bool(want)
    assert seen > 20  # the catalogue exercises collisions, not only free poses


def test_validate_plan_rejects_exactly_the_overlapping_placements():
    scene = _scene()
    rng = np.random.default_rng(2)
    verdicts = set()
    for _ in range(80):
        obj = scene.obj(int(rng.integers(len(scene.objects))))
        pose = Pose2D(float(rng.uniform(0.36, 0.64)), float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-3, 3)))
        fp = footprint_at(obj.shape, pose)
        hit = any(_definition(fp, o.footprint, 0.0) for o in scene.objects if o.id != obj.id)
        report = validate_plan(scene, None, Plan("solved", (Action(obj.id, obj.pose, pose, None, "goal"),)))
        assert report.ok == (not hit), report.describe()
        if hit:
            assert report.action_index == 1 and "overlaps" in report.message
        verdicts.add(report.ok)
    assert verdicts == {True, False}


def test_plan_to_poses_refuses_overlapping_targets_and_accepts_touching_ones():
    blk = Box((0.04, 0.04, 0.04))
    scene = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.35 + 0.1 * i, -0.3)) for i in range(2)))
    with pytest.raises(GoalError, match="overlap"):
        plan_to_poses(scene, {0: Pose2D(0.5, 0.0), 1: Pose2D(0.53, 0.0)})
    # touching targets pass the target check (the search itself keeps a clearance, so it may not reach them)
    res = plan_to_poses(scene, {0: Pose2D(0.5, 0.0), 1: Pose2D(0.54, 0.0, 2 * math.pi)}, PlannerConfig(max_iter=50),
                        seed=0)
    assert res.status in ("solved", "unsolved")
    for a, b in itertools.combinations(res.final_scene.objects, 2):
        assert not _definition(a.footprint, b.footprint, 0.0)


def test_a_moved_state_reuses_its_parents_tables_with_the_moved_row_replaced():
    """PlanState.moved patches the parent's obstacle table (lazily) and discs; they equal a fresh
    state's, and blockers on a chain of moves name the same objects as on freshly built states."""
    rng = np.random.default_rng(11)
    state = PlanState(_scene(seed=7), ((),))
    for _ in range(15):
        state.obstacle_table, state.discs  # computed by the parent, so the child patches them
        oid = int(rng.integers(len(state.scene.objects)))
        pose = Pose2D(float(rng.uniform(0.32, 0.68)), float(rng.uniform(-0.35, 0.35)), float(rng.uniform(-3, 3)))
        child = state.moved(oid, pose, None, ((),))
        fresh = PlanState(state.scene.with_pose(oid, pose, None), ((),))
        assert "_table_from" in child.__dict__ and child.scene.pose(oid) == pose  # patched when first asked for
        for got, want in zip(child.obstacle_table, fresh.obstacle_table):
            assert got.shape == want.shape
            assert all(a.equals(b) for a, b in zip(got.ravel(), want.ravel())) if got.dtype == object else \
                np.array_equal(got, want)
        for got, want in zip(child.discs, fresh.discs):
            np.testing.assert_array_equal(got, want)
        probe = Pose2D(float(rng.uniform(0.36, 0.64)), float(rng.uniform(-0.2, 0.2)), 0.3)
        other = (oid + 1) % len(state.scene.objects)
        assert blockers(child, other, probe, clearance_m=0.003) == blockers(fresh, other, probe, clearance_m=0.003)
        state = child


@pytest.mark.parametrize("shape", SHAPES)
def test_inner_radius_is_a_disc_inside_the_footprint(shape):
    from shapely.geometry import Point

    from lgmcts.scene.geometry import inner_radius

    r = inner_radius(shape)
    fp = shape.footprint
    if not fp.contains(Point(0.0, 0.0)):
        assert r == 0.0
        return
    assert r > 0.0 and fp.buffer(1e-12).contains(Point(0.0, 0.0).buffer(r, quad_segs=64))
    assert not fp.contains(Point(0.0, 0.0).buffer(r * 1.01, quad_segs=64))  # the largest such disc


@pytest.mark.parametrize("clearance_m", (0.003, 0.02))
def test_blockers_agree_with_the_overlap_test_at_close_range_and_at_the_table_edge(clearance_m):
    """Poses right next to (and deep inside) other footprints, where the inner-disc shortcut
    decides, and poses whose bounding disc crosses the table edge: the same answers as the
    overlap test and the workspace test."""
    from lgmcts.scene.geometry import footprint_inside

    scene = _scene(seed=9)
    state = PlanState(scene, ())
    rng = np.random.default_rng(3)
    outcomes = set()
    for _ in range(300):
        obj, other = (scene.obj(int(i)) for i in rng.choice(len(scene.objects), 2, replace=False))
        gap = obj.radius + other.radius + float(rng.uniform(-0.06, 0.01))
        ang = float(rng.uniform(-math.pi, math.pi))
        pose = Pose2D(other.pose.x + gap * math.cos(ang), other.pose.y + gap * math.sin(ang), float(rng.uniform(-3, 3)))
        if rng.random() < 0.3:  # at the edge of the table
            pose = Pose2D(float(rng.choice([0.3, 0.7])) + float(rng.uniform(-0.03, 0.03)), pose.y, pose.yaw)
        fp = footprint_at(obj.shape, pose)
        got = blockers(state, obj.id, pose, clearance_m=clearance_m)
        if not footprint_inside(scene.workspace, fp):
            assert got is None
            outcomes.add("outside")
            continue
        want = tuple(o.id for o in scene.objects if o.id != obj.id and _definition(fp, o.footprint, clearance_m))
        assert got == want
        outcomes.add("hit" if want else "free")
    assert outcomes == {"outside", "hit", "free"}


@pytest.mark.parametrize("clearance_m", (0.0, 0.003))
def test_blockers_refuse_exactly_the_poses_that_meet_a_ghost(clearance_m):
    """A pose that meets a ghost footprint (where another object is about to go) is unusable
    (None); any other pose gets the same blockers as without ghosts."""
    scene = _scene(seed=4)
    state = PlanState(scene, ())
    rng = np.random.default_rng(6)
    ghosts = tuple(footprint_at(SHAPES[k], Pose2D(float(rng.uniform(0.36, 0.64)), float(rng.uniform(-0.2, 0.2)),
                                                  float(rng.uniform(-3, 3)))) for k in range(3))
    outcomes = set()
    for _ in range(300):
        obj = scene.obj(int(rng.integers(len(scene.objects))))
        g = ghosts[int(rng.integers(3))]
        c = g.centroid
        pose = Pose2D(c.x + float(rng.uniform(-0.08, 0.08)), c.y + float(rng.uniform(-0.08, 0.08)), float(rng.uniform(-3, 3)))
        fp = footprint_at(obj.shape, pose)
        got = blockers(state, obj.id, pose, clearance_m=clearance_m, ghosts=ghosts)
        if any(_definition(fp, q, clearance_m) for q in ghosts):
            assert got is None
            outcomes.add("ghost")
        else:
            assert got == blockers(state, obj.id, pose, clearance_m=clearance_m)
            outcomes.add("clear of ghosts")
    assert outcomes == {"ghost", "clear of ghosts"}


def test_a_chain_of_moves_patches_the_tables_of_states_never_asked():
    """States whose tables were never asked for pass the patch on: the last of a chain of moves
    has the table of a freshly built state."""
    rng = np.random.default_rng(12)
    state = PlanState(_scene(seed=8), ((),))
    state.obstacle_table
    for _ in range(6):
        oid = int(rng.integers(len(state.scene.objects)))
        pose = Pose2D(float(rng.uniform(0.32, 0.68)), float(rng.uniform(-0.35, 0.35)), float(rng.uniform(-3, 3)))
        state = state.moved(oid, pose, None, ((),))
    assert "_table_from" in state.__dict__
    fresh = PlanState(state.scene, ((),))
    for got, want in zip(state.obstacle_table, fresh.obstacle_table):
        assert all(a.equals(b) for a, b in zip(got.ravel(), want.ravel())) if got.dtype == object else \
            np.array_equal(got, want)
