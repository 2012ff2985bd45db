"""The contract every pattern answers: a parametric prior and a success check.

A pattern is a :class:`PatternSpec`: a small object with a name, key phrases (for the
Sentence-BERT prior database), a minimum object count, whether its members must be placed
in a fixed order, a success check over a finished arrangement, and the sequentially
conditioned prior of paper IV-B evaluated as a density on a :class:`~lgmcts.scene.grid.Grid`.

Sequential conditioning (paper IV-B), for a goal with ``n`` members of which ``k`` are
already placed (``PriorContext.placed``, in placement order):

* ``k == 0``: uniform over the workspace;
* ``k == 1``: uniform inside a distance band ``[d_min, d_max]`` around the first (per pattern);
* ``k >= 2``: ``gamma(t_k, kappa(p0, p1)) + N(0, sigma^2)``, yaw from the curve tangent.

Patterns whose members stack (towers) return a support id from :meth:`PatternSpec.support`
instead of a planar density.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lgmcts.goals.model import Goal
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D


@dataclass(frozen=True)
class CheckResult:
    """Verdict of a success check.

    Attributes:
        ok: the pattern holds.
        reason: empty when ok; otherwise what failed, with numbers and units.
        metrics: named measurements (m, rad), for reports.
    """

    ok: bool
    reason: str = ""
    metrics: dict = field(default_factory=dict)


@dataclass(frozen=True)
class PriorContext:
    """Everything the prior of one goal may condition on when placing its next member.

    Attributes:
        goal: the goal being worked on.
        obj_id: the member to place next.
        placed: ``(id, pose)`` of the goal's members already at their goal pose, in the order
            they were placed in this branch of the search (the first two define kappa).
        scene: the current scene (anchor poses, footprints and sizes of every object).
    """

    goal: Goal
    obj_id: int
    placed: tuple[tuple[int, Pose2D], ...]
    scene: Scene

    @property
    def n_total(self) -> int:
        return len(self.goal.objects)

    @property
    def k(self) -> int:
        """Number of members already placed."""
        return len(self.placed)


class PatternSpec:
    """Base class of patterns; subclasses override the methods below.

    Class attributes:
        name: registry key and the ``pattern`` field of goals.
        key_phrases: example phrases keying this prior in the Sentence-BERT database.
        min_objects: fewest members a goal of this pattern may have.
        ordered: members must be placed in the goal's list order (towers), or need an
            anchor placed first (spatial).
        anchored: goals of this pattern need ``relation`` and ``anchor`` (spatial); goals of
            other patterns must not give them.
        stacks: members above the first rest on another member (towers); :meth:`support`
            names it. Used by goal validation to find contradictions between goals.
        immovable: the goal's objects must not move at all (``keep``); they are no
            requirements of the planner, which never picks them up, and no other goal may move them.
    """

    name: str = ""
    key_phrases: tuple[str, ...] = ()
    min_objects: int = 1
    ordered: bool = False
    anchored: bool = False
    stacks: bool = False
    immovable: bool = False

    def check(self, goal: Goal, scene: Scene) -> CheckResult:
        """Judge the finished arrangement of ``goal`` in ``scene``."""
        raise NotImplementedError

    def ready(self, goal: Goal, obj_id: int, placed_ids: tuple[int, ...], scene: Scene) -> bool:
        """Whether ``obj_id`` may be placed now, given the members already placed.

        Unordered patterns: always True. Towers: when every member below it is placed.
        Spatial: always True here; the planner also waits for an anchor that other goals move.
        """
        return True

    def support(self, ctx: PriorContext) -> int | None:
        """Id of the object the next member must rest on (towers), or None for the table."""
        return None

    def density(self, ctx: PriorContext, grid: Grid) -> np.ndarray:
        """Unnormalised prior density of the next member's position, shape ``grid.shape``.

        Non-negative; zero where the pattern forbids the position. Does not include f_free.
        """
        raise NotImplementedError

    def yaw(self, ctx: PriorContext, x: float, y: float, rng: np.random.Generator) -> float:
        """Yaw (rad) for the next member placed at ``(x, y)``: the curve tangent, or random."""
        return float(rng.uniform(-np.pi, np.pi))

    def yaw_hint(self, ctx: PriorContext) -> float | None:
        """Yaw (rad) of the next member when it is known before its position, else None.

        For members placed on a fitted curve (``k >= 2``) and stacked members the yaw does
        not depend on the sampled position, so a caller can compute f_free at this yaw
        before sampling. None: the yaw depends on the position (call :meth:`yaw`) or is free.
        """
        return None

    def sample(self, ctx: PriorContext, rng: np.random.Generator) -> Pose2D:
        """Draw a pose for the next member directly from the prior (ignoring collisions)."""
        raise NotImplementedError

    def slot_poses(self, goal: Goal, placed: tuple[tuple[int, Pose2D], ...], scene: Scene,
                   obj_id: int) -> np.ndarray | None:
        """Nominal poses ``(x, y, yaw)`` (m, rad; shape ``(n - k, 3)``) that member ``obj_id`` would
        take at each place still open, once the ``k`` placed members (``(id, pose)`` in placement
        order) fix those places; None while they are not fixed (a broad prior, a stack). They may
        depend on the placed members' poses and on shapes only (the planner caches them by the
        placed members). The planner reads them to see which placements of other goals stand in the way
        (:meth:`lgmcts.planner.targets.PatternTargets.conflicts`)."""
        return None
