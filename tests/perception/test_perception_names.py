"""Names between kitting outlines that look alike through the camera: stars and flowers, flat
oblong boxes, and what the closed loop does with a name in doubt (it looks again)."""

import math

import numpy as np
import pytest

from lgmcts.bench.perceived import Look, doubtful_objects, mentions, names_in_doubt
from lgmcts.perception.catalogue import score_scene
from lgmcts.perception.naming import box_has_name
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.outlines import NEAR_AMBIGUOUS_Z, OUTLINE_AMBIGUOUS_IOU, choose_outline, near_outline_evidence
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene.catalogue import kitting_shape
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Box

FAR_SPOTS = ((0.66, -0.32), (0.66, -0.16), (0.66, 0.0), (0.66, 0.16), (0.66, 0.32), (0.58, -0.24),
             (0.58, 0.08), (0.58, 0.24))  # 0.72 to 0.80 m from the camera: 1.8 to 2.1 mm between samples


def _far_scene(seed):
    """Stars and flowers (36 to 46 mm, alternating) on ``FAR_SPOTS``, seeded."""
    rng = np.random.default_rng(seed)
    objs = []
    for k, (x, y) in enumerate(FAR_SPOTS):
        name = ("star", "flower")[(k + seed) % 2]
        objs.append(SceneObject(k, name, str(rng.choice(["red", "blue", "green", "yellow"])),
                                kitting_shape(name, float(rng.uniform(0.036, 0.046))),
                                Pose2D(x, y, float(rng.uniform(-math.pi, math.pi)))))
    return Scene(Workspace(), tuple(objs))


def _stars_and_flowers(seed):
    scene = _far_scene(seed)
    objs = scene.objects
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=seed))
    pairs = {o.true_id: o.perceived_id for o in score_scene(scene, res.scene).objects}
    info = {p.object_id: p for p in res.objects}
    return [(o.name, res.scene.obj(pairs[o.id]).name, info[pairs[o.id]].alternatives) for o in objs]


@pytest.fixture(scope="module")
def far_stars_and_flowers():
    """Small (36 to 46 mm) stars and flowers far from the camera, in three seeded layouts where
    the higher IoU alone called three of the twelve stars flowers (one with no warning)."""
    return [row for seed in (0, 6, 8) for row in _stars_and_flowers(seed)]


def test_far_small_stars_are_not_taken_for_flowers(far_stars_and_flowers):
    assert [r for r in far_stars_and_flowers if r[0] != r[1]] == []


def test_a_star_or_flower_name_is_never_wrong_without_its_rival_reported(far_stars_and_flowers):
    for truth, seen, alternatives in far_stars_and_flowers:
        assert seen == truth or truth in alternatives, (truth, seen, alternatives)


def test_the_star_flower_evidence_is_the_iou_gain_about_its_measured_midpoint():
    # the class means (dev): clear either way, and the same in either order
    assert near_outline_evidence("star", "flower", iou_gain=0.02) > 2
    assert near_outline_evidence("star", "flower", iou_gain=-0.05) < -2
    assert near_outline_evidence("flower", "star", iou_gain=0.05) == \
        pytest.approx(-near_outline_evidence("star", "flower", iou_gain=-0.05))
    # a flower's IoU a little higher than a star's is what a blurred star looks like: a star
    assert near_outline_evidence("star", "flower", iou_gain=-0.005) > 0
    # ... a star's IoU as high as a flower's, clearly one
    assert near_outline_evidence("star", "flower", iou_gain=0.0) > NEAR_AMBIGUOUS_Z


def test_choose_outline_names_the_likelier_and_reports_the_other_when_in_doubt():
    assert choose_outline({"flower": 0.80, "star": 0.805, "pentagon": 0.75}) == ("star", ())
    assert choose_outline({"flower": 0.86, "star": 0.80}) == ("flower", ())
    assert choose_outline({"flower": 0.81, "star": 0.80}) == ("star", ("flower",))  # behind, but below the midpoint
    assert choose_outline({"flower": 0.825, "star": 0.80}) == ("flower", ("star",))
    # the pair is weighed even with another outline between them
    assert choose_outline({"flower": 0.80, "pentagon": 0.799, "star": 0.798})[0] == "star"
    # other pairs keep the IoU rule: the best, the other reported when within OUTLINE_AMBIGUOUS_IOU
    assert choose_outline({"hexagon": 0.90, "pentagon": 0.90 - OUTLINE_AMBIGUOUS_IOU / 2}) == \
        ("hexagon", ("pentagon",))
    assert choose_outline({"hexagon": 0.90, "pentagon": 0.85}) == ("hexagon", ())


def test_only_flat_oblong_boxes_of_kitting_size_have_no_name():
    assert not box_has_name(Box((0.045, 0.03, 0.018)))  # a diamond's or letter E's box
    assert box_has_name(Box((0.045, 0.042, 0.018)))  # a kitting square
    assert box_has_name(Box((0.05, 0.03, 0.04)))  # a block
    assert box_has_name(Box((0.12, 0.08, 0.05)))  # a household box
    assert box_has_name(Box((0.19, 0.025, 0.013)))  # a fork


def test_a_diamond_whose_box_fits_its_view_as_well_is_a_diamond():
    # elgr-v1 dev task 9 as `bench run --perceive realistic` sees it, after lifting the object on top
    # of a stack: the diamond's box came within the simpler model's margin of its outline, and it
    # was named "block" (so "the red diamond" did not parse)
    from lgmcts.bench import get_suite
    from lgmcts.bench.perceived import perceive_task

    task = get_suite("elgr-v1").generate(9)
    look = perceive_task(task, "realistic", seed=9)
    assert task.scene.obj(0).name == "diamond" and look.prelude  # (the second look)
    assert look.task.scene.obj(0).name == "diamond"


def _obj(i, name, x, y):
    return SceneObject(i, name, "red", kitting_shape(name, 0.045), Pose2D(x, y, 0.0))


def test_names_in_doubt_are_those_the_instruction_names():
    seen = Scene(Workspace(), (_obj(0, "flower", 0.4, 0.0), _obj(1, "hexagon", 0.5, 0.2), _obj(2, "star", 0.6, -0.2)))
    look = Look(task=type("T", (), {"scene": seen})(), truth=seen, name_doubts=((0, ("star",)), (1, ("disc",))))
    assert names_in_doubt(look, "Put all stars in a line.") == (0,)  # the flower may be the third star
    assert names_in_doubt(look, "Put the red flower left of the star.") == (0,)
    assert names_in_doubt(look, "Put the discs in a circle.") == (1,)
    assert names_in_doubt(look, "Put the red hexagon behind the red star.") == (0, 1)
    assert names_in_doubt(look, "Put the letter E left of the square.") == ()
    assert doubtful_objects(seen, name_doubts=look.name_doubts) == (0, 1)


def test_mentions_is_by_whole_words_singular_or_plural():
    assert mentions("Place all stars except the red one in a line.", "star")
    assert mentions("Put the Letter E left of it.", "letter E")
    assert mentions("Put the boxes in a row.", "box") and mentions("Line up the knives.", "knife")
    assert not mentions("Put the starfish down.", "star") and not mentions("Place the disco ball.", "disc")


def test_a_run_looks_again_at_a_star_in_doubt_before_planning_on_a_parse_that_worked():
    # far small stars and flowers (layout 2): the camera calls one star a flower, with the star as
    # its alternative; "the stars" parse on that view (three of them), but the flower in doubt is
    # what the instruction names, so the robot moves it nearer the camera and looks again
    from dataclasses import replace

    from lgmcts.bench import get_suite
    from lgmcts.bench.methods import RunConfig, evaluate
    from lgmcts.language import parse

    scene = _far_scene(2)
    text = "Put the stars in a line."
    task = replace(get_suite("elgr-v1").generate(0), index=2, scene=scene, instruction=text, target=scene,
                   goals=parse(text, scene).goals, meta={})
    ev = evaluate(task, "lgmcts", RunConfig(perceive="realistic", execute="none", max_iter=2000))
    assert ev.record["parse_ok"] and ev.plan is not None, ev.record
    moved = [a for a in ev.plan.actions if a.purpose == "relocate"]
    assert [scene.obj(a.object).name for a in moved] == ["star"], ev.record
    # seen again nearer the camera, it is a star; the other objects keep the names the first look
    # gave them without doubt (in this second draw of the noise another far star reads as a flower)
    assert ev.record["goal_match"] is True, ev.record  # all four stars in the line


def test_a_disc_whose_corners_are_in_doubt_is_seen_again_nearer_the_camera():
    # elgr-v1 dev task 133, as `bench run --perceive realistic --seed 1` sees it: a small far disc
    # reads as a hexagon (round evidence +2.2: within ROUND_AMBIGUOUS_Z), and the parse on that view
    # silently leaves it out of "all discs except the purple one"
    from lgmcts.bench import get_suite
    from lgmcts.bench.perceived import look_again, perceive_task
    from lgmcts.language import parse

    task = get_suite("elgr-v1").generate(133)
    look = perceive_task(task, "realistic", seed=100_003 + 133)
    assert (task.scene.obj(6).name, look.task.scene.obj(6).name) == ("disc", "hexagon")
    assert dict(look.name_doubts)[6] == ("disc",)
    assert parse(task.instruction, look.task.scene).goals != task.goals  # the silent wrong goal
    assert names_in_doubt(look, task.instruction) == (6,)
    again = look_again(task, look, "realistic", seed=100_003 + 133, ids=(6,))
    assert again.task.scene.obj(6).name == "disc"
    assert parse(task.instruction, again.task.scene).goals == task.goals


def test_lgmcts_run_warns_when_the_instruction_names_an_object_whose_name_is_in_doubt(tmp_path, capsys):
    # far small stars and flowers (layout 2, noise seed 2): one of them is named in doubt between the two
    import json

    from lgmcts.cli import main
    from lgmcts.perception.render import write_frame

    write_frame(add_realistic_noise(render_frame(_far_scene(2)), seed=2), tmp_path / "cam")
    cam = tmp_path / "cam"
    base = ["run", "--rgb", str(cam / "rgb.png"), "--depth", str(cam / "depth.npy"), "--camera", str(cam / "camera.json")]
    assert main(base + ["Put the stars in a line.", "--max-iter", "300", "--json"]) in (0, 1)
    report = json.loads(capsys.readouterr().out)
    assert len(report["name_doubts"]) == 1 and "'star'" in report["name_doubts"][0], report
    doubt = report["name_doubts"][0]
    assert ("may be a star" in doubt or "may be a flower" in doubt) and "--labels" in doubt
