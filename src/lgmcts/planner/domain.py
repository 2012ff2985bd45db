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
     its requirement returns to the list (see :mod:`lgmcts.planner.target_model`).

Objects of ``keep`` goals (``model.immovable``) are never picked up: they are no
requirement, and neither relocation nor unstacking chooses them.

A chosen member with no possible target (its prior is empty from this state, or its only
pose, e.g. its support's centre, leaves the workspace) makes the node a dead end (:data:`~lgmcts.search.EXHAUSTED`): no later move of another goal can
revive it except by disturbing placed members, which the planner never needs to do.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
from shapely.geometry import Polygon

from lgmcts.freespace import sample_pose
from lgmcts.planner.config import PlannerConfig
from lgmcts.planner.plan import Action
from lgmcts.planner.state import PlanState, blockers, top_of_pile
from lgmcts.planner.target_model import Target, TargetModel
from lgmcts.scene.geometry import footprint_at, support_chain
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene, SceneObject
from lgmcts.scene.pose import Pose2D, wrap_angle
from lgmcts.scene.shapes import Prism
from lgmcts.search.base import EXHAUSTED, Transition

FREE_POSE_TRIES = 12  # uniform table draws checked exactly before f_free is computed for a relocation
KEEP_TOL_M = 1e-3  # m: a stacked object this close to its support's centre counts as placed where it is
KEEP_YAW_TOL_RAD = 0.05  # rad: ... and a table object this close to the prior's yaw
ANCHOR_TRIES = 4  # new poses tried for an anchor that has no room around it
BUFFER_AVOID_MAX_FRACTION = 0.6  # a union of prior regions larger than this share of the table is not avoided


class RearrangementProblem:
    """Search problem over :class:`PlanState` for a target model (see module docstring)."""

    def __init__(self, model: TargetModel, grid: Grid, config: PlannerConfig):
        self.model = model
        self.grid = grid
        self.config = config
        self.clearance = config.clearance_m
        self.dead_ends: Counter = Counter()  # (reason, object id) -> count, for reports
        self.reach = config.reach  # optional arm reachability (see PlannerConfig.reach)
        self.reach_notes: dict[int, str] = {}  # object id -> why the arm cannot reach it (last seen)
        self.stuck: Counter = Counter()  # object id -> dead ends it ran into (guides member selection)

    # -- the SearchProblem protocol -----------------------------------------------------

    def reward(self, state: PlanState) -> float:
        """Share of the requirements placed, less the placed members that must move again
        (``model.conflicts``: placements in the way of where another goal's members must go)."""
        if not self.model.n_requirements:
            return 1.0
        return (state.n_placed - self._conflicts(state)) / self.model.n_requirements

    def _conflicts(self, state: PlanState) -> int:
        conflicts = getattr(self.model, "conflicts", None)
        return conflicts(state) if conflicts is not None else 0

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
        if not self.stuck:
            members = groups[int(rng.integers(len(groups)))]
            obj = members[int(rng.integers(len(members)))] if len(members) > 1 else members[0]
            return self.simulate(state, obj, rng)
        # most constrained first: members that often had nowhere to go are drawn earlier
        gw = np.array([max(self._urgency(o) for o in g) for g in groups])
        members = groups[int(rng.choice(len(groups), p=gw / gw.sum()))] if len(groups) > 1 else groups[0]
        if len(members) > 1:
            mw = np.array([self._urgency(o) for o in members])
            obj = members[int(rng.choice(len(members), p=mw / mw.sum()))]
        else:
            obj = members[0]
        return self.simulate(state, obj, rng)

    def _urgency(self, obj: int) -> float:
        """Selection weight of a member: 1, plus log(1 + dead ends it ran into so far)."""
        return 1.0 + math.log1p(self.stuck.get(obj, 0))

    def _dead_end(self, why: str, obj: int) -> None:
        self.dead_ends[why, obj] += 1
        self.stuck[obj] += 1

    # -- Algorithm 1 --------------------------------------------------------------------

    def simulate(self, state: PlanState, obj: int, rng: np.random.Generator):
        """One rearrangement action towards placing ``obj`` (Algorithm 1), or None / EXHAUSTED."""
        scene = state.scene
        target = self.model.target(state, obj)
        if target is None:
            self._dead_end("no-target", obj)
            return EXHAUSTED
        if self.config.keep_prob > 0.0 and rng.random() < self.config.keep_prob:
            kept = self._keep(state, obj, target)
            if kept is not None:
                return kept
        if not scene.is_clear(obj):
            return self._clear_pile(state, obj, rng)
        if not self._can_pick(state, obj):
            if self._out_of_reach(state, obj):
                self._dead_end("unreachable", obj)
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
        best_blocked, best_cost = None, None
        room = self._room(state, obj)
        in_way = None  # a free goal move that puts placements in each other's way (used if nothing better)
        before = self._conflicts(state)
        for pose in candidates:
            if room is not None and not room[self.grid.index_of(pose.x, pose.y)]:
                continue  # an anchor here would leave its dependents no room
            blk = blockers(state, obj, pose, ignore=chain, clearance_m=self.clearance)
            if blk is None:
                if target.fixed is not None:
                    self._dead_end("off-table", obj)
                    return EXHAUSTED  # its only pose (e.g. on its support's centre) leaves the workspace
                continue
            if not blk:
                if self._can_place(state, obj, pose, target.support):
                    move = self._goal_move(state, obj, pose, target.support)
                    if move is None or self._conflicts(move.state) <= before:
                        return move
                    in_way = in_way or move
                    continue
                if target.fixed is not None:
                    self._dead_end("unreachable", obj)
                    return EXHAUSTED  # the only pose there is cannot be reached by the arm
                continue
            cost = self._clearing_cost(state, blk)
            if cost is not None and (best_cost is None or cost < best_cost):
                best_blocked, best_cost = (pose, blk), cost
        if in_way is not None:
            return in_way
        if target.has_prior:
            if target.empty:
                if self._movable_anchors(state, obj):
                    return self._move_anchor(state, obj, rng)
                self._dead_end("empty-prior", obj)
                return EXHAUSTED  # the prior is empty and no anchor can be moved to make room
            if self.reach is not None and not (target.density * self._reach_mask(state, obj, None)).any():
                self._note_region(obj, target.density)
                self._dead_end("unreachable", obj)
                return EXHAUSTED  # the prior lies wholly outside the arm's reach
        if target.has_prior and (best_blocked is None or rng.random() >= self.config.relocate_prob):
            yaw = target.yaw_hint if target.yaw_hint is not None else (
                best_blocked[0].yaw if best_blocked is not None else target.yaw_at(*scene.pose(obj).xy, rng))
            pose = sample_pose(scene, obj, self.grid, rng, yaw=yaw, density=self.placement_density(state, obj, target),
                               clearance_m=self.clearance)
            if pose is not None and self._can_place(state, obj, pose, None):
                return self._goal_move(state, obj, pose, None)
        if best_blocked is not None:
            return self._relocate(state, obj, target, *best_blocked, rng)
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

    def _keep(self, state: PlanState, obj: int, target: Target):
        """``obj`` counted as placed where it stands, without moving it (a transition whose action
        is None; the planner drops it from the plan), when that pose is one its goals could have
        drawn: with nothing on it, on the right support at its centre, or on the table inside the
        prior (and at the prior's yaw), clear of every footprint by the placement clearance, and
        adding no conflict (``model.conflicts``). None otherwise."""
        o = state.scene.obj(obj)
        if not state.scene.is_clear(obj):
            return None  # a buried member is not arranged yet: what rests on it comes off first
        if target.support is not None or target.fixed is not None:
            want = target.fixed
            if o.on != target.support or math.hypot(o.pose.x - want.x, o.pose.y - want.y) > KEEP_TOL_M:
                return None
        else:
            if o.on is not None or not target.has_prior:
                return None
            d = target.density
            if d is None or not d[self.grid.index_of(o.pose.x, o.pose.y)] > 0:
                return None
            if target.yaw_hint is not None and abs(wrap_angle(o.pose.yaw - target.yaw_hint)) > KEEP_YAW_TOL_RAD:
                return None
            if blockers(state, obj, o.pose, clearance_m=self.clearance) != ():
                return None
        new = self.model.apply(state, obj, o.pose, o.on, "goal")
        if not self.model.accepts(state, new) or not self._leaves_room(new, obj):
            return None
        if self._conflicts(new) > self._conflicts(state):
            return None  # where it stands it is in another goal's way (or that goal's in its): place it
        return Transition(None, new)

    def _leaves_room(self, new: PlanState, obj: int) -> bool:
        """An anchor must leave room for the goals that depend on it (their priors not empty)."""
        dependents = getattr(self.model, "dependents", None)
        for member in (dependents(new, obj) if dependents is not None else ()):
            t = self.model.target(new, member)
            if t is not None and t.has_prior and t.empty:
                return False
        return True

    def placement_density(self, state: PlanState, obj: int, target: Target) -> np.ndarray | None:
        """The density that f_free multiplies when ``obj`` is placed by sampling (prior x f_free).

        The one place where the goal prior is formed for sampling; further masks (e.g. what the
        arm can reach) multiply in here. An anchor of spatial goals keeps to the cells that leave
        its dependents room (``model.room_mask``).
        """
        density = target.density
        room = self._room(state, obj)
        if room is not None and density is not None:
            d = density * room
            density = d if d.any() else density
        if self.reach is not None and density is not None:
            density = density * self._reach_mask(state, obj, None)
        return density

    def _room(self, state: PlanState, obj: int) -> np.ndarray | None:
        room_mask = getattr(self.model, "room_mask", None)
        return room_mask(state.scene, obj) if room_mask is not None else None

    def movable(self, state: PlanState, obj: int) -> bool:
        """Whether the planner may pick ``obj`` (``model.fixed_ids``: objects that must stay put)."""
        return obj not in self.model.fixed_ids

    def _clearing_cost(self, state: PlanState, blk: tuple[int, ...]) -> int | None:
        """How costly clearing ``blk`` is: each blocker counts 1, plus 1 per object on it, plus 2
        when it is a goal member already placed (moving it undoes progress); None when a
        blocker may not be moved."""
        cost = 0
        scene = state.scene
        placed = set().union(*state.placed_ids) if state.placed_ids else set()
        for b in blk:
            if not self.movable(state, b):
                return None
            cost += 1 + len(scene.above(b)) + (2 if b in placed else 0)
        return cost
    def _goal_move(self, state: PlanState, obj: int, pose: Pose2D, on: int | None):
        new = self.model.apply(state, obj, pose, on, "goal")
        if not self.model.accepts(state, new) or not self._leaves_room(new, obj):
            return None
        return Transition(Action(obj, state.scene.pose(obj), pose, on, "goal"), new)

    def _clear_pile(self, state: PlanState, obj: int, rng: np.random.Generator, exclude: int | None = None):
        """Unstack one reachable object of the pile on ``obj`` (``exclude``: leave that one)."""
        tops = [t for t in top_of_pile(state.scene, obj, exclude) if self.movable(state, t)]
        if not tops:
            return None
        mover = tops[int(rng.integers(len(tops)))]
        return self._move_away(state, mover, "unstack", (), self.buffer_avoid(state), rng)

    def _relocate(self, state: PlanState, obj: int, target: Target, pose: Pose2D, blk: tuple[int, ...],
                  rng: np.random.Generator):
        """Move one of ``blk`` (objects in the way of ``obj`` at ``pose``) somewhere free,
        outside every remaining goal's prior region where possible."""
        blk = tuple(b for b in blk if self.movable(state, b))  # kept (fixed) objects are never picked up
        if not blk:
            return None
        mover = blk[int(rng.integers(len(blk)))] if len(blk) > 1 else blk[0]
        if not state.scene.is_clear(mover):
            return self._clear_pile(state, mover, rng)
        ghost = footprint_at(state.scene.obj(obj).shape, pose)
        avoid = self.buffer_avoid(state)
        region = target.region()
        if region is not None:
            avoid = region if avoid is None else (avoid | region)
        return self._move_away(state, mover, "relocate", (ghost,), avoid, rng, fallback=region)

    def buffer_avoid(self, state: PlanState) -> np.ndarray | None:
        """Bool grid mask ``(ny, nx)``: the union of the prior regions of every goal member still to
        place whose prior is narrow (see :meth:`Target.region`), where parked objects would be in
        the way later; None when there is none. Cached per state."""
        memo = state.memo
        if "avoid" in memo:
            return memo["avoid"]
        out = None
        todo = getattr(self.model, "todo", None)
        for o in (todo(state) if todo is not None else ()):
            if not state.scene.is_clear(o):
                continue
            t = self.model.target(state, o)
            if t is None or not t.has_prior:
                continue
            r = t.region()
            if r is not None:
                out = r.copy() if out is None else (out | r)
        if out is not None and np.count_nonzero(out) / out.size > BUFFER_AVOID_MAX_FRACTION:  # out.mean(), exactly
            out = None  # most of the table: keeping out of it would leave nowhere to park
        memo["avoid"] = out
        return out

    def _move_anchor(self, state: PlanState, obj: int, rng: np.random.Generator):
        """Make room for ``obj`` by moving the anchor of one of its spatial goals (the anchor has no
        room around it where it stands). The anchor keeps its role: the goals anchored on it
        start again from its new pose (see ``model.apply``), and it only goes where the prior of
        ``obj`` by that goal is not empty. A goal member anchor is placed by its own goals' priors (a goal
        move); any other anchor is relocated. None when no anchor can be moved."""
        options = self._movable_anchors(state, obj)
        if not options:
            return None
        a = options[int(rng.integers(len(options)))] if len(options) > 1 else options[0]
        scene = state.scene
        if not scene.is_clear(a):
            return self._clear_pile(state, a, rng)
        own = self.model.target(state, a) if a in getattr(self.model, "goals_of", {}) else None
        own_ok = own is not None and own.support is None and own.fixed is None and own.has_prior
        avoid = self.buffer_avoid(state)
        for _ in range(ANCHOR_TRIES):
            if own_ok:
                yaw = own.yaw_hint if own.yaw_hint is not None else scene.pose(a).yaw
                dest = sample_pose(scene, a, self.grid, rng, yaw=yaw, density=self.placement_density(state, a, own),
                                   clearance_m=self.clearance)
                purpose = "goal"
            else:
                room = self._room(state, a)
                keep_off = None if room is None else ~room
                if keep_off is not None and avoid is not None:
                    keep_off = keep_off | avoid
                dest = self.free_table_pose(state, a, rng, avoid=keep_off if keep_off is not None else avoid)
                purpose = "relocate"
            if dest is None:
                continue
            new = self.model.apply(state, a, dest, None, purpose)
            if a not in self.model.roomless_anchors(new, obj):
                if purpose == "goal" and not self.model.accepts(state, new):
                    continue
                return Transition(Action(a, scene.pose(a), dest, None, purpose), new)
        return None

    def _movable_anchors(self, state: PlanState, obj: int) -> list[int]:
        """Anchors of ``obj``'s spatial goals with no room for it where they stand, that may move."""
        roomless = getattr(self.model, "roomless_anchors", None)
        return [a for a in (roomless(state, obj) if roomless is not None else ()) if self.movable(state, a)]

    def _move_away(self, state: PlanState, mover: int, purpose: str, ghosts: tuple[Polygon, ...],
                   avoid: np.ndarray | None, rng: np.random.Generator, fallback: np.ndarray | None = None):
        if not self._can_pick(state, mover):
            return None
        ghosts = ghosts + tuple(self.model.keep_out(state, mover))
        dest = self.free_table_pose(state, mover, rng, ghosts=ghosts, avoid=avoid)
        if dest is None and fallback is not None and fallback is not avoid:
            dest = self.free_table_pose(state, mover, rng, ghosts=ghosts, avoid=fallback)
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

    next_id = max(scene.ids) + 1
    extra = []
    for k, poly in enumerate(ghosts):
        coords = tuple((float(x), float(y)) for x, y in list(poly.exterior.coords)[:-1])
        extra.append(SceneObject(next_id + k, "ghost", "", Prism(coords, like.height), Pose2D(0.0, 0.0, 0.0)))
    return scene.with_objects(scene.objects + tuple(extra))
