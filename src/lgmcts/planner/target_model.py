"""The target model contract: what the rearrangement domain asks of "where objects must go".

:class:`lgmcts.planner.domain.RearrangementProblem` runs Algorithm 1 for any *target model*,
the way :func:`lgmcts.search.run_search` runs for any :class:`~lgmcts.search.SearchProblem`.
Two models ship: :class:`lgmcts.planner.targets.PatternTargets` (pattern goals, LGMCTS) and
:class:`lgmcts.planner.pmcts.PoseTargets` (given goal poses, the PMCTS baseline). A new
kind of goal plugs in as a new model passed to :func:`lgmcts.planner.planner.run_model`.

A model works on :class:`~lgmcts.planner.state.PlanState` values and answers, per state,
which members can be placed next (``groups``), where one may go (``target``, a
:class:`Target`), the next state after a move (``apply``, with the requirement bookkeeping),
and whether a move's completed goals hold (``accepts``). See :class:`TargetModel` for the
required members and the optional hooks the domain uses when a model offers them.

>>> from lgmcts.goals import Goal, GoalSet
>>> from lgmcts.planner.targets import PatternTargets
>>> from lgmcts.scene import Workspace
>>> from lgmcts.scene.grid import Grid
>>> isinstance(PatternTargets(GoalSet((Goal("line", (0, 1, 2)),)), Grid(Workspace())), TargetModel)
True
"""

from __future__ import annotations

from functools import cached_property
from typing import Callable, Iterator, Protocol, runtime_checkable

import numpy as np
from shapely.geometry import Point, Polygon

from lgmcts.planner.state import PlanState
from lgmcts.scene.grid import Grid, cell_cdf, draw_cells
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D

DENSITY_FLOOR = 1e-12  # product density values below this count as zero
SUPPORT_TOL_M = 1e-6  # m: a stacked centre may be this far outside its support's footprint
KEEP_OUT_MAX_FRACTION = 0.5  # a prior region larger than this share of the table is not kept free


class GridPrior:
    """A product density on the grid, summarised lazily for drawing, emptiness and keep-out regions.

    Attributes:
        density: ``(ny, nx)`` non-negative weights, values at or below ``DENSITY_FLOOR`` set to 0
            (read-only; shared by every target that asks for the same product).
        cells, cdf: the :func:`lgmcts.scene.grid.cell_cdf` summary (sparse for a narrow prior),
            computed when first drawn from.
        total: the sum of ``density`` (``cdf[-1]``, bit for bit a dense cumsum's last entry).
        empty: no cell carries weight (``total > 0`` is its negation, without the cumsum).
    """

    def __init__(self, density: np.ndarray):
        self._raw = density
        self._positive = density > DENSITY_FLOOR  # the same cells after the floor as before

    @cached_property
    def density(self) -> np.ndarray:
        """The floored density (formed when first asked for: regions and emptiness need only the mask)."""
        density = np.where(self._positive, self._raw, 0.0)
        density.setflags(write=False)
        self._raw = None
        return density

    @cached_property
    def _summary(self) -> tuple[np.ndarray | None, np.ndarray, float]:
        cells, cdf = cell_cdf(self.density)
        return cells, cdf, float(cdf[-1]) if len(cdf) else 0.0

    @property
    def cells(self) -> np.ndarray | None:
        return self._summary[0]

    @property
    def cdf(self) -> np.ndarray:
        return self._summary[1]

    @property
    def total(self) -> float:
        return self._summary[2]

    @cached_property
    def _count(self) -> int:
        return int(np.count_nonzero(self._positive))

    @cached_property
    def empty(self) -> bool:
        return self._count == 0  # weights are 0 or above DENSITY_FLOOR: their sum is 0 only if all are 0

    @cached_property
    def region(self) -> np.ndarray | None:
        """See :meth:`Target.region` (computed once per product, read-only)."""
        if not self._count / self._positive.size <= KEEP_OUT_MAX_FRACTION:  # the share mask.mean() gives
            return None
        mask = self._positive
        mask.setflags(write=False)
        return mask


@runtime_checkable
class TargetModel(Protocol):
    """What a target model provides to the rearrangement domain.

    Attributes:
        n_requirements: members to place in all; a state with ``n_placed == n_requirements`` is
            solved (the search reward is ``n_placed / n_requirements``).
        fixed_ids: ids the planner must never pick up (neither as a member nor to clear the way).

    Methods (``state`` is a :class:`PlanState`; all deterministic, randomness only in
    :meth:`Target.draw`):

    ``root(scene)``
        The start state (members already where they must be may count as placed).
    ``groups(state)``
        The requirement groups that can be worked on now, each a tuple of the member ids
        that may be placed next (``width`` of a node is K per group); may cache in ``state.memo``.
    ``target(state, obj)``
        A :class:`Target` for member ``obj`` (a support, a fixed pose or a prior), or None
        when it has nowhere to go from this state (the node becomes a dead end).
    ``apply(state, obj, pose, on, purpose)``
        The next state after ``obj`` goes to ``pose`` (on ``on``, or the table); ``purpose``
        is ``goal``, ``relocate`` or ``unstack``. A moved object leaves the groups it was
        placed in (and so does every member placed after it, whose prior was conditioned on
        it); a goal move then places it in its groups.
    ``accepts(old, new)``
        Whether the goals the move from ``old`` to ``new`` completed pass their checks.
    ``keep_out(state, moving)``
        Footprints (shapely polygons, world frame) a relocated object must stay clear of.

    Optional hooks (used when present; pattern goals offer them): ``n_waiting(state)``
    (goals waiting for an anchor being placed: K more children each), ``todo(state)``
    (members still to place, for keeping parked objects off their priors),
    ``dependents(state, anchor)`` and ``room_mask(scene, anchor)`` (an anchor is placed
    only where its dependents keep room), ``roomless_anchors(state, obj)`` (anchors to move
    to make room for ``obj``), ``goals_of`` (``{member id: goal indices}``).
    """

    n_requirements: int
    fixed_ids: frozenset[int]

    def root(self, scene: Scene) -> PlanState: ...

    def groups(self, state: PlanState) -> list[tuple[int, ...]]: ...

    def target(self, state: PlanState, obj: int) -> "Target | None": ...

    def apply(self, state: PlanState, obj: int, pose: Pose2D, on: int | None, purpose: str) -> PlanState: ...

    def accepts(self, old: PlanState, new: PlanState) -> bool: ...

    def keep_out(self, state: PlanState, moving: int) -> tuple[Polygon, ...]: ...


class Target:
    """Where one object may go next.

    Exactly one of ``support`` (stack on that object, at ``fixed``), ``fixed`` (this pose) or
    a prior (sample a table position) decides the position. The prior's grid density is
    computed only when asked for (f_free sampling, relocation regions, emptiness tests):
    an object in a single goal draws candidates from the pattern's own sampler instead.
    ``density_fn()`` returns a :class:`GridPrior` (shared between targets of the same product,
    so its cdf and region are computed once) or a plain ``(ny, nx)`` density array.

    Attributes:
        obj: the object.
        support: id to rest on, or None for the table.
        fixed: the pose, when given.
        yaw_hint: yaw (rad) known before the position, or None.
    """

    def __init__(self, obj: int, *, support: int | None = None, fixed: Pose2D | None = None,
                 sampler: Callable[[np.random.Generator], Pose2D] | None = None,
                 density_fn: Callable[[], GridPrior | np.ndarray] | None = None, yaw_hint: float | None = None,
                 yaw_ctx: tuple | None = None):
        self.obj, self.support, self.fixed = obj, support, fixed
        self.sampler, self._density_fn = sampler, density_fn
        self.yaw_hint, self.yaw_ctx = yaw_hint, yaw_ctx

    @property
    def has_prior(self) -> bool:
        return self._density_fn is not None

    @cached_property
    def _grid_prior(self) -> GridPrior | None:
        if self._density_fn is None:
            return None
        prior = self._density_fn()
        if isinstance(prior, GridPrior):
            return prior
        # a plain density array, or a (density, cdf, total) tuple as before GridPrior
        return GridPrior(np.asarray(prior[0] if isinstance(prior, tuple) else prior, dtype=float))

    @property
    def density(self) -> np.ndarray | None:
        """Unnormalised product density ``(ny, nx)`` of the goals' priors (None: no prior; read-only)."""
        prior = self._grid_prior
        return None if prior is None else prior.density

    @property
    def total(self) -> float:
        """Sum of the density (0: the prior is empty, the object has nowhere to go)."""
        prior = self._grid_prior
        return 0.0 if prior is None else prior.total

    @property
    def empty(self) -> bool:
        """No prior, or one that is zero everywhere (``not total > 0``, without the cumulative sum)."""
        prior = self._grid_prior
        return prior is None or prior.empty

    def draw(self, grid: Grid, rng: np.random.Generator, n: int) -> Iterator[Pose2D]:
        """Up to ``n`` candidate goal poses from the prior (ignoring collisions), lazily: a
        caller that stops at the first free one draws no more (fixed order of ``rng`` use)."""
        if self.sampler is not None:
            for _ in range(n):
                yield self.sampler(rng)
            return
        prior = self._grid_prior
        if prior is None or prior.empty:
            return
        flats = draw_cells(prior.cells, prior.cdf, rng.random(n) * prior.total, prior.density.size)
        jitter = rng.random((n, 2))
        x0, y0 = grid.workspace.x[0], grid.workspace.y[0]
        for flat, (u, v) in zip(flats, jitter):
            i, j = divmod(int(flat), grid.nx)
            x, y = float(x0 + (j + u) * grid.dx), float(y0 + (i + v) * grid.dy)
            yield Pose2D(x, y, self.yaw_at(x, y, rng))

    def yaw_at(self, x: float, y: float, rng: np.random.Generator) -> float:
        if self.yaw_hint is not None:
            return self.yaw_hint
        if self.yaw_ctx is not None:
            spec, ctx = self.yaw_ctx
            return float(spec.yaw(ctx, x, y, rng))
        return float(rng.uniform(-np.pi, np.pi))

    def region(self) -> np.ndarray | None:
        """Bool mask ``(ny, nx)`` of cells where the density is positive, the region a
        relocated obstacle should stay out of. None when there is no prior or it covers more
        than ``KEEP_OUT_MAX_FRACTION`` of the table (a uniform prior: nothing to keep out of)."""
        prior = self._grid_prior
        return None if prior is None else prior.region


def over_support(scene: Scene, support: int, x: float, y: float) -> bool:
    """True when the point ``(x, y)`` (m) lies over ``support``'s footprint (within 1 um)."""
    return bool(scene.obj(support).footprint.buffer(SUPPORT_TOL_M).contains(Point(x, y)))
