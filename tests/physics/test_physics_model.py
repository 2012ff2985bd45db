"""Scene to simulation: convex pieces, colours, symmetry, model contents, settling the start."""

import math

import numpy as np

import pytest
import shapely
from shapely.geometry import Polygon

from conftest import CROSS, KIT, KIT_H, L_SHAPE, make_obj, regular, star
from lgmcts.errors import ExecutionError
from lgmcts.physics import build_model, color_rgba, execute_plan, yaw_error, yaw_period
from lgmcts.physics.convex import convex_pieces, is_convex
from lgmcts.physics.settle import settle_start
from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import all_states, infer_supports
from lgmcts.planner.plan import Plan
from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, Workspace

POLYGONS = {"L": L_SHAPE, "cross": CROSS, "star": star(), "star7": star(0.03, 0.01, 7),
            "hexagon": regular(6, 0.02), "triangle": regular(3, 0.02),
            "U": ((-0.03, -0.02), (0.03, -0.02), (0.03, 0.02), (0.02, 0.02), (0.02, -0.01), (-0.02, -0.01),
                  (-0.02, 0.02), (-0.03, 0.02))}


@pytest.mark.parametrize("name", sorted(POLYGONS))
def test_convex_pieces_cover_the_polygon_exactly(name):
    poly = Polygon(POLYGONS[name])
    pieces = [Polygon(p) for p in convex_pieces(POLYGONS[name])]
    assert all(is_convex(p) and p.area > 0 for p in pieces)
    assert math.isclose(sum(p.area for p in pieces), poly.area, rel_tol=1e-9)
    assert shapely.union_all(pieces).symmetric_difference(poly).area < 1e-12
    if is_convex(poly):
        assert len(pieces) == 1
    else:
        assert 2 <= len(pieces) <= len(POLYGONS[name]) - 2


def test_colours_known_fallback_and_stable():
    assert color_rgba("red") == (0.85, 0.15, 0.15, 1.0)
    assert color_rgba("Light Blue") == color_rgba("blue")
    odd = color_rgba("chartreuse-ish")
    assert odd == color_rgba("chartreuse-ish") and all(0.0 <= c <= 1.0 for c in odd)


def test_yaw_symmetry_periods():
    assert yaw_period(Cylinder(0.02, 0.02)) == 0.0
    assert math.isclose(yaw_period(Box((0.04, 0.04, 0.02))), math.pi / 2)
    assert math.isclose(yaw_period(Box((0.05, 0.03, 0.02))), math.pi)
    assert math.isclose(yaw_period(Prism(star(), 0.02)), 2 * math.pi / 5)
    assert math.isclose(yaw_period(Prism(regular(6, 0.02), 0.02)), math.pi / 3)
    assert math.isclose(yaw_period(Prism(L_SHAPE, 0.02)), 2 * math.pi)
    assert yaw_error(Box((0.05, 0.03, 0.02)), 0.1, 0.1 + math.pi) < 1e-9
    assert math.isclose(yaw_error(Prism(L_SHAPE, 0.02), 0.1, 0.1 + math.pi), math.pi)


def test_model_has_every_object_with_mass_and_its_colour():
    objs = tuple(make_obj(i, name, shape, 0.35 + 0.08 * (i % 4), -0.3 + 0.2 * (i // 4))
                 for i, (name, shape) in enumerate(KIT))
    sm = build_model(Scene(Workspace(), objs))
    m = sm.model
    for o in objs:
        b = sm.body[o.id]
        assert m.body_mass[b] > 0.001
        geoms = [g for g in range(m.ngeom) if sm.geom_owner[g] == o.id]
        assert geoms and all(tuple(m.geom_rgba[g]) == pytest.approx(color_rgba(o.color)) for g in geoms)
    assert len([g for g in range(m.ngeom) if sm.geom_owner[g] == 3]) == len(convex_pieces(L_SHAPE))


@pytest.mark.parametrize("name, shape", KIT)
def test_every_kit_shape_stands_still_and_stacks(name, shape):
    s = Scene(Workspace(), (make_obj(0, "base", Box((0.06, 0.06, KIT_H)), 0.5, 0.0),
                            make_obj(1, name, shape, 0.5, 0.0, 0.4, on=0), make_obj(2, name, shape, 0.4, 0.2, 1.0)))
    sim = Simulation(build_model(s))
    result = settle_start(sim, s)
    assert result.converged
    states = all_states(sim)
    assert infer_supports(sim, states).on == {0: None, 1: 0, 2: None}
    for o in s.objects:
        assert states[o.id].pose.distance_to(o.pose) < 1e-3 and states[o.id].tilt_rad < 0.01


def test_leaning_tower_cannot_stand():
    slab = Box((0.1, 0.1, 0.02))
    s = Scene(Workspace(), (make_obj(0, "slab", slab, 0.5, 0.0), make_obj(1, "slab", slab, 0.545, 0.0, on=0),
                            make_obj(2, "slab", slab, 0.59, 0.0, on=1)))
    with pytest.raises(ExecutionError, match="cannot stand as described"):
        execute_plan(s, Plan("solved", ()), mode="fast")


def test_l_shape_balanced_on_its_empty_corner_cannot_stand():
    # The L's frame origin is over a small post but its mass is off to one side.
    big_l = Prism(((-0.03, -0.03), (0.05, -0.03), (0.05, -0.02), (-0.02, -0.02), (-0.02, 0.05), (-0.03, 0.05)), 0.01)
    s = Scene(Workspace(), (make_obj(0, "post", Cylinder(0.008, 0.04), 0.5, 0.0),
                            make_obj(1, "letter L", big_l, 0.5, 0.0, on=0)))
    with pytest.raises(ExecutionError, match="cannot stand as described") as exc:
        execute_plan(s, Plan("solved", ()), mode="fast")
    assert "(id 1)" in str(exc.value) and exc.value.remedy


def test_stacked_object_inside_a_taller_neighbour_cannot_stand():
    s = Scene(Workspace(), (make_obj(0, "plate", Box((0.06, 0.06, 0.01)), 0.5, 0.0),
                            make_obj(1, "tall", Box((0.04, 0.04, 0.08)), 0.55, 0.0),
                            make_obj(2, "square", Box((0.04, 0.04, KIT_H)), 0.52, 0.0, on=0)))
    with pytest.raises(ExecutionError, match="overlap by"):
        execute_plan(s, Plan("solved", ()), mode="gripper")


def test_bad_plan_inputs_are_typed_errors():
    from lgmcts.errors import PlanFileError
    from lgmcts.planner.plan import Action

    s = Scene(Workspace(), (make_obj(0, "square", Box((0.04, 0.04, KIT_H)), 0.5, 0.0),))
    with pytest.raises(PlanFileError, match="not in the scene"):
        execute_plan(s, Plan("solved", (Action(7, Pose2D(0.5, 0), Pose2D(0.4, 0), None, "goal"),)), mode="fast")
    with pytest.raises(PlanFileError, match="on itself"):
        execute_plan(s, Plan("solved", (Action(0, Pose2D(0.5, 0), Pose2D(0.4, 0), 0, "goal"),)), mode="fast")
    with pytest.raises(ExecutionError, match="unknown execution mode"):
        execute_plan(s, Plan("solved", ()), mode="teleport")


def test_a_ring_is_drawn_with_a_hole_and_collides_as_its_full_cylinder():
    from lgmcts.physics.grasp import object_above
    from lgmcts.physics.model import RING_HOLE_RADIUS_M, SOLID_GEOM_GROUP

    ring, disc = Cylinder(0.02, KIT_H), Cylinder(0.02, KIT_H)
    s = Scene(Workspace(), (make_obj(0, "ring", ring, 0.4, 0.0), make_obj(1, "disc", disc, 0.55, 0.0),
                            make_obj(2, "square", Box((0.03, 0.03, KIT_H)), 0.4, 0.0, on=0),
                            make_obj(3, "ring", ring, 0.55, 0.0, on=1)))
    sm = build_model(s)
    m = sm.model
    drawn = [g for g in range(m.ngeom) if sm.geom_owner[g] == 0 and m.geom_group[g] != SOLID_GEOM_GROUP]
    solid = [g for g in range(m.ngeom) if sm.geom_owner[g] == 0 and m.geom_group[g] == SOLID_GEOM_GROUP]
    assert len(solid) == 1 and m.geom_contype[solid[0]] == 1  # the full cylinder collides
    assert len(drawn) > 8 and all(m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0 for g in drawn)
    # drawn sectors leave the middle free: no vertex of theirs lies inside the hole
    for g in drawn:
        mesh = m.geom_dataid[g]
        v = m.mesh_vert[m.mesh_vertadr[mesh]:m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]]
        assert (np.hypot(v[:, 0], v[:, 1]) >= RING_HOLE_RADIUS_M - 1e-6).all()
    assert m.body_mass[sm.body[0]] == pytest.approx(m.body_mass[sm.body[1]])  # the drawn parts weigh nothing
    sim = Simulation(sm)
    result = settle_start(sim, s)
    assert result.converged
    states = all_states(sim)
    assert infer_supports(sim, states).on == {0: None, 1: None, 2: 0, 3: 1}
    assert states[3].pose.distance_to(s.obj(3).pose) < 1e-3
    # a ray up through the disc's middle meets the ring on top, hole or not (the way in from above)
    assert object_above(sim, 1, 0.55, 0.0, KIT_H / 2) == 3
