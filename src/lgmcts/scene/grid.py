"""A regular grid over the workspace, shared by f_free and the pattern priors.

Arrays on the grid have shape ``(ny, nx)``: row ``i`` is y, column ``j`` is x, and cell
``(i, j)`` is centred at ``(xs[j], ys[i])``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from lgmcts.scene.model import Workspace

DEFAULT_CELL_M = 0.005  # 5 mm cells


@dataclass(frozen=True)
class Grid:
    """Cells of side ``cell`` (m) covering ``workspace``.

    >>> g = Grid(Workspace((0.3, 0.7), (-0.4, 0.4)))
    >>> g.shape
    (160, 80)
    """

    workspace: Workspace
    cell: float = DEFAULT_CELL_M

    @cached_property
    def nx(self) -> int:
        return max(1, int(round(self.workspace.width_x / self.cell)))

    @cached_property
    def ny(self) -> int:
        return max(1, int(round(self.workspace.width_y / self.cell)))

    @property
    def shape(self) -> tuple[int, int]:
        return (self.ny, self.nx)

    @cached_property
    def dx(self) -> float:
        return self.workspace.width_x / self.nx

    @cached_property
    def dy(self) -> float:
        return self.workspace.width_y / self.ny

    @cached_property
    def xs(self) -> np.ndarray:
        """Cell-centre x coordinates, shape (nx,)."""
        return self.workspace.x[0] + (np.arange(self.nx) + 0.5) * self.dx

    @cached_property
    def ys(self) -> np.ndarray:
        """Cell-centre y coordinates, shape (ny,)."""
        return self.workspace.y[0] + (np.arange(self.ny) + 0.5) * self.dy

    @cached_property
    def mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """``(X, Y)`` cell-centre coordinates, each of shape (ny, nx)."""
        return np.meshgrid(self.xs, self.ys)

    def index_of(self, x: float, y: float) -> tuple[int, int]:
        """``(i, j)`` of the cell containing ``(x, y)``, clipped to the grid."""
        j = int(math.floor((x - self.workspace.x[0]) / self.dx))
        i = int(math.floor((y - self.workspace.y[0]) / self.dy))
        return min(max(i, 0), self.ny - 1), min(max(j, 0), self.nx - 1)

    def sample_in_cell(self, i: int, j: int, rng: np.random.Generator) -> tuple[float, float]:
        """A uniformly random point inside cell ``(i, j)``."""
        x = self.workspace.x[0] + (j + rng.random()) * self.dx
        y = self.workspace.y[0] + (i + rng.random()) * self.dy
        return float(x), float(y)


SPARSE_CDF_MAX_FRACTION = 0.25  # weights with more non-zero cells than this share keep a dense cdf


def cell_cdf(weights: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
    """Cumulative weights of a grid array, sparse when few cells carry weight: ``(cells, cdf)``.

    ``cells`` are the flat indices of the non-zero entries of ``weights`` (any shape, values
    >= 0) and ``cdf[k] == numpy.cumsum(weights.ravel())[cells[k]]`` bit for bit (adding the
    zeros in between changes no partial sum), so drawing from a concentrated prior costs its
    support, not the grid. When more than ``SPARSE_CDF_MAX_FRACTION`` of the cells are
    non-zero, ``cells`` is None and ``cdf`` the dense ``numpy.cumsum``. Use with :func:`draw_cells`.

    >>> cells, cdf = cell_cdf(np.array([[0.0, 0.0, 2.0, 0.0], [0.0, 0.0, 1.0, 0.0]]))
    >>> cells.tolist(), cdf.tolist()
    ([2, 6], [2.0, 3.0])
    >>> cell_cdf(np.array([1.0, 0.0, 1.0]))[1].tolist()
    [1.0, 1.0, 2.0]
    """
    flat = np.asarray(weights, dtype=np.float64).ravel()
    if np.count_nonzero(flat) > SPARSE_CDF_MAX_FRACTION * flat.size:
        return None, np.cumsum(flat)
    cells = np.flatnonzero(flat)
    return cells, np.cumsum(flat[cells])


def draw_cells(cells: np.ndarray | None, cdf: np.ndarray, values, size: int) -> np.ndarray:
    """Flat cell indices for ``values`` in ``[0, cdf[-1])``: what
    ``min(numpy.searchsorted(numpy.cumsum(w.ravel()), values, side="right"), size - 1)`` gives for the
    weights ``w`` (of ``size`` cells) that :func:`cell_cdf` summarised.

    >>> draw_cells(np.array([1, 3]), np.array([2.0, 3.0]), [0.0, 1.99, 2.0, 2.5], 4).tolist()
    [1, 1, 3, 3]
    """
    k = np.searchsorted(cdf, values, side="right")
    if cells is None:
        return np.minimum(k, size - 1)
    return np.where(k < len(cells), cells[np.minimum(k, len(cells) - 1)], size - 1)
