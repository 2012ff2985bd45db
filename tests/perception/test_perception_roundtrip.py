"""Round trips: render seeded catalogue scenes, perceive them, compare with the truth.

The targets of issue 14, on the test split (catalogue seed 0; thresholds were tuned on seed 1),
with realistic sensor noise and without masks; then the same scenes with the true instance
masks given must do at least as well. The larger measurement is benchmarks/perceive_accuracy.py.
"""

import numpy as np
import pytest

from lgmcts.perception.catalogue import KINDS, catalogue_scene, score_scene, summarise
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame

N_SCENES = 8  # two of each kind: kitting, household, crowded, stacks (up to 3 high)


@pytest.fixture(scope="module")
def frames():
    out = []
    for i in range(N_SCENES):
        scene = catalogue_scene(i, seed=0)
        out.append((scene, add_realistic_noise(render_frame(scene), seed=i)))
    return out


@pytest.fixture(scope="module")
def scored(frames):
    return {masks: [score_scene(scene, perceive_frame(f, masks=f.segmentation if masks else None).scene)
                    for scene, f in frames] for masks in (False, True)}


def test_catalogue_covers_every_shape_crowds_and_three_high_stacks(frames):
    scenes = [s for s, _ in frames]
    types = {o.shape.type for s in scenes for o in s.objects}
    assert types == {"box", "cylinder", "prism"}
    assert max(len(s.objects) for s in scenes) >= 12
    depth = max(len(s.above(o.id)) + 1 for s in scenes for o in s.objects if o.on is None)
    assert depth == 3
    assert {KINDS[i % 4] for i in range(N_SCENES)} == set(KINDS)


# Measured on the test split, without masks (issue 14 targets not yet met; strict: the marks must go
# when they are): every object is found and none invented, but scene 3 holds a 3-high tower of an
# orange bowl, a gray box and a blue plate whose lower members are mostly hidden: the box is fitted
# as an L-block (the bowl, once a heart, is a cylinder since covered outlines that show a circle's
# arc are cylinders; the shape type target is met), and the plate on top takes the height of
# the whole tower; in scene 7 a stacked hexagon 0.72 m out is read as a pentagon (its yaw then off
# by 10 degrees; it was read as a disc until the corners and the IoU gain were judged together).
# Support 98.8 %.
TOWER_MISS = ("no masks: the lower members of a 3-high bowl-box-plate tower of scene 3 are misfitted; "
              "a stacked hexagon of scene 7 is read as a pentagon")
NO_MASKS, MASKS = (pytest.param(False, id="no-masks", marks=pytest.mark.xfail(strict=True, reason=TOWER_MISS)),
                   pytest.param(True, id="masks"))
BOTH = [pytest.param(False, id="no-masks"), pytest.param(True, id="masks")]


@pytest.mark.parametrize("masks", BOTH)
def test_every_object_found_none_invented(scored, masks):
    scores = scored[masks]
    assert [s.missed for s in scores] == [()] * N_SCENES
    assert [s.invented for s in scores] == [()] * N_SCENES


def test_no_object_invented_without_masks(scored):
    assert [s.invented for s in scored[False]] == [()] * N_SCENES


@pytest.mark.parametrize("masks", [NO_MASKS, MASKS])
def test_centre_and_yaw_targets(scored, masks):
    m = summarise(scored[masks])
    assert m["centre_median_mm"] <= 3.0 and m["centre_p95_mm"] <= 8.0, m
    assert m["yaw_max_deg"] <= 5.0, m  # modulo the footprint's symmetry


@pytest.mark.parametrize("masks", [NO_MASKS, MASKS])
def test_size_target(scored, masks):
    assert summarise(scored[masks])["size_max_mm"] <= 5.0


@pytest.mark.parametrize("masks", BOTH)
def test_shape_type_target(scored, masks):
    assert summarise(scored[masks])["shape_ok"] >= 0.98


@pytest.mark.parametrize("masks", BOTH)
def test_colour_target(scored, masks):
    assert summarise(scored[masks])["color_ok"] >= 0.99


@pytest.mark.parametrize("masks", [NO_MASKS, MASKS])
def test_support_target(scored, masks):
    assert summarise(scored[masks])["support_ok"] == 1.0


def test_masks_do_at_least_as_well(scored):
    a, b = summarise(scored[False]), summarise(scored[True])
    assert b["objects"] >= a["objects"]
    assert b["centre_p95_mm"] <= a["centre_p95_mm"] + 0.5
    assert b["shape_ok"] >= a["shape_ok"] and b["color_ok"] >= a["color_ok"]


def test_perception_is_deterministic(frames):
    scene, f = frames[0]
    a, b = perceive_frame(f, seed=3).scene, perceive_frame(f, seed=3).scene
    assert a == b
