"""Outline classification under realistic noise, rendered with MuJoCo: round outlines far from
the camera, rings whose edge looks cornered, and the evidence rule that decides between them.

Each scene is rendered from the default camera with seeded realistic noise and perceived
without masks; objects are matched to the truth as the round trips match them (centres and tops).
"""

import math

import numpy as np
import pytest

from lgmcts.perception.catalogue import score_scene
from lgmcts.perception.fit import ROUND_AMBIGUOUS_Z, round_evidence
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame
from lgmcts.scene.catalogue import kitting_shape
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D

FAR_SPOTS = ((0.66, -0.32), (0.66, -0.16), (0.66, 0.0), (0.66, 0.16), (0.66, 0.32), (0.58, -0.24),
             (0.58, 0.08), (0.58, 0.24))  # 0.72 to 0.80 m from the camera: 1.9 to 2.1 mm between samples


def _perceived(objects, seed):
    scene = Scene(Workspace(), tuple(objects))
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=seed))
    pairs = {o.true_id: res.scene.obj(o.perceived_id) for o in score_scene(scene, res.scene).objects}
    return scene, res, {o.id: pairs.get(o.id) for o in scene.objects}


@pytest.fixture(scope="module")
def far_round():
    """Far hexagons, pentagons and discs, alternating, small (36 to 46 mm across), in two seeded
    layouts (seed 7 holds a disc whose edge reads as cornered: the corners alone call it a hexagon)."""
    out = []
    for seed in (3, 7):
        rng = np.random.default_rng(seed)
        objs = []
        for k, (x, y) in enumerate(FAR_SPOTS):
            name = ("hexagon", "disc", "pentagon", "disc")[(k + seed) % 4]
            objs.append(SceneObject(k, name, str(rng.choice(["red", "blue", "green", "yellow"])),
                                    kitting_shape(name, float(rng.uniform(0.036, 0.046))),
                                    Pose2D(x, y, float(rng.uniform(-math.pi, math.pi)))))
        out.append(_perceived(objs, seed))
    return out


def test_far_hexagons_pentagons_and_discs_keep_their_names(far_round):
    got = [(t.name, (p.name if p is not None else None)) for scene, _, seen in far_round
           for t in scene.objects for p in [seen[t.id]]]
    assert [g for g in got if g[0] != g[1]] == []


def test_far_round_outlines_keep_their_yaw(far_round):
    for scene, res, _ in far_round:  # modulo the symmetry about the footprint's centroid
        yaws = [math.degrees(o.yaw_err_rad) for o in score_scene(scene, res.scene).objects if o.yaw_err_rad is not None]
        assert len(yaws) == 4 and max(yaws) <= 5.0, yaws


@pytest.fixture(scope="module")
def dev_stacks():
    """Catalogue development scenes 11 and 39 (seed 1): rings on top of towers, 0.61 and 0.76 m
    out, whose edges read as hexagons."""
    from lgmcts.perception.catalogue import catalogue_scene

    out = {}
    for i in (11, 39):
        scene = catalogue_scene(i, seed=1)
        res = perceive_frame(add_realistic_noise(render_frame(scene), seed=1000 + i))
        out[i] = (scene, {o.true_id: res.scene.obj(o.perceived_id) for o in score_scene(scene, res.scene).objects})
    return out


def test_rings_on_towers_whose_edge_looks_cornered_are_rings(dev_stacks):
    for i, ring in ((11, 5), (39, 5)):
        scene, seen = dev_stacks[i]
        assert scene.obj(ring).name == "ring" and scene.obj(ring).on is not None
        assert (seen[ring].name, seen[ring].shape.type) == ("ring", "cylinder"), i


def test_a_ring_on_a_square_is_a_ring_whatever_its_edge_looks_like():
    # a ring on a square, far out: its edge can look cornered; the hole through its middle cannot
    objs = [SceneObject(0, "square", "blue", kitting_shape("square", 0.056), Pose2D(0.62, 0.3, 0.3)),
            SceneObject(1, "ring", "red", kitting_shape("ring", 0.05), Pose2D(0.62, 0.3, 0.0), on=0),
            SceneObject(2, "square", "green", kitting_shape("square", 0.056), Pose2D(0.62, -0.3, 1.0)),
            SceneObject(3, "ring", "yellow", kitting_shape("ring", 0.048), Pose2D(0.62, -0.3, 0.0), on=2)]
    for seed in (1, 2):
        _, _, seen = _perceived(objs, seed)
        assert [(seen[i].name, seen[i].shape.type) for i in (1, 3)] == [("ring", "cylinder")] * 2


def test_the_evidence_adds_iou_gain_and_corners_in_units_of_their_spread():
    # typical hexagon, disc (the gain over the circle refined by IoU: dev means +0.016 and -0.021)
    assert round_evidence(0.013, 0.85) > 3 and round_evidence(-0.022, 0.1) < -3
    # a small IoU gain with weak corners is not enough; the same gain with clear corners is
    assert round_evidence(-0.002, 0.38) < 0 < round_evidence(-0.002, 0.7)
    # no corners to judge (the boundary mostly hidden): the IoU gain counts twice
    assert round_evidence(0.02, None) == pytest.approx(2 * round_evidence(0.02, 0.47))
    assert abs(round_evidence(-0.005, 0.47)) < ROUND_AMBIGUOUS_Z  # on the midpoint: ambiguous


@pytest.fixture(scope="module")
def partly_unseen():
    """Letters partly hidden from the camera (no readings behind taller neighbours): the letter V
    of catalogue development scene 14 (seed 1) and the letter E of elgr-v1 development task 25."""
    from lgmcts.bench.registry import get_suite
    from lgmcts.perception.catalogue import catalogue_scene

    cases = [(catalogue_scene(14, seed=1), 1014, 14), (get_suite("elgr-v1").generate(25).scene, 25, 6)]
    out = []
    for scene, noise_seed, obj in cases:
        res = perceive_frame(add_realistic_noise(render_frame(scene), seed=noise_seed), workspace=scene.workspace)
        pairs = {o.true_id: (res.scene.obj(o.perceived_id), o) for o in score_scene(scene, res.scene).objects}
        out.append((scene.obj(obj), *pairs[obj]))
    return out


def test_partly_unseen_letters_are_fitted_where_the_view_ends(partly_unseen):
    for truth, seen, score in partly_unseen:
        assert truth.name.startswith("letter")
        assert seen.name == truth.name, (truth.name, seen.name)
        assert math.degrees(score.yaw_err_rad) <= 5.0, (truth.name, score)
    # the size target (5 mm): the E meets it; the V, one arm mostly unseen, is 5.05 mm off (not met)
    e = next(score for truth, _, score in partly_unseen if truth.name == "letter E")
    assert e.size_err_m <= 0.005


@pytest.fixture(scope="module")
def covered_round():
    """Catalogue development scenes 7 and 31 (seed 1): a bowl under a box, a plate under a
    ring, their outlines seen only around what is on top."""
    from lgmcts.perception.catalogue import catalogue_scene

    out = []
    for i, obj in ((7, 0), (31, 3)):
        scene = catalogue_scene(i, seed=1)
        res = perceive_frame(add_realistic_noise(render_frame(scene), seed=1000 + i))
        pairs = {o.true_id: (res.scene.obj(o.perceived_id), o) for o in score_scene(scene, res.scene).objects}
        out.append((scene, scene.obj(obj), *pairs[obj]))
    return out


def test_partly_covered_bowls_and_plates_are_cylinders(covered_round):
    for scene, truth, seen, score in covered_round:
        assert truth.name in ("bowl", "plate") and scene.above(truth.id)  # something rests on it
        assert seen.shape.type == "cylinder", (truth.name, seen.name, seen.shape.type)
        assert score.size_err_m <= 0.005, (truth.name, score.size_err_m)


def test_a_star_that_fits_like_a_flower_is_reported_as_either():
    # catalogue development scene 22 (seed 1): a star 0.73 m out whose thin tips are lost; star and
    # flower fit within noise, so perception names the likelier and warns that it could be the other
    from lgmcts.perception.catalogue import catalogue_scene

    scene = catalogue_scene(22, seed=1)
    res = perceive_frame(add_realistic_noise(render_frame(scene), seed=1022))
    pairs = {o.true_id: o.perceived_id for o in score_scene(scene, res.scene).objects}
    star = pairs[3]
    assert scene.obj(3).name == "star"
    named = {res.scene.obj(star).name}
    said = [w for w in res.warnings if w.startswith(f"object {star}:")]
    assert len(said) == 1 and {"star", "flower"} <= named | set(said[0].split(":")[1].split()), said
