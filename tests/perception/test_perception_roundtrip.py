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


# The lower members of stacks (a 3-high bowl-box-plate tower of scene 3, mostly hidden; a stacked
# hexagon of scene 7) are fitted from their visible ring with what rests on them filled in
# (lgmcts.perception.stacks): every target holds on these scenes, with and without masks. (The
# strict xfail of the yaw without masks, a stacked hexagon of scene 7 read as a pentagon 10
# degrees off, went when the fit left out a lower top's readings beside a kitting part and gave
# regular outlines the yaw of their corners: test_perception_fit_yaw.)
BOTH = [pytest.param(False, id="no-masks"), pytest.param(True, id="masks")]
YAW = BOTH


@pytest.mark.parametrize("masks", BOTH)
def test_every_object_found_none_invented(scored, masks):
    scores = scored[masks]
    assert [s.missed for s in scores] == [()] * N_SCENES
    assert [s.invented for s in scores] == [()] * N_SCENES


def test_no_object_invented_without_masks(scored):
    assert [s.invented for s in scored[False]] == [()] * N_SCENES


@pytest.mark.parametrize("masks", YAW)
def test_centre_and_yaw_targets(scored, masks):
    m = summarise(scored[masks])
    assert m["centre_median_mm"] <= 3.0 and m["centre_p95_mm"] <= 8.0, m
    assert m["yaw_max_deg"] <= 5.0, m  # modulo the footprint's symmetry


@pytest.mark.parametrize("masks", BOTH)
def test_size_target(scored, masks):
    assert summarise(scored[masks])["size_max_mm"] <= 5.0


@pytest.mark.parametrize("masks", BOTH)
def test_shape_type_target(scored, masks):
    assert summarise(scored[masks])["shape_ok"] >= 0.98


@pytest.mark.parametrize("masks", BOTH)
def test_colour_target(scored, masks):
    assert summarise(scored[masks])["color_ok"] >= 0.99


@pytest.mark.parametrize("masks", BOTH)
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
