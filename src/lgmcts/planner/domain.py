"""The rearrangement domain plugged into the search core: expansion with Algorithm 1.

:class:`RearrangementProblem` answers :class:`lgmcts.search.SearchProblem`. One sample
(one child of a node) is drawn as follows:

1. Pick a requirement group that can be worked on now, uniformly, then one of its members
   ``o`` that may be placed next (``width = K x (groups + waiting goals)``: K samples per such
   goal, and K more per goal that cannot be worked on until an anchor is placed).
2. Algorithm 1 (simulation):

   * ``o`` has something on it: unstack a reachable blocker (a clear object of the pile on
     ``o``) to a collision-free table pose (purpose ``unstack``).
   * ``o`` goes onto a support (towers) that carries something else: unstack that first.
   * otherwise draw goal poses for ``o``: the support's top, the given pose, or
     ``rejection_tries`` draws from the product of its goals' priors, each checked exactly
     (workspace, clearance ``clearance_m`` to every footprint but the support chain). A free
     one is the action (purpose ``goal``), provided the goals it completes pass their
     success checks.
   * all draws collide: with probability ``relocate_prob`` relocate one of the colliding
     objects at once; otherwise sample from ``prior x f_free`` (f_free on the grid, every
     pose confirmed exactly) and fall back to relocation when that is empty. A relocated
     object goes to a free table pose outside the target's prior region and clear of the
     colliding goal pose where possible (purpose ``relocate``); if it had reached its goal,
     its requirement returns to the list (see :mod:`lgmcts.planner.targets`).

Objects of ``keep`` goals (``model.immovable``) are never picked up: they are no
requirement, and neither relocation nor unstacking chooses them.

A chosen member with no possible target (its prior is empty from this state) makes the
node a dead end (:data:`~lgmcts.search.EXHAUSTED`): no later move of another goal can
revive it except by disturbing placed members, which the planner never needs to do.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
from shapely.geometry import Polygon

from lgmcts.freespace import footprint_at, sample_pose
from lgmcts.planner.config import PlannerConfig
from lgmcts.planner.plan import Action
from lgmcts.planner.state import PlanState, blockers, top_of_pile
from lgmcts.planner.targets import Target
from lgmcts.scene.geometry import support_chain
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene, SceneObject
from lgmcts.scene.pose import Pose2D
from lgmcts.search.base import EXHAUSTED, Transition

FREE_POSE_TRIES = 12  # uniform table draws checked exactly before f_free is computed for a relocation


class RearrangementProblem:
    """Search problem over :class:`PlanState` for a target model (see module docstring)."""

    def __init__(self, model, grid: Grid, config: PlannerConfig):
        self.model = model
        self.grid = grid
        self.config = config
        self.clearance = config.clearance_m
        self.dead_ends: Counter = Counter()  # (reason, object id) -> count, for reports
        self.reach = config.reach  # optional arm reachability (see PlannerConfig.reach)
        self.reach_notes: dict[int, str] = {}  # object id -> why the arm cannot reach it (last seen)

    # -- the SearchProblem protocol -----------------------------------------------------

    def reward(self, state: PlanState) -> float:
        return state.n_placed / self.model.n_requirements if self.model.n_requirements else 1.0

    def is_solved(self, state: PlanState) -> bool:
        return state.n_placed == self.model.n_requirements

    def width(self, state: PlanState) -> int:
        """K children per goal that can be worked on now, and per goal that waits for them
        (a spatial goal whose anchor is being placed: that placement decides its room)."""
        n = len(self.model.groups(state))
        waiting = getattr(self.model, "n_waiting", None)
        return self.config.samples * (n + (waiting(state) if waiting is not None and n else 0))

    def key(self, state: PlanState):
        return state.key

    def sample(self, state: PlanState, rng: np.random.Generator):
        groups = self.model.groups(state)
        if not groups:
            return EXHAUSTED
        members = groups[int(rng.integers(len(groups)))]
        obj = members[int(rng.integers(len(members)))] if len(members) > 1 else members[0]
        return self.simulate(state, obj, rng)

    # -- Algorithm 1 --------------------------------------------------------------------

    def simulate(self, state: PlanState, obj: int, rng: np.random.Generator):
        """One rearrangement action towards placing ``obj`` (Algorithm 1), or None / EXHAUSTED."""
        scene = state.scene
        if not scene.is_clear(obj):
            return self._clear_pile(state, obj, rng)
        target = self.model.target(state, obj)
        if target is None:
            self.dead_ends["no-target", obj] += 1
            return EXHAUSTED
        if not self._can_pick(state, obj):
            if self._out_of_reach(state, obj):
                self.dead_ends["unreachable", obj] += 1
                return EXHAUSTED
            return None  # in reach, but the arm would hit a neighbour now: that may change
        chain: tuple[int, ...] = ()
        if target.support is not None:
            s = target.support
            if any(c != obj for c in scene.children(s)):
                return self._clear_pile(state, s, rng, exclude=obj)
            chain = (s, *support_chain(scene, s))
        if target.fixed is not None:
            candidates = [target.fixed]
        else:
            candidates = target.draw(self.grid, rng, self.config.rejection_tries)
        first_blocked = None
        for pose in candidates:
            blk = blockers(state, obj, pose, ignore=chain, clearance_m=self.clearance)
            if blk is None:
                continue
            if not blk:
                if self._can_place(state, obj, pose, target.support):
                    return self._goal_move(state, obj, pose, target.support)
                if target.fixed is not None:
                    self.dead_ends["unreachable", obj] += 1
                    return EXHAUSTED  # the only pose there is cannot be reached by the arm
                continue
            if first_blocked is None:
                first_blocked = (pose, blk)
        if target.has_prior:
            if not target.total > 0:
                self.dead_ends["empty-prior", obj] += 1
                return EXHAUSTED  # the prior is empty: this goal cannot be completed from here
            if self.reach is not None and not (target.density * self._reach_mask(state, obj, None)).any():
                self._note_region(obj, target.density)
                self.dead_ends["unreachable", obj] += 1
                return EXHAUSTED  # the prior lies wholly outside the arm's reach
        if target.has_prior and (first_blocked is None or rng.random() >= self.config.relocate_prob):
            yaw = target.yaw_hint if target.yaw_hint is not None else (
                first_blocked[0].yaw if first_blocked is not None else target.yaw_at(*scene.pose(obj).xy, rng))
            density = target.density if self.reach is None else target.density * self._reach_mask(state, obj, None)
            pose = sample_pose(scene, obj, self.grid, rng, yaw=yaw, density=density,
                               clearance_m=self.clearance)
            if pose is not None and self._can_place(state, obj, pose, None):
                return self._goal_move(state, obj, pose, None)
        if first_blocked is not None:
            return self._relocate(state, obj, target, *first_blocked, rng)
        return None

    # -- arm reachability (PlannerConfig.reach) ------------------------------------------

    def _reach_mask(self, state: PlanState, obj: int, on: int | None) -> np.ndarray:
        """f_reach of ``obj`` on ``on`` (all ones without an arm)."""
        return self.reach.mask(state.scene, self.grid, obj, 0.0, on)

    def _can_pick(self, state: PlanState, obj: int) -> bool:
        if self.reach is None:
            return True
        key = ("reach-pick", obj)
        if key not in state.memo:
            why = self.reach.check(state.scene, obj, state.scene.pose(obj), state.scene.obj(obj).on)
            if why is not None:
                self.reach_notes[obj] = f"it cannot be picked: {why}"
            state.memo[key] = why is None
        return state.memo[key]

    def _out_of_reach(self, state: PlanState, obj: int) -> bool:
        """``obj`` stands outside f_reach (kinematically out of reach wherever its neighbours are)."""
        o = state.scene.obj(obj)
        return not self.reach.mask(state.scene, self.grid, obj, o.pose.yaw, o.on)[self.grid.index_of(*o.pose.xy)]

    def _can_place(self, state: PlanState, obj: int, pose: Pose2D, on: int | None) -> bool:
        if self.reach is None:
            return True
        why = self.reach.check(state.scene, obj, pose, on)  # the moved object (and its load) is ignored
        if why is not None:
            self.reach_notes[obj] = f"it cannot be placed: {why}"
        return why is None

    def _note_region(self, obj: int, density: np.ndarray) -> None:
        ii, jj = np.nonzero(density > 0)
        xs, ys = self.grid.xs[jj], self.grid.ys[ii]
        self.reach_notes[obj] = (f"its goal region (x {xs.min() - self.grid.dx / 2:.3f} to "
                                 f"{xs.max() + self.grid.dx / 2:.3f} m, y {ys.min() - self.grid.dy / 2:.3f} to "
                                 f"{ys.max() + self.grid.dy / 2:.3f} m) lies outside the arm's reach")

    def _goal_move(self, state: PlanState, obj: int, pose: Pose2D, on: int | None):
        new = self.model.apply(state, obj, pose, on, "goal")
        if not self.model.accepts(state, new):
            return None
        return Transition(Action(obj, state.scene.pose(obj), pose, on, "goal"), new)

    def _clear_pile(self, state: PlanState, obj: int, rng: np.random.Generator, exclude: int | None = None):
        """Unstack one reachable object of the pile on ``obj`` (``exclude``: leave that one)."""
        immovable = getattr(self.model, "immovable", frozenset())
        tops = tuple(t for t in top_of_pile(state.scene, obj, exclude) if t not in immovable)
        if not tops:
            return None
        mover = tops[int(rng.integers(len(tops)))]
        return self._move_away(state, mover, "unstack", (), None, rng)

    def _relocate(self, state: PlanState, obj: int, target: Target, pose: Pose2D, blk: tuple[int, ...],
                  rng: np.random.Generator):
        """Move one of ``blk`` (objects in the way of ``obj`` at ``pose``) somewhere free."""
        immovable = getattr(self.model, "immovable", frozenset())
        blk = tuple(b for b in blk if b not in immovable)  # kept objects are never picked up
        if not blk:
            return None
        mover = blk[int(rng.integers(len(blk)))] if len(blk) > 1 else blk[0]
        if not state.scene.is_clear(mover):
            return self._clear_pile(state, mover, rng)
        ghost = footprint_at(state.scene.obj(obj).shape, pose)
        return self._move_away(state, mover, "relocate", (ghost,), target.region(), rng)

    def _move_away(self, state: PlanState, mover: int, purpose: str, ghosts: tuple[Polygon, ...],
                   avoid: np.ndarray | None, rng: np.random.Generator):
        if not self._can_pick(state, mover):
            return None
        ghosts = ghosts + tuple(self.model.keep_out(state, mover))
        dest = self.free_table_pose(state, mover, rng, ghosts=ghosts, avoid=avoid)
        if dest is None and (ghosts or avoid is not None):
            dest = self.free_table_pose(state, mover, rng)
        if dest is None:
            return None
        new = self.model.apply(state, mover, dest, None, purpose)
        return Transition(Action(mover, state.scene.pose(mover), dest, None, purpose), new)

    def free_table_pose(self, state: PlanState, obj: int, rng: np.random.Generator, *,
                        ghosts: tuple[Polygon, ...] = (), avoid: np.ndarray | None = None) -> Pose2D | None:
        """A collision-free table pose for ``obj`` keeping its yaw, clear of ``ghosts`` and
        with its centre outside ``avoid`` (bool grid mask); None if none was found.

        Uniform draws checked exactly first; then ``f_free`` on a scene where the ghosts are
        obstacles, weighted to the cells outside ``avoid``.
        """
        scene = state.scene
        o = scene.obj(obj)
        ws, r, yaw = scene.workspace, o.radius, o.pose.yaw
        lo_x, hi_x = ws.x[0] + r, max(ws.x[0] + r, ws.x[1] - r)
        lo_y, hi_y = ws.y[0] + r, max(ws.y[0] + r, ws.y[1] - r)
        for _ in range(FREE_POSE_TRIES):
            x, y = float(rng.uniform(lo_x, hi_x)), float(rng.uniform(lo_y, hi_y))
            if avoid is not None and avoid[self.grid.index_of(x, y)]:
                continue
            pose = Pose2D(x, y, yaw)
            if blockers(state, obj, pose, clearance_m=self.clearance, ghosts=ghosts) == () and \
                    self._can_place(state, obj, pose, None):
                return pose
        ghost_scene = _with_ghosts(scene, o, ghosts)
        density = None if avoid is None else (~avoid).astype(float)
        if self.reach is not None:
            density = self._reach_mask(state, obj, None) * (1.0 if density is None else density)
        pose = sample_pose(ghost_scene, obj, self.grid, rng, yaw=yaw, density=density, clearance_m=self.clearance)
        if pose is None:
            return None
        # sample_pose checked the ghost scene exactly; confirm on the real one for the record
        ok = blockers(state, obj, pose, clearance_m=self.clearance, ghosts=ghosts) == ()
        return pose if ok and self._can_place(state, obj, pose, None) else None


def _with_ghosts(scene: Scene, like: SceneObject, ghosts: tuple[Polygon, ...]) -> Scene:
    """``scene`` plus one zero-height prism per ghost footprint (obstacles for f_free)."""
    if not ghosts:
        return scene
    from lgmcts.scene.shapes import Prism

    next_id = max(scene.ids) + 1
    extra = []
    for k, poly in enumerate(ghosts):
        coords = tuple((float(x), float(y)) for x, y in list(poly.exterior.coords)[:-1])
        extra.append(SceneObject(next_id + k, "ghost", "", Prism(coords, like.height), Pose2D(0.0, 0.0, 0.0)))
    return scene.with_objects(scene.objects + tuple(extra))
