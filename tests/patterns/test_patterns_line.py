import math

import numpy as np
import pytest

from lgmcts.goals import Goal
from lgmcts.patterns import LINE_TOL_M, check_line, get_pattern

from pattern_scenes import rot, scene_at

GOAL = Goal("line", (0, 1, 2, 3, 4))
ROW = [(0.5, -0.2 + 0.1 * k) for k in range(5)]


@pytest.mark.parametrize("angle", [0.0, 0.3, math.pi / 4, 1.2, math.pi / 2])
def test_straight_lines_of_any_orientation_pass(angle):
    r = check_line(GOAL, scene_at(rot(ROW, angle)))
    assert r.ok, r.reason
    assert r.metrics["max_residual_m"] < 1e-9


def test_two_objects_always_form_a_line():
    assert check_line(Goal("line", (0, 1)), scene_at([(0.4, 0.3), (0.6, -0.3)])).ok


@pytest.mark.parametrize("angle", [0.0, 0.7])
def test_boundary_just_inside_and_outside_the_tolerance(angle):
    # One member off a 5-member line by e: the TLS line moves towards it by e/5 (centroid), so
    # its residual is 4e/5; put the offset where the fitted direction does not tilt (middle).
    for e, ok in ((1.25 * (LINE_TOL_M - 0.0005), True), (1.25 * (LINE_TOL_M + 0.0005), False)):
        pts = np.array(ROW)
        pts[2, 0] += e
        r = check_line(GOAL, scene_at(rot(pts, angle)))
        assert r.ok is ok, (e, r.reason, r.metrics)
        assert r.metrics["max_residual_m"] == pytest.approx(0.8 * e, abs=1e-9)


def test_failure_reason_names_object_distance_and_tolerance():
    pts = np.array(ROW)
    pts[2, 0] += 0.1
    r = check_line(GOAL, scene_at(pts))
    assert not r.ok
    assert "object 2 is 0.0800 m" in r.reason and "m from the fitted line" in r.reason and "tolerance 0.020 m" in r.reason


def test_zigzag_fails():
    pts = [(0.5 + (0.05 if k % 2 else 0.0), -0.2 + 0.1 * k) for k in range(5)]
    assert not check_line(GOAL, scene_at(pts)).ok


def test_spec_uses_check_line():
    spec = get_pattern("line")
    assert spec.min_objects == 2 and not spec.ordered
    assert spec.check(GOAL, scene_at(ROW)).ok
