"""Validation of goals against a scene and the pattern registry.

:func:`validate_goals` raises :class:`~lgmcts.errors.GoalError` (with a remedy) for goals
that cannot mean anything in the scene, and for contradictions between goals that can be
proven statically:

* per goal: unknown pattern, unknown object or anchor ids, too few objects, duplicates,
  a missing or malformed relation/anchor (spatial) or one given to a pattern without
  anchors, a contradictory relation pair, an anchor the same goal also moves;
* across goals: an object that a keep goal holds in place and another goal moves, an object given two different supports by stacking goals (towers), two
  objects stacked directly on the same object, a stacked object that another goal places
  on the table (planar patterns), and spatial relations that no positions satisfy.

Spatial relations are checked exactly as a linear program: "o within 45 deg of direction
d from a" is the closed cone between the two rays at +-45 deg, i.e. two linear
inequalities on ``p_o - p_a``, plus ``d . (p_o - p_a) >= 1`` (any solution scales); the
0.15 m gap is ignored, so an infeasible program proves the goals contradictory.
An anchor moved by another goal is legal.
"""

from __future__ import annotations

import math

import numpy as np

from lgmcts.errors import GoalError
from lgmcts.goals.model import CONTRADICTORY, RELATIONS, Goal, GoalSet
from lgmcts.patterns.base import PriorContext
from lgmcts.patterns.registry import PatternRegistry, resolve_registry
from lgmcts.patterns.spatial import relation_direction
from lgmcts.scene.model import Scene


def _where(k: int, goal: Goal) -> str:
    return f"goal #{k + 1} ({goal.pattern} of objects {list(goal.objects)})"


def _check_one(k: int, goal: Goal, scene: Scene, reg: PatternRegistry) -> None:
    w = _where(k, goal)
    if goal.pattern not in reg:
        raise GoalError(f"{w}: unknown pattern {goal.pattern!r}; known patterns: {', '.join(reg.names())}.",
                        remedy="Use one of the known patterns, or register yours with "
                               "lgmcts.patterns.register_pattern(MyPattern()).")
    spec = reg.get(goal.pattern)
    dups = sorted({o for o in goal.objects if goal.objects.count(o) > 1})
    if dups:
        raise GoalError(f"{w}: object(s) {dups} appear more than once.",
                        remedy="List each object once per goal.")
    unknown = [o for o in goal.objects if not scene.has(o)]
    if unknown:
        raise GoalError(f"{w}: unknown object id(s) {unknown}; the scene has ids {list(scene.ids)}.",
                        remedy="Use ids of objects in the scene (see `lgmcts show SCENE`).")
    if len(goal.objects) < spec.min_objects:
        raise GoalError(f"{w}: a {goal.pattern} needs at least {spec.min_objects} objects, got {len(goal.objects)}.",
                        remedy="Add objects to the goal or choose another pattern.")
    if not spec.anchored:
        if goal.relation or goal.anchor is not None or goal.anchors:
            raise GoalError(f"{w}: 'relation' and 'anchor' only apply to spatial goals "
                            f"(got relation={list(goal.relation)}, anchor={goal.anchor}).",
                            remedy="Remove them, or use pattern 'spatial'.")
        return
    if not goal.relation:
        raise GoalError(f"{w}: a {goal.pattern} goal needs a 'relation'.",
                        remedy=f"Give one or two of {list(RELATIONS)}, e.g. \"relation\": [\"left\"].")
    if goal.anchor is None and not goal.anchors:
        raise GoalError(f"{w}: a {goal.pattern} goal needs an 'anchor' (the reference object).",
                        remedy="Add \"anchor\": <id of the object the others are placed next to>.")
    if goal.anchor is not None and goal.anchors:
        raise GoalError(f"{w}: give 'anchor' or 'anchors', not both.", remedy="Drop one of them.")
    bad = [r for r in goal.relation if r not in RELATIONS]
    if bad:
        raise GoalError(f"{w}: unknown relation {bad[0]!r}.", remedy=f"Use one or two of {list(RELATIONS)}.")
    if len(goal.relation) > 2 or len(set(goal.relation)) != len(goal.relation):
        raise GoalError(f"{w}: relation {list(goal.relation)} must be one label or two different labels.",
                        remedy="For example [\"left\"] or [\"left\", \"behind\"].")
    if frozenset(goal.relation) in CONTRADICTORY:
        raise GoalError(f"{w}: relation {list(goal.relation)} is contradictory.",
                        remedy="Combine left or right with front or behind, never left with right "
                               "or front with behind.")
    for a in goal.anchor_choices:
        if not scene.has(a):
            raise GoalError(f"{w}: unknown anchor id {a}; the scene has ids {list(scene.ids)}.",
                            remedy="Use the id of an object in the scene as the anchor.")
        if a in goal.objects:
            raise GoalError(f"{w}: object {a} is both the anchor and a moved object.",
                            remedy="Remove the anchor from 'objects'; it stays where it is for this goal.")
    if len(set(goal.anchors)) != len(goal.anchors):
        raise GoalError(f"{w}: 'anchors' lists an object twice.", remedy="List each candidate anchor once.")


def _check_supports(goals: GoalSet, scene: Scene, reg: PatternRegistry) -> None:
    support: dict[int, tuple[int | None, int]] = {}  # object -> (support, goal index)
    for k, g in enumerate(goals.goals):
        spec = reg.get(g.pattern)
        if not spec.stacks:
            continue
        for o in g.objects:
            below = spec.support(PriorContext(g, o, (), scene))
            if o in support and support[o][0] != below:
                prev_below, j = support[o]
                said = lambda b: "on the table" if b is None else f"on object {b}"  # noqa: E731
                raise GoalError(f"{_where(j, goals.goals[j])} puts object {o} {said(prev_below)} but "
                                f"{_where(k, g)} puts it {said(below)}.",
                                remedy="An object rests on one thing: merge the towers or drop one goal.")
            support[o] = (below, k)
    on_top: dict[int, int] = {}
    for o, (below, _) in support.items():
        if below is None:
            continue
        if below in on_top:
            raise GoalError(f"objects {on_top[below]} and {o} are both stacked directly on object {below}.",
                            remedy="Only one object can be centred on another: stack one on the other instead.")
        on_top[below] = o
    for k, g in enumerate(goals.goals):
        spec = reg.get(g.pattern)
        if spec.stacks or spec.anchored:  # a stacked object can still be left of something
            continue
        for o in g.objects:
            if o in support and support[o][0] is not None:
                j = support[o][1]
                raise GoalError(f"object {o} is stacked on object {support[o][0]} by {_where(j, goals.goals[j])} "
                                f"but placed on the table by {_where(k, g)}.",
                                remedy=f"Apply the {g.pattern} to the bottom of the tower instead, or drop one goal.")


def _check_kept(goals: GoalSet, scene: Scene, reg: PatternRegistry) -> None:
    """An object an immovable goal (keep) holds in place may be an anchor or a support, never moved."""
    kept = {o: k for k, g in enumerate(goals.goals) if reg.get(g.pattern).immovable for o in g.objects}
    for k, g in enumerate(goals.goals):
        if reg.get(g.pattern).immovable:
            continue
        for o in g.objects:  # a tower's bottom is moved too: the planner places it
            if o in kept:
                j = kept[o]
                raise GoalError(f"{_where(j, goals.goals[j])} keeps {scene.obj(o).describe()} in place but "
                                f"{_where(k, g)} moves it.",
                                remedy=f"Drop object {o} from one of the two goals.")


def _cone_rows(d: np.ndarray):
    """Rows ``(a, b)`` with ``a . v <= b`` for v within 45 deg of ``d`` and ``d . v >= 1``."""
    c, s = math.cos(math.pi / 4), math.sin(math.pi / 4)
    e1 = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])  # +45 deg
    e2 = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])  # -45 deg
    # cross(e2, v) >= 0  ->  -( e2x vy - e2y vx ) <= 0 ; cross(v, e1) >= 0 -> -(vx e1y - vy e1x) <= 0
    return [(np.array([e2[1], -e2[0]]), 0.0), (np.array([-e1[1], e1[0]]), 0.0), (-d, -1.0)]


def _spatial_constraints(goals: GoalSet, reg: PatternRegistry):
    out = []  # (goal index, object, anchor, relation)
    for k, g in enumerate(goals.goals):
        if reg.get(g.pattern).anchored and g.anchor is not None:  # a choice of anchors proves nothing
            out.extend((k, o, g.anchor, g.relation) for o in g.objects)
    return out


def _feasible(cons) -> bool:
    ids = sorted({c[1] for c in cons} | {c[2] for c in cons})
    col = {o: 2 * n for n, o in enumerate(ids)}
    rows, rhs = [], []
    for _, o, a, rel in cons:
        for vec, b in _cone_rows(relation_direction(rel)):
            row = np.zeros(2 * len(ids))
            row[col[o]:col[o] + 2] += vec
            row[col[a]:col[a] + 2] -= vec
            rows.append(row)
            rhs.append(b)
    from scipy.optimize import linprog  # deferred: scipy.optimize is slow to import
    res = linprog(np.zeros(2 * len(ids)), A_ub=np.array(rows), b_ub=np.array(rhs),
                  bounds=[(None, None)] * (2 * len(ids)), method="highs")
    return res.status != 2


def _describe(c) -> str:
    k, o, a, rel = c
    return f"object {o} {' and '.join(rel)} of object {a} (goal #{k + 1})"


def _check_spatial(goals: GoalSet, reg: PatternRegistry) -> None:
    cons = _spatial_constraints(goals, reg)
    if len(cons) < 2 or _feasible(cons):
        return
    core = list(cons)  # shrink to an irreducible contradictory subset, in goal order
    for c in list(core):
        trial = [x for x in core if x is not c]
        if len(trial) >= 2 and not _feasible(trial):
            core = trial
    raise GoalError("the spatial goals contradict each other: no positions satisfy "
                    + "; ".join(_describe(c) for c in core) + ".",
                    remedy="Drop or change one of these relations (e.g. they go round in a cycle or "
                           "point opposite ways between the same two objects).")


def validate_goals(goals: GoalSet, scene: Scene, registry: PatternRegistry | None = None) -> None:
    """Raise GoalError unless every goal fits ``scene`` and the goals are not provably contradictory."""
    reg = resolve_registry(registry)
    if not goals.goals:
        raise GoalError("the goal set is empty.", remedy="Give at least one goal.")
    for k, g in enumerate(goals.goals):
        _check_one(k, g, scene, reg)
    _check_supports(goals, scene, reg)
    _check_kept(goals, scene, reg)
    _check_spatial(goals, reg)
