"""cell_cdf / draw_cells draw exactly the cells a dense cumsum + searchsorted would."""

from __future__ import annotations

import numpy as np
import pytest

from lgmcts.scene.grid import cell_cdf, draw_cells


def _dense(weights, values):
    cdf = np.cumsum(np.asarray(weights, dtype=np.float64).ravel())
    return np.minimum(np.searchsorted(cdf, values, side="right"), cdf.size - 1)


@pytest.mark.parametrize("density", [0.002, 0.05, 0.5, 1.0])
def test_sparse_draws_equal_dense_draws(density):
    rng = np.random.default_rng(7)
    for _ in range(50):
        w = rng.random((16, 8)) * (rng.random((16, 8)) < density)
        w[rng.random((16, 8)) < 0.1] *= 1e-13  # tiny weights: partial sums must still agree bit for bit
        if not w.any():
            continue
        cells, cdf = cell_cdf(w)
        dense = np.cumsum(w.ravel())
        assert np.array_equal(cdf, dense if cells is None else dense[cells])
        assert (cells is None) == (np.count_nonzero(w) > 0.25 * w.size)
        total = np.cumsum(w.ravel())[-1]
        values = np.r_[rng.random(200) * total, 0.0, np.nextafter(total, 0.0), total, cdf]
        assert np.array_equal(draw_cells(cells, cdf, values, w.size), _dense(w, values))


def test_only_positive_cells_are_drawn_below_the_total():
    w = np.zeros((4, 4))
    w[1, 2], w[3, 0] = 0.25, 0.75
    cells, cdf = cell_cdf(w)
    drawn = draw_cells(cells, cdf, np.linspace(0.0, 0.999, 50), w.size)
    assert set(drawn.tolist()) == {6, 12}
