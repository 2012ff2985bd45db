"""Finding objects and their supports without masks (realistic noise), on development scenes of
the catalogue (seeds 3 and 100-115: benchmarks/perceive_accuracy.py) that lost or invented an
object, or got a support wrong, before each rule: the 6 mm top of a far tower; a far ring seen in
sparse rows; a knife cut in two by noisy colour edges; a bowl's rim seen in two shades; the
crescent a support shows in front of what rests on it; an object whose walls end at the top of a
lower one; a middle member fitted off centre; a small middle step of a tower; the shaded wall of
a ring on a tower; the pieces of a far knife either side of a can, in two lights."""

import pytest

from lgmcts.perception.catalogue import catalogue_scene, score_scene
from lgmcts.perception.noise import add_realistic_noise
from lgmcts.perception.perceive import perceive_frame
from lgmcts.perception.render import render_frame

CASES = ((105, 23), (104, 35), (110, 26), (107, 39), (112, 3), (102, 7), (3, 15), (105, 15), (105, 31), (104, 31),
         (100, 35), (115, 18))


@pytest.fixture(scope="module")
def seen():
    """(truth, result, score) of each case, perceived as benchmarks/perceive_accuracy.py does."""
    out = {}
    for seed, index in CASES:
        truth = catalogue_scene(index, seed=seed)
        res = perceive_frame(add_realistic_noise(render_frame(truth), seed=1000 * seed + index))
        out[(seed, index)] = (truth, res, score_scene(truth, res.scene))
    return out


def _pair(sc, true_id):
    """The matched ObjectScore of ``true_id`` (it must be found)."""
    return next(o for o in sc.objects if o.true_id == true_id)


def _on(truth, res, sc, true_id):
    """The perceived support of ``true_id``'s match, as a true id (None: the table)."""
    to_true = {o.perceived_id: o.true_id for o in sc.objects}
    on = res.scene.obj(_pair(sc, true_id).perceived_id).on
    return None if on is None else to_true.get(on, "invented")


def test_the_6_mm_top_of_a_far_tower_is_found_and_so_is_the_part_under_it(seen):
    truth, res, sc = seen[(105, 23)]  # a 37 mm hexagon, a 21 mm pentagon, a 6 mm square (9 top-view cells)
    assert (sc.missed, sc.invented) == ((), ())
    assert _on(truth, res, sc, 2) == 1 and _on(truth, res, sc, 1) == 0


def test_a_far_ring_seen_in_sparse_rows_is_found(seen):
    truth, res, sc = seen[(104, 35)]  # a 21 mm ring on top of a tower, 99 readings in rows 2 mm apart
    assert (sc.missed, sc.invented) == ((), ())
    assert _on(truth, res, sc, 5) == 4 and _pair(sc, 5).centre_err_m < 0.003


def test_a_knife_cut_in_two_by_noisy_colour_edges_is_one_knife(seen):
    truth, res, sc = seen[(110, 26)]  # a far 218 mm knife: two plateaus of one height, fits overlapping
    assert (sc.missed, sc.invented) == ((), ())
    assert _pair(sc, 14).size_err_m < 0.005
    assert not any("overlap by" in w for w in res.warnings)


def test_a_bowl_rim_seen_in_two_shades_is_one_bowl(seen):
    truth, res, sc = seen[(107, 39)]  # three bowls stacked: the lowest one's rim is orange and, in shade, brown
    assert (sc.missed, sc.invented) == ((), ())
    assert _on(truth, res, sc, 1) == 0 and _on(truth, res, sc, 2) == 1


def test_the_crescent_a_support_shows_in_front_of_what_rests_on_it_is_that_support(seen):
    truth, res, sc = seen[(112, 3)]  # a 29 mm disc on a 37 mm one: a 4 mm crescent in front
    assert (sc.missed, sc.invented) == ((), ())
    assert _on(truth, res, sc, 7) == 6 and _pair(sc, 6).centre_err_m < 0.004
    assert all(o.support_ok for o in sc.objects)
    truth, res, sc = seen[(102, 7)]  # a 114 mm plate on a 123 mm bowl: its rim and walls, in two pieces
    assert (sc.missed, sc.invented) == ((), ())
    assert _on(truth, res, sc, 1) == 0 and abs(res.scene.obj(_pair(sc, 1).perceived_id).height - 0.016) < 0.004


def test_an_object_whose_walls_end_at_a_lower_top_it_overlaps_rests_on_it(seen):
    truth, res, sc = seen[(3, 15)]  # a ring on a disc seen only as a crescent: fitted alone, 12 mm off
    assert _on(truth, res, sc, 1) == 0 and _pair(sc, 0).centre_err_m < 0.004
    assert res.hidden_under == ()  # nothing is hidden under the ring: the disc is seen
    assert all(o.support_ok for o in sc.objects)


def test_a_middle_member_fitted_off_centre_still_holds_what_rests_on_it(seen):
    truth, res, sc = seen[(105, 15)]  # a disc on a disc on a square: the middle one seen around the top one
    assert _on(truth, res, sc, 5) == 4 and _on(truth, res, sc, 4) == 3
    assert all(o.support_ok for o in sc.objects)


def test_a_small_middle_step_of_a_tower_is_found(seen):
    truth, res, sc = seen[(105, 31)]  # a 23 mm hexagon between a 36 mm one and a 12 mm ring: 21 cells
    assert (sc.missed, sc.invented) == ((), ())
    assert _on(truth, res, sc, 2) == 1 and _on(truth, res, sc, 1) == 0


def test_the_shaded_wall_of_a_ring_on_a_tower_is_no_object(seen):
    truth, res, sc = seen[(104, 31)]  # a 26 mm ring on a 39 mm hexagon: its brown-shaded wall, 29 mm high
    assert (sc.missed, sc.invented) == ((), ())
    assert any("side wall" in w for w in res.warnings)
    truth, res, sc = seen[(100, 35)]  # a plate's rim and walls around the plate on it spread as much: it stays
    assert (sc.missed, sc.invented) == ((), ())
    assert _on(truth, res, sc, 2) == 1 and _on(truth, res, sc, 1) == 0


def test_the_pieces_of_a_knife_either_side_of_a_can_are_one_object(seen):
    truth, res, sc = seen[(115, 18)]  # a far 204 mm knife behind two cans: pieces 9.5 apart in CIELAB
    blue = [o for o in res.scene.objects if o.color == "blue" and o.height < 0.02 and o.pose.x > 0.55
            and o.pose.y < -0.2]
    assert len(blue) == 1 and blue[0].name in ("knife", "fork", "spoon")
    assert max(blue[0].shape.size[:2]) > 0.12  # both pieces and the gap between them: no 19 mm 'heart' beside a stub
