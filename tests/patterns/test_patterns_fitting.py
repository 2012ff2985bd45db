import math

import numpy as np
import pytest

from lgmcts.patterns.fitting import fit_circle, fit_line, max_angular_gap


def test_line_fit_is_total_least_squares_for_any_orientation():
    for angle in np.linspace(0, math.pi, 7):
        d = np.array([math.cos(angle), math.sin(angle)])
        pts = np.outer(np.arange(5) * 0.1, d) + [0.5, 0.1]
        fit = fit_line(pts)
        assert abs(abs(fit.direction @ d) - 1) < 1e-12
        assert fit.residuals.max() < 1e-12


def test_line_fit_minimises_squared_perpendicular_distances():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(9, 2)) * [0.1, 0.02] + [0.5, 0.0]
    fit = fit_line(pts)
    normal = np.array([-fit.direction[1], fit.direction[0]])
    assert fit.residuals == pytest.approx(np.abs((pts - fit.point) @ normal))
    best = fit.residuals @ fit.residuals
    for angle in np.linspace(0, math.pi, 361):  # brute force over directions through the centroid
        n = np.array([-math.sin(angle), math.cos(angle)])
        r = (pts - pts.mean(axis=0)) @ n
        assert r @ r >= best - 1e-12


def test_line_fit_degenerate_inputs():
    assert fit_line([[0.3, 0.2]]).residuals.tolist() == [0.0]
    assert fit_line([[0.3, 0.2], [0.3, 0.2]]).residuals.max() == 0.0


def test_circle_fit_recovers_centre_and_radius():
    ang = np.linspace(0, 2 * math.pi, 6, endpoint=False) + 0.3
    pts = np.c_[0.5 + 0.1 * np.cos(ang), -0.1 + 0.1 * np.sin(ang)]
    fit = fit_circle(pts)
    assert fit.centre == pytest.approx([0.5, -0.1], abs=1e-12)
    assert fit.radius == pytest.approx(0.1, abs=1e-12)
    assert fit.residuals.max() < 1e-12


@pytest.mark.parametrize("pts", [
    [[0, 0], [0.1, 0], [0.2, 0]],
    [[0, 0], [0.1, 0.1], [0.3, 0.3], [0.5, 0.5]],
    [[0.2, 0.2]] * 4,
    [[0, 0], [0.1, 0]],
])
def test_circle_fit_fails_cleanly_on_collinear_or_too_few(pts):
    assert fit_circle(pts) is None


def test_max_angular_gap():
    assert max_angular_gap([0.0]) == pytest.approx(2 * math.pi)
    assert max_angular_gap(np.linspace(0, 2 * math.pi, 4, endpoint=False)) == pytest.approx(math.pi / 2)
    assert max_angular_gap([-0.1, 0.1, math.pi]) == pytest.approx(math.pi - 0.1)
