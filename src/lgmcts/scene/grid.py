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
