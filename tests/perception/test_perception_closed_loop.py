"""Planning on what the camera saw: the clearance that covers the fit error, and the second look
when the instruction cannot be grounded in the first."""

import math

import numpy as np
import pytest

from lgmcts.bench import get_suite
from lgmcts.bench.methods import MethodOutcome, RunConfig, _ungrounded, evaluate, planner_config
from lgmcts.bench.perceived import doubtful_objects, look_again, perceive_task
from lgmcts.perception.margins import OUTLINE_ERROR_M, outline_excess_m, perceived_clearance_m
from lgmcts.planner.config import PLACEMENT_CLEARANCE_M
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.geometry import object_footprint_at


def test_plans_on_perceived_scenes_keep_twice_the_outline_error_more_clearance():
    assert planner_config(RunConfig(perceive="none")).clearance_m == PLACEMENT_CLEARANCE_M
    for mode in ("clean", "realistic", "labelled"):
        got = planner_config(RunConfig(perceive=mode, max_iter=77))
        assert got.max_iter == 77
        assert math.isclose(got.clearance_m, PLACEMENT_CLEARANCE_M + 2 * OUTLINE_ERROR_M)
    assert math.isclose(perceived_clearance_m(0.001), 0.001 + 2 * OUTLINE_ERROR_M)


def test_outline_excess_is_how_far_the_truth_sticks_out():
    from shapely.geometry import box

    true_fp = box(0.0, 0.0, 0.04, 0.04)
    assert outline_excess_m(true_fp, box(-0.01, -0.01, 0.05, 0.05)) == 0.0  # inside: nothing sticks out
    assert math.isclose(outline_excess_m(true_fp, box(0.0, 0.0, 0.04, 0.037)), 0.003)
    assert math.isclose(outline_excess_m(true_fp, box(0.002, 0.0, 0.04, 0.037)), math.hypot(0.002, 0.003))
    assert outline_excess_m(true_fp, box(0.1, 0.1, 0.2, 0.2)) == math.inf


@pytest.fixture(scope="module")
def dev_looks():
    suite = get_suite("elgr-v1")
    return [(i, perceive_task(suite.generate(i), "realistic", seed=i)) for i in (1, 2, 3)]


def test_the_documented_outline_error_covers_what_the_camera_gets_wrong(dev_looks):
    errs = []
    for _, look in dev_looks:
        seen, truth = look.task.scene, look.truth
        for o in truth.objects:
            if seen.has(o.id) and not truth.above(o.id) and seen.obj(o.id).name != "object":
                q = seen.obj(o.id)
                errs.append(outline_excess_m(object_footprint_at(o, o.pose), object_footprint_at(q, q.pose)))
    assert len(errs) >= 20
    assert np.percentile(errs, 95) <= OUTLINE_ERROR_M  # the bound the clearance is made of
    assert max(errs) <= 1.5 * OUTLINE_ERROR_M
    assert np.median(errs) >= 0.2 * OUTLINE_ERROR_M  # not a bound far above the error (the margin costs room)


def _obj(i, name, height, x, y, size=0.04):
    return SceneObject(i, name, "red", Box((size, size, height)), Pose2D(x, y))


def test_doubtful_objects_are_the_unnamed_the_tall_and_the_overlapping():
    seen = Scene(Workspace(), (
        _obj(0, "square", 0.018, 0.35, -0.2),
        _obj(1, "object", 0.018, 0.45, -0.2),  # could not be named
        _obj(2, "block", 0.036, 0.55, -0.2),  # twice as tall as the flattest: perhaps on a hidden one
        _obj(3, "square", 0.03, 0.65, -0.2),  # taller, but less than STACK_HEIGHT_RATIO times
        _obj(4, "square", 0.018, 0.45, 0.1),
        _obj(5, "square", 0.018, 0.48, 0.1),  # overlaps 4 by 10 mm
    ))
    assert doubtful_objects(seen) == (1, 2, 4, 5)
    assert doubtful_objects(Scene(Workspace(), (_obj(0, "square", 0.018, 0.4, 0.0),))) == ()


def test_only_an_ungrounded_method_looks_again():
    assert _ungrounded(MethodOutcome(parse_ok=False, failure="parse: no object in the scene is 'the stars'."))
    assert _ungrounded(MethodOutcome(parse_ok=True, failure="infeasible: the start scene is not a valid "
                                                           "arrangement and no goal moves the objects involved: x"))
    assert not _ungrounded(MethodOutcome(parse_ok=True, failure="unsolved: budget"))
    assert not _ungrounded(MethodOutcome(parse_ok=True, plan_ok=True))


def test_a_square_standing_on_a_hidden_flower_is_moved_aside_on_the_second_look():
    # dev task 304: a cyan square lies on a pink flower it hides whole; the camera sees one block,
    # 36 mm tall, on the table, and "the flowers" are two: too few for a circle
    task = get_suite("elgr-v1").generate(304)
    assert task.scene.obj(2).on == 7
    first = perceive_task(task, "realistic", seed=304)
    assert not first.task.scene.has(7) and first.prelude == ()
    again = look_again(task, first, "realistic", seed=304)
    assert again is not None and [a.object for a in again.prelude] == [2]
    assert again.truth.obj(2).on is None  # moved to the table, in its true frame
    seen = again.task.scene
    assert seen.has(7) and seen.obj(7).name == "flower" and seen.obj(7).color == "pink"


@pytest.mark.parametrize("index", [572])
def test_a_move_next_to_a_footprint_fitted_too_small_no_longer_collides(index):
    # dev task 572: with the true scenes' 3 mm clearance, the olive cross was placed 3.05 mm from
    # the perceived purple cross, and 0 mm from the true one (exec collision)
    task = get_suite("elgr-v1").generate(index)
    rec = evaluate(task, "lgmcts", RunConfig(execute="fast", perceive="realistic")).record
    assert rec["exec_ok"] is True, rec["failure"]


def _kit(i, name, x, y, yaw=0.0, across=0.05):
    from lgmcts.bench.objects import kitting_shape

    return SceneObject(i, name, "red", kitting_shape(name, across), Pose2D(x, y, yaw))


def test_a_symmetric_outline_leaves_its_frame_in_doubt_when_the_origin_is_off_its_centroid():
    from lgmcts.perception.margins import frame_alternatives
    from lgmcts.scene.geometry import object_footprint_at

    tri = _kit(0, "triangle", 0.5, 0.1, 0.4)
    alts = frame_alternatives(tri)
    assert len(alts) == 2  # three turns of 120 deg look alike
    fp = object_footprint_at(tri, tri.pose)
    c = tri.shape.footprint.centroid
    for p in alts:
        assert object_footprint_at(tri, p).symmetric_difference(fp).area < 1e-3 * fp.area  # looks the same
        assert math.isclose(math.hypot(p.x - 0.5, p.y - 0.1), math.sqrt(3) * math.hypot(c.x, c.y), rel_tol=1e-6)
    assert len(frame_alternatives(_kit(1, "star", 0.5, 0.1))) == 4
    for name in ("hexagon", "cross", "square", "disc", "letter V", "heart"):  # origin at the centroid, or no turn
        assert frame_alternatives(_kit(2, name, 0.5, 0.1)) == (), name


def test_a_placement_near_the_edge_of_the_cone_is_not_robust_to_the_anchors_frame():
    from lgmcts.goals import Goal, GoalSet
    from lgmcts.patterns import check_goals
    from lgmcts.perception.margins import holds_in_every_frame

    goals = GoalSet((Goal("spatial", (1,), ("behind",), 0),))
    for deg, robust in ((0.0, True), (38.0, False)):
        a = math.radians(deg)
        scene = Scene(Workspace(), (_kit(0, "triangle", 0.45, 0.0, 0.3, across=0.058),
                                    _obj(1, "square", 0.018, 0.45 + 0.08 * math.cos(a), 0.08 * math.sin(a))))
        assert check_goals(goals, scene).ok  # as planned, within 45 deg either way
        assert holds_in_every_frame(scene, goals) is robust, deg


def test_a_goal_placed_at_the_edge_of_its_tolerance_is_planned_again_with_margin():
    # dev task 729: the diamond was placed 39.5 deg off 'behind' a star seen in another of its
    # five frames (4.8 mm off the true origin) and ended 46 deg off (at most 45)
    task = get_suite("elgr-v1").generate(729)
    rec = evaluate(task, "lgmcts", RunConfig(execute="fast", perceive="realistic")).record
    assert rec["exec_ok"] is True, rec["failure"]


def test_two_touching_objects_seen_as_one_poorly_fitted_outline_are_parted_on_the_second_look():
    # dev task 402: a blue letter E touching a blue disc is seen as one "spoon" (IoU 0.69), the
    # disc not at all; moving the spoon aside (the E, in truth) shows both
    task = get_suite("elgr-v1").generate(402)
    first = perceive_task(task, "realistic", seed=402)
    assert not first.task.scene.has(1) and 6 in first.poor_fits
    again = look_again(task, first, "realistic", seed=402)
    assert again is not None and 6 in [a.object for a in again.prelude]
    seen = again.task.scene
    assert seen.has(1) and seen.obj(1).name == "disc" and seen.obj(1).color == "blue"


def test_an_invented_object_is_not_moved_aside():
    # test task 937 crashed here: a doubtful object with no true counterpart was "moved" in truth
    from lgmcts.bench.perceived import Look
    from lgmcts.bench.suite import Task
    from lgmcts.goals import GoalSet

    truth = Scene(Workspace(), (_obj(0, "square", 0.018, 0.4, -0.2),))
    seen = Scene(Workspace(), (_obj(0, "square", 0.018, 0.401, -0.2), _obj(5, "object", 0.018, 0.6, 0.2)))
    task = Task("elgr-v1", 0, "x", truth, GoalSet(), truth, "")
    assert look_again(task, Look(replace_scene(task, seen), truth), "realistic", seed=0) is None


def replace_scene(task, scene):
    from dataclasses import replace

    return replace(task, scene=scene)


def test_an_object_lifted_to_look_under_it_is_not_put_down_over_what_it_hid():
    # dev task 600: a flower lifted off a letter E it hid was set down partly on the E
    from lgmcts.bench.perceived import ASIDE_MARGIN_M, _aside
    from lgmcts.scene.geometry import footprint_at

    ws = Workspace((0.25, 0.55), (-0.15, 0.15))  # a small table: random spots often meet the object's own
    seen = Scene(ws, (_obj(0, "square", 0.036, 0.4, 0.0, size=0.06),))
    here = footprint_at(seen.obj(0).shape, seen.pose(0))
    rng = np.random.default_rng(3)
    spots = [_aside(seen, 0, rng) for _ in range(30)]
    spots = [p for p in spots if p is not None]
    assert len(spots) >= 10
    for p in spots:
        assert footprint_at(seen.obj(0).shape, p).distance(here) >= ASIDE_MARGIN_M - 0.02  # clear of it
        assert not footprint_at(seen.obj(0).shape, p).intersects(here)
