"""The PMCTS baseline: goal poses are given, MCTS orders the moves and clears the way.

This module shows the plug-in point of the planner: :class:`PoseTargets` answers the
:class:`~lgmcts.planner.target_model.TargetModel` contract for a fixed goal pose per object
(one requirement group per object), and :func:`plan_to_poses` hands it to
:func:`lgmcts.planner.planner.run_model`, the same search that plans pattern goals.

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> blk = Box((0.04, 0.04, 0.04))
>>> s = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.4, 0.1 * i)) for i in range(2)))
>>> r = plan_to_poses(s, {0: Pose2D(0.6, 0.0), 1: Pose2D(0.6, 0.1)}, seed=0)
>>> r.status, sorted(a.object for a in r.plan.actions)
('solved', [0, 1])
"""

from __future__ import annotations

import time
from typing import Mapping

from shapely.geometry import Polygon

from lgmcts.errors import GoalError
from lgmcts.goals.model import GoalSet
from lgmcts.planner.config import PlannerConfig, PlanResult
from lgmcts.planner.planner import ProgressFn, run_model
from lgmcts.planner.state import PlanState
from lgmcts.planner.target_model import Target, over_support
from lgmcts.scene.geometry import footprint_at, footprint_inside, object_footprint_at, overlaps
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D


class PoseTargets:
    """Targets given as poses (the PMCTS baseline): MCTS only orders moves and clears the way.

    One requirement group per object; an object to be stacked (``on``) waits for its
    support when the support has a target of its own.
    """

    def __init__(self, scene: Scene, targets: Mapping[int, Pose2D], on: Mapping[int, int] | None, grid: Grid):
        self.fixed_ids: frozenset[int] = frozenset()  # objects the planner must never pick up
        self.order = tuple(o for o in scene.ids if o in targets)
        self.targets = {o: targets[o] for o in self.order}
        self.on = dict(on or {})
        self.index = {o: k for k, o in enumerate(self.order)}
        self.grid = grid
        self.n_requirements = len(self.order)

    def root(self, scene: Scene) -> PlanState:
        """The start state; objects already exactly at their target (and support) count as placed."""
        placed = []
        for o in self.order:
            obj = scene.obj(o)
            done = obj.pose == self.targets[o] and obj.on == self.on.get(o)
            placed.append(((o, obj.pose),) if done else ())
        return PlanState(scene, tuple(placed))

    def groups(self, state: PlanState) -> list[tuple[int, ...]]:
        cached = state.memo.get("groups")
        if cached is not None:
            return cached
        out = []
        for k, o in enumerate(self.order):
            if state.placed[k]:
                continue
            s = self.on.get(o)
            if s is not None and s in self.index and not state.placed[self.index[s]]:
                continue
            out.append((o,))
        state.memo["groups"] = out
        return out

    def target(self, state: PlanState, obj: int) -> Target | None:
        support, pose = self.on.get(obj), self.targets[obj]
        if support is not None and not over_support(state.scene, support, pose.x, pose.y):
            return None
        return Target(obj, support=support, fixed=pose)

    def apply(self, state: PlanState, obj: int, pose: Pose2D, on: int | None, purpose: str) -> PlanState:
        placed = list(state.placed)
        k = self.index.get(obj)
        if k is not None:
            placed[k] = ((obj, pose),) if purpose == "goal" else ()
        return state.moved(obj, pose, on, tuple(placed))

    def accepts(self, old: PlanState, new: PlanState) -> bool:
        return True

    def keep_out(self, state: PlanState, moving: int) -> tuple[Polygon, ...]:
        """Footprints of every target not yet reached (except the moving object's own)."""
        out = []
        for k, o in enumerate(self.order):
            if o != moving and not state.placed[k]:
                out.append(footprint_at(state.scene.obj(o).shape, self.targets[o]))
        return tuple(out)


def plan_to_poses(scene: Scene, targets: Mapping[int, Pose2D], config: PlannerConfig | None = None, *,
                  seed: int = 0, on: Mapping[int, int] | None = None,
                  progress: ProgressFn | None = None) -> PlanResult:
    """PMCTS baseline: goal poses are given; MCTS orders the moves and clears the way.

    Args:
        scene: the start scene.
        targets: goal pose (world frame) of each object to move.
        on: for stacked targets, the object each one must rest on.
        config, seed, progress: as for :func:`lgmcts.planner.plan`.

    Returns:
        A :class:`PlanResult` (its ``goals`` is empty; success means every object reached its
        target pose and support, and the plan passed geometric validation).

    Raises:
        GoalError: a target names an unknown object, leaves the workspace, or two targets overlap.
    """
    config = config or PlannerConfig()
    t0 = time.perf_counter()
    on = dict(on or {})
    _check_targets(scene, targets, on)
    grid = Grid(scene.workspace, config.cell_m)
    model = PoseTargets(scene, targets, on, grid)
    return run_model(scene, GoalSet(), model, grid, config, seed, progress, t0)


def _check_targets(scene: Scene, targets: Mapping[int, Pose2D], on: Mapping[int, int]) -> None:
    polys = {}
    for oid, pose in targets.items():
        if not scene.has(oid):
            raise GoalError(f"target for object {oid}, which is not in the scene.",
                            remedy=f"Use ids from the scene: {list(scene.ids)}.")
        poly = object_footprint_at(scene.obj(oid), pose)
        if not footprint_inside(scene.workspace, poly):
            raise GoalError(f"the target pose {pose.as_list()} of object {oid} leaves the workspace.",
                            remedy="Give target poses whose footprint lies on the table.")
        polys[oid] = poly
    for oid, s in on.items():
        if oid not in targets or not scene.has(s) or s == oid:
            raise GoalError(f"'on' for object {oid} names {s}, but needs a target and another scene object.",
                            remedy="Give 'on' only for objects with a target, naming the object below.")
    below = {oid: _support_chain(oid, on) for oid in polys}
    ids = sorted(polys)
    for i, a in enumerate(ids):
        later = [b for b in ids[i + 1:] if b not in below[a] and a not in below[b]]  # not a stack
        for b, hit in zip(later, overlaps(polys[a], [polys[b] for b in later])):
            if hit:
                raise GoalError(f"the target poses of objects {a} and {b} overlap.",
                                remedy="Give non-overlapping targets, or 'on' for a stacked pair.")


def _support_chain(oid: int, on: Mapping[int, int]) -> set[int]:
    """Every object below ``oid`` in the target ``on`` relation (its support, the support's
    support, ...); a cycle stops the walk."""
    out: set[int] = set()
    s = on.get(oid)
    while s is not None and s not in out and s != oid:
        out.add(s)
        s = on.get(s)
    return out
