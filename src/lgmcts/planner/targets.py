"""Pattern goals as a target model (LGMCTS): one requirement group per goal, priors from the registry.

:class:`PatternTargets` answers the :class:`~lgmcts.planner.target_model.TargetModel`
contract for a :class:`~lgmcts.goals.GoalSet`:

* ``groups(state)``: the goals that can be worked on now, each with the members that may be
  placed next (respecting ``ready``, towers bottom-up, and spatial goals waiting for an
  anchor that other goals still have to move);
* ``n_waiting(state)``: goals that cannot be worked on until an anchor is placed, which
  widen the node (the anchor's placement decides their room);
* ``target(state, obj)``: a support to stack on, or a grid density to sample from (the
  product of the priors of every goal the object belongs to); None when the object has
  nowhere to go from this state;
* ``apply(state, obj, pose, on, purpose)``: a moved object leaves every group it was placed
  in (and so does every member placed after it); a moved anchor resets the goals anchored
  on it; a goal move then appends the object to each of its groups;
* ``accepts(old, new)``: the success checks of the goals the move completed;
* ``immovable``: ids the domain must never pick up (objects of ``keep`` goals).

The given-poses model of the PMCTS baseline is :class:`lgmcts.planner.pmcts.PoseTargets`.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np
import shapely
from shapely.geometry import Polygon

from lgmcts.goals.model import GoalSet
from lgmcts.patterns import check_goals, get_pattern, immovable_ids
from lgmcts.patterns.base import PriorContext
from lgmcts.patterns.spatial import relation_direction
from lgmcts.scene.shapes import footprint_vertices
from lgmcts.scene.grid import Grid
from lgmcts.scene.model import Scene
from lgmcts.scene.pose import Pose2D
from lgmcts.planner.config import PLACEMENT_CLEARANCE_M
from lgmcts.planner.state import PlanState
from lgmcts.planner.target_model import SUPPORT_TOL_M, GridPrior, Target, over_support

DENSITY_CACHE_MAX = 8192  # product densities kept per planner run
PLACES_CACHE_MAX = 8192  # goals' open places kept per planner run
ROOM_GAP_M = 0.01  # m: smallest gap between an anchor and a member its spatial goals put next to it

__all__ = ["PatternTargets", "SUPPORT_TOL_M", "Target", "over_support"]  # the last three re-exported from target_model


def _truncate(placed, obj: int):
    """``placed`` up to (excluding) ``obj``; unchanged when ``obj`` is not in it."""
    for k, (i, _) in enumerate(placed):
        if i == obj:
            return placed[:k]
    return placed


class PatternTargets:
    """Targets from pattern goals: one requirement group per goal, priors from the registry."""

    def __init__(self, goals: GoalSet, grid: Grid, *, fixed_ids: frozenset[int] = frozenset(),
                 clearance_m: float = PLACEMENT_CLEARANCE_M):
        self.goalset = goals
        self.clearance_m = clearance_m  # m: the placement clearance, for :meth:`conflicts`
        self.goals = tuple(goals.goals)
        self.specs = tuple(get_pattern(g.pattern) for g in self.goals)
        self.grid = grid
        self.immovable = immovable_ids(goals)  # keep goals: never picked up, no requirements
        self.fixed_ids = frozenset(fixed_ids) | self.immovable  # objects the planner must never pick up
        self._start: Scene | None = None
        self.n_requirements = sum(len(g.objects) for g, s in zip(self.goals, self.specs) if not s.immovable)
        self.goals_of: dict[int, tuple[int, ...]] = {}
        for k, g in enumerate(self.goals):
            if self.specs[k].immovable:
                continue
            for o in g.objects:
                self.goals_of[o] = self.goals_of.get(o, ()) + (k,)
        self._density_cache: dict = {}
        self._places_cache: dict = {}  # (goal index, placed members) -> _OpenPlaces or None
        self._anchor_ids = frozenset(g.anchor for g in self.goals if g.anchor is not None)
        self._room_cache: dict = {}

    def root(self, scene: Scene) -> PlanState:
        self._start = scene
        return PlanState(scene, tuple(() for _ in self.goals))

    def todo(self, state: PlanState) -> tuple[int, ...]:
        """Goal members not yet placed in some goal of theirs, in goal order."""
        out: dict[int, None] = {}
        for k, g in enumerate(self.goals):
            if self.specs[k].immovable:  # keep goals place nothing
                continue
            for o in g.objects:
                if o not in state.placed_ids[k]:
                    out.setdefault(o, None)
        return tuple(out)

    def roomless_anchors(self, state: PlanState, obj: int) -> tuple[int, ...]:
        """Anchors of ``obj``'s spatial goals whose own prior for ``obj`` is empty where the anchor stands."""
        out: dict[int, None] = {}
        for k, ctx in self._contexts(state, obj):
            a = self.goals[k].anchor
            if a is not None and a not in out and not float(self.specs[k].density(ctx, self.grid).sum()) > 0.0:
                out[a] = None
        return tuple(out)

    def room_mask(self, scene: Scene, anchor: int) -> np.ndarray | None:
        """Bool grid ``(ny, nx)``: cells where ``anchor``'s centre leaves room, in every direction its
        spatial goals name, for their members between it and the table edge (bounding radii, a
        ``ROOM_GAP_M`` gap); None when no goal is anchored on it or no cell qualifies. Static, cached."""
        if anchor in self._room_cache:
            return self._room_cache[anchor]

        ws, (gx, gy) = self.grid.workspace, self.grid.mesh
        mask = None
        r_a = scene.obj(anchor).radius
        for g in self.goals:
            if g.anchor != anchor:
                continue
            d = relation_direction(g.relation)
            need = r_a + ROOM_GAP_M + 2.0 * max(scene.obj(o).radius for o in g.objects)
            ok = np.ones(gx.shape, dtype=bool)
            if d[0] > 0.3:
                ok &= ws.x[1] - gx >= need * d[0]
            elif d[0] < -0.3:
                ok &= gx - ws.x[0] >= -need * d[0]
            if d[1] > 0.3:
                ok &= ws.y[1] - gy >= need * d[1]
            elif d[1] < -0.3:
                ok &= gy - ws.y[0] >= -need * d[1]
            mask = ok if mask is None else (mask & ok)
        if mask is not None and not mask.any():
            mask = None
        self._room_cache[anchor] = mask
        return mask

    def dependents(self, state: PlanState, anchor: int) -> tuple[int, ...]:
        """Members still to place of the goals anchored on ``anchor``."""
        return tuple(o for k, g in enumerate(self.goals) if g.anchor == anchor
                     for o in g.objects if o not in state.placed_ids[k])

    # -- which members can be placed now ------------------------------------------------

    def outstanding(self, state: PlanState, obj: int) -> bool:
        return any(obj not in state.placed_ids[k] for k in self.goals_of.get(obj, ()))

    def workable(self, state: PlanState, obj: int) -> bool:
        for k in self.goals_of[obj]:
            g, spec = self.goals[k], self.specs[k]
            prefix = _truncate(state.placed[k], obj)
            if not spec.ready(g, obj, tuple(i for i, _ in prefix), state.scene):
                return False
            if g.anchor is not None and g.anchor in self.goals_of and self.outstanding(state, g.anchor):
                return False
        return True

    def groups(self, state: PlanState) -> list[tuple[int, ...]]:
        cached = state.memo.get("groups")
        if cached is not None:
            return cached
        out = []
        for k, g in enumerate(self.goals):
            if self.specs[k].immovable:
                continue
            members = tuple(o for o in g.objects if o not in state.placed_ids[k] and self.workable(state, o))
            if members:
                out.append(members)
        state.memo["groups"] = out
        return out

    def n_waiting(self, state: PlanState) -> int:
        """Goals with members still to place of which none can be placed now (waiting for an anchor)."""
        cached = state.memo.get("waiting")
        if cached is not None:
            return cached
        n = 0
        for k, g in enumerate(self.goals):
            if self.specs[k].immovable:
                continue
            todo = [o for o in g.objects if o not in state.placed_ids[k]]
            if todo and not any(self.workable(state, o) for o in todo):
                n += 1
        state.memo["waiting"] = n
        return n

    # -- where a member goes ------------------------------------------------------------

    def _contexts(self, state: PlanState, obj: int):
        for k in self.goals_of[obj]:
            prefix = _truncate(state.placed[k], obj)
            yield k, PriorContext(self.goals[k], obj, prefix, state.scene)

    def target(self, state: PlanState, obj: int) -> Target | None:
        supports, planar = set(), []
        yaw_hint, yaw_ctx = None, None
        key_parts: list = [obj]
        for k, ctx in self._contexts(state, obj):
            spec = self.specs[k]
            s = spec.support(ctx)
            if s is not None:
                supports.add(s)
                if yaw_hint is None:
                    yaw_hint = spec.yaw_hint(ctx)
                continue
            planar.append((k, ctx))
            anchor = self.goals[k].anchor
            apose = tuple(state.scene.pose(anchor).as_list()) if anchor is not None else ()
            key_parts.append((k, tuple((i, p.x, p.y, p.yaw) for i, p in ctx.placed), apose))
            if yaw_hint is None:
                yaw_hint = spec.yaw_hint(ctx)
            if yaw_ctx is None:
                yaw_ctx = (spec, ctx)
        if len(supports) > 1:
            return None  # two goals want it on different objects
        density_fn = (lambda: self._product_density(tuple(key_parts), planar)) if planar else None
        if supports:
            support = next(iter(supports))
            sp = state.scene.pose(support)
            if density_fn is not None:
                d = density_fn().density
                if not d[self.grid.index_of(sp.x, sp.y)] > 0:
                    return None  # the other goals forbid the top of the support
            if not over_support(state.scene, support, sp.x, sp.y):
                return None  # e.g. an L-shaped support whose centre is not on its footprint
            yaw = yaw_hint if yaw_hint is not None else sp.yaw
            return Target(obj, support=support, fixed=Pose2D(sp.x, sp.y, yaw))
        sampler = None
        if len(planar) == 1:
            spec, ctx = self.specs[planar[0][0]], planar[0][1]
            sampler = lambda rng: spec.sample(ctx, rng)  # noqa: E731 - the pattern's own prior sampler
        return Target(obj, sampler=sampler, density_fn=density_fn, yaw_hint=yaw_hint, yaw_ctx=yaw_ctx)

    def _product_density(self, key: tuple, planar) -> GridPrior:
        """The product of the planar goals' priors as a :class:`GridPrior` (cached by ``key``)."""
        hit = self._density_cache.get(key)
        if hit is None:
            d = None
            for k, ctx in planar:
                dk = np.asarray(self.specs[k].density(ctx, self.grid), dtype=float)
                d = dk if d is None else d * dk
            hit = GridPrior(d)
            if len(self._density_cache) >= DENSITY_CACHE_MAX:
                self._density_cache.clear()
            self._density_cache[key] = hit
        return hit

    # -- placements in each other's way --------------------------------------------------

    def conflicts(self, state: PlanState) -> int:
        """Placed members that must move again before every goal can hold: an estimate, 0 when none.

        A goal whose placed members fix where the rest go (:meth:`PatternSpec.slot_poses`) has a
        *blocked place* when every member still to place would, at that place's nominal pose,
        come within ``clearance_m`` of the same obstacle: a placed member of another goal, an
        object that must stay put, or a place of another such goal (blocked for every pair of
        their members). Clearing it moves the obstacle (its goal loses it and every member placed
        after it; a kept object cannot move) or the goal's first two members (it loses all): the
        cheaper is the conflict's cost. A member still to place that anchors spatial goals and
        finds no open place with room for them (:meth:`room_mask`) costs the goal all its
        members. The estimate is the largest cost over all conflicts, so no member counts twice.
        Unplaced objects in the way cost nothing (they are moved anyway).
        Cached per state.
        """
        memo = state.memo
        if "conflicts" in memo:
            return memo["conflicts"]
        fixed = [f for f in (self._open_places(state, k) for k in range(len(self.goals))) if f is not None]
        worst = 0
        for a, places in enumerate(fixed):
            k = places.goal
            members, n_k = set(self.goals[k].objects), len(state.placed[k])
            in_way = {i: n_k for i in self.fixed_ids if i not in members}  # object id -> cost
            for j, p in enumerate(state.placed):
                if j != k:
                    for idx, (i, _) in enumerate(p):
                        if i not in members:
                            in_way[i] = min(in_way.get(i, n_k), len(p) - idx, n_k)
            worst = max(worst, self._blocked_by(state, places, in_way, worst))
            if n_k > worst and self._roomless(state, places):
                worst = n_k
            for other in fixed[a + 1:]:
                cost = min(n_k, len(state.placed[other.goal]))
                if cost > worst and not set(self.goals[other.goal].objects) & members and \
                        self._places_clash(places, other):
                    worst = cost
        memo["conflicts"] = worst
        return worst

    def _open_places(self, state: PlanState, k: int) -> "_OpenPlaces | None":
        """Goal ``k``'s open places when its placed members fix them, else None. They depend on the
        placed members' poses and the members' shapes only: cached by ``(k, placed members)``."""
        g, spec, placed = self.goals[k], self.specs[k], state.placed[k]
        if spec.immovable or len(placed) < 2 or len(placed) >= len(g.objects):
            return None
        key = (k, placed)
        if key in self._places_cache:
            return self._places_cache[key]
        rest = tuple(i for i in g.objects if i not in state.placed_ids[k])
        poses = spec.slot_poses(g, placed, state.scene, rest[0])
        out = None
        if poses is not None and len(poses):
            out = _OpenPlaces(k, spec, g, placed, state.scene, rest, np.asarray(poses, dtype=float))
        if len(self._places_cache) >= PLACES_CACHE_MAX:
            self._places_cache.clear()
        self._places_cache[key] = out
        return out

    def _blocked_by(self, state: PlanState, places: "_OpenPlaces", in_way: dict[int, int], worst: int) -> int:
        """The largest cost (above ``worst``) of the objects of ``in_way`` (id -> cost) that block
        an open place for every member; ``worst`` when none does."""
        scene = state.scene
        x0, y0, x1, y1 = places.box
        for i, cost in in_way.items():
            if cost <= worst or not scene.has(i):
                continue
            o = scene.obj(i)
            x, y, r = o.pose.x, o.pose.y, o.radius + self.clearance_m
            if x + r < x0 or x - r > x1 or y + r < y0 or y - r > y1:
                continue  # its disc misses the box of every member's disc at every place
            reach = r + places.reach  # a few places: plain floats beat arrays
            cols = [c for c, (cx, cy) in enumerate(places.centre_list) if math.hypot(cx - x, cy - y) <= reach]
            if cols and (shapely.distance(state.obstacle_table[1][scene.position_of(i)],
                                          places.footprints[:, cols]) <= self.clearance_m).all(axis=0).any():
                worst = cost
        return worst

    def _roomless(self, state: PlanState, places: "_OpenPlaces") -> bool:
        """A member still to place anchors spatial goals and no open place leaves them room
        (:meth:`room_mask` false at every place's centre, or the centre is off the table)."""
        ws = self.grid.workspace
        for m in places.rest:
            if m not in self._anchor_ids:
                continue
            room = self.room_mask(state.scene, m)
            if room is not None and not any(ws.contains_xy(x, y) and room[self.grid.index_of(x, y)]
                                            for x, y in places.centres.tolist()):
                return True
        return False

    def _places_clash(self, a: "_OpenPlaces", b: "_OpenPlaces") -> bool:
        """Some open place of ``a`` and one of ``b`` are blocked for every pair of their members."""
        if a.box[0] > b.box[2] or b.box[0] > a.box[2] or a.box[1] > b.box[3] or b.box[1] > a.box[3]:
            return False
        ca, cb = a.centres, b.centres
        gap = np.hypot(ca[:, None, 0] - cb[None, :, 0], ca[:, None, 1] - cb[None, :, 1])
        for s, t in zip(*np.nonzero(gap <= a.reach + b.reach + self.clearance_m)):
            d = shapely.distance(a.footprints[:, s][:, None], b.footprints[:, t][None, :])
            if (d <= self.clearance_m).all():
                return True
        return False

    # -- bookkeeping --------------------------------------------------------------------

    def apply(self, state: PlanState, obj: int, pose: Pose2D, on: int | None, purpose: str) -> PlanState:
        placed = list(state.placed)
        for k, g in enumerate(self.goals):
            p = placed[k]
            if g.anchor == obj:
                p = ()
            else:
                p = _truncate(p, obj)
            if purpose == "goal" and k in self.goals_of.get(obj, ()):
                p = p + ((obj, pose),)
            placed[k] = p
        return state.moved(obj, pose, on, tuple(placed))

    def accepts(self, old: PlanState, new: PlanState) -> bool:
        """Success checks of every goal completed by the move; the full check when all are met."""
        if new.n_placed == self.n_requirements:
            return bool(check_goals(self.goalset, new.scene, start=self._start).ok)
        for k, g in enumerate(self.goals):
            if len(new.placed[k]) == len(g.objects) and new.placed[k] != old.placed[k]:
                if not self.specs[k].check(g, new.scene).ok:
                    return False
        return True

    def keep_out(self, state: PlanState, moving: int) -> tuple[Polygon, ...]:
        return ()


class _OpenPlaces:
    """The open places of one goal: ``rest`` (members still to place), ``centres (places, 2)`` (m), ``reach`` (m, the largest bounding
    radius of the members still to place), ``box`` (their bounding discs' box, m) and, when first asked for, ``footprints``: the object
    array ``(members, places)`` of each member still to place at each place's nominal pose."""

    def __init__(self, goal_index, spec, goal, placed, scene, rest, first_poses: np.ndarray):
        self.goal, self.rest = goal_index, rest
        self.centres = first_poses[:, :2]
        self.reach = max(scene.obj(m).radius for m in rest)
        self.centre_list = self.centres.tolist()
        xs, ys = [c[0] for c in self.centre_list], [c[1] for c in self.centre_list]
        r = self.reach
        self.box = (min(xs) - r, min(ys) - r, max(xs) + r, max(ys) + r)  # (m) every member's disc at a place
        self._args = (spec, goal, placed, scene, rest, first_poses)

    @cached_property
    def footprints(self) -> np.ndarray:
        spec, goal, placed, scene, rest, first = self._args
        out = np.empty((len(rest), len(first)), dtype=object)
        for r, m in enumerate(rest):
            poses = first if r == 0 else np.asarray(spec.slot_poses(goal, placed, scene, m), dtype=float)
            out[r, :] = _footprints(scene.obj(m).shape, poses)
        return out


def _footprints(shape, poses: np.ndarray) -> np.ndarray:
    """Footprints (shapely polygons, shape ``(len(poses),)``) of ``shape`` at ``poses`` ``(m, 3)`` (x, y, yaw)."""
    v = np.asarray(footprint_vertices(shape), dtype=float)  # (V, 2), object frame
    c, s_ = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    world = np.stack([poses[:, :1] + c * v[None, :, 0] - s_ * v[None, :, 1],
                      poses[:, 1:2] + s_ * v[None, :, 0] + c * v[None, :, 1]], axis=-1)
    return shapely.polygons(world)
