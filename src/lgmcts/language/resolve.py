"""From drafts to goals: resolving references to ids, quantifier choices, validation.

A :class:`Draft` is one goal as the clause parser read it: the pattern, the words, and
the object references not yet turned into ids. :func:`resolve` turns all drafts of an
instruction into goals at once, because choices depend on the whole instruction:

* ``two of the X`` (moved objects): the lowest ids among the candidates not named by
  another reference of the instruction;
* ``one X`` as an anchor: every candidate this goal does not move goes into the goal's
  ``anchors`` (any one will do; the planner chooses, :mod:`lgmcts.planner.anchors`). Only
  when at most one candidate is left (this goal moves the others: "put all cups left of one
  cup") does the parser pick: the lowest id among the candidates this goal does not move,
  preferring objects that no goal moves and, among those, objects with room beyond them in
  the relation's direction for the moved objects (their largest diameter plus
  ``ANCHOR_ROOM_MARGIN_M``); the choice and the alternatives are recorded in the evidence;
* an anchor that is among its goal's moved objects through a group word ("all the cups behind the
  blue cup") is refused when the anchor is definite (naming the reading "the other cups"), and
  removed from them when it is "one of" them ("the cups behind one cup"); an anchor named on its own
  among them ("the blue cup and the banana behind the blue cup") is refused: no reading of that
  makes sense.

The goals are checked with :func:`lgmcts.patterns.validate_goals`; a failure becomes a
:class:`ParseError`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from lgmcts.errors import GoalError, ParseError
from lgmcts.goals import Goal, GoalSet
from lgmcts.language.base import GoalEvidence, ParseResult
from lgmcts.language.grounding import ObjectRef
from lgmcts.patterns import validate_goals
from lgmcts.scene.model import Scene


ANCHOR_ROOM_MARGIN_M = 0.01  # m: slack beyond the moved objects' diameter wanted next to a chosen anchor


@dataclass(frozen=True)
class Draft:
    """One goal before its references are resolved to ids (see module docstring)."""

    clause: str
    pattern: str
    relation: tuple[str, ...]
    pattern_words: str
    match: str
    relation_words: str
    moved: tuple[ObjectRef, ...]
    anchor: ObjectRef | None = None
    pair_tower: bool = False  # "A on top of B": tower (B, A...)
    inherited: bool = False  # the moved objects come from the previous clause
    rest: bool = False  # keep goal of "anything else": every object no other goal names
    ordered: bool = False  # tower whose references are listed bottom to top (keep their order)
    pair_under: bool = False  # "A under B": tower (A, B)


def resolve(drafts: list[Draft], scene: Scene) -> ParseResult:
    notes: list[list[str]] = [[] for _ in drafts]
    fixed: set[int] = set()  # ids named definitely by some moved reference
    for d in drafts:
        if d.pattern == "keep":
            for r in d.moved:
                if r.mode == "choose":
                    raise ParseError(f"'{r.words}' does not say which object to keep in place.",
                                     remedy="Name the object to leave alone by colour or id, or say 'all ...'.")
        for r in d.moved:
            if r.mode != "choose":
                fixed |= set(_definite_ids(r, scene))
    moved_ids: list[tuple[int, ...]] = []
    used = set(fixed)
    for k, d in enumerate(drafts):
        if d.rest:
            moved_ids.append(())
            continue
        if not d.moved:
            raise ParseError(f"'{d.clause}' does not say which objects to move.",
                             remedy="Name the objects, e.g. 'put the red block left of the bowl'.")
        ids: list[int] = []
        for r in d.moved:
            if r.mode == "choose":
                pick = _choose(r, prefer_not=used | set(ids))
                notes[k].append(f"'{r.words}' -> chose {_labels(scene, pick)} (any {r.count} of "
                                f"{list(r.candidates)} would do; chose deterministically: lowest ids not "
                                f"named elsewhere)")
                used |= set(pick)
            else:
                pick = _definite_ids(r, scene)
            notes[k].extend(r.notes)
            ids.extend(i for i in pick if i not in ids)
        moved_ids.append(tuple(ids))
    all_moved = {i for k, ids in enumerate(moved_ids) if drafts[k].pattern != "keep" for i in ids}
    named = {i for ids in moved_ids for i in ids}  # moved or kept by another goal (anchors stay: kept)
    named |= {i for d in drafts if d.pair_tower and d.anchor is not None and d.anchor.mode != "choose"
              for i in _definite_ids(d.anchor, scene)}  # the bottom of "A on B" is in the tower, not kept
    for k, d in enumerate(drafts):
        if d.rest:
            moved_ids[k] = tuple(i for i in scene.ids if i not in named)
            notes[k].append(f"'anything else': every object no other goal moves or keeps: {list(moved_ids[k])}")
            if not moved_ids[k]:
                raise ParseError(f"'{d.clause}': every object is already named by another goal, so nothing "
                                 "else is left to keep in place.", remedy="Drop 'anything else'.")
    goals: list[Goal] = []
    evidence: list[GoalEvidence] = []
    for k, d in enumerate(drafts):
        ids = moved_ids[k]
        anchor = None
        anchors: tuple[int, ...] = ()
        pool = tuple(i for i in d.anchor.candidates if i not in ids) if d.anchor is not None else ()
        if d.anchor is not None and d.anchor.mode == "choose" and (d.anchor.count or 1) == 1 \
                and not d.pair_tower and len(pool) > 1:
            anchors = pool  # "behind one block": any of them; the planner chooses (lgmcts.planner.anchors)
            notes[k].append(f"'{d.anchor.words}' -> any of {_labels(scene, pool)} (the planner chooses the anchor "
                            f"that lets it finish)")
        elif d.anchor is not None:
            anchor = _anchor(d.anchor, ids, all_moved, scene, notes[k], d.relation)
            if set(ids) != {anchor}:  # alone, it is the refusal below: nothing left to move
                _refuse_named_anchor(d, anchor, scene)
            if anchor in ids and d.anchor.mode == "the" and not d.pair_tower and len(ids) > 1:
                _refuse_group_anchor(d, anchor, ids, scene)
            if anchor in ids:
                ids = tuple(i for i in ids if i != anchor)
                notes[k].append(f"the anchor {anchor} is not moved by this goal (removed from its objects)")
            if not ids:
                raise ParseError(f"'{d.clause}': nothing is left to move once the reference object {anchor} "
                                 f"is taken out (an object cannot be placed relative to itself).",
                                 remedy="Name other objects to move than the reference.")
        if d.inherited:
            notes[k].append(f"'{d.clause}' names no objects to move: it moves those of the clause before")
        if d.pair_tower and d.pair_under:
            goal = Goal("tower", (*ids, anchor))
            notes[k].append(f"tower bottom to top: {list(ids)} (under), then {anchor}")
        elif d.pair_tower:
            goal = Goal("tower", (anchor, *ids))
            notes[k].append(f"tower bottom to top: {anchor} (the object below), then {list(ids)}")
        elif d.pattern == "tower" and d.ordered:
            goal = Goal("tower", tuple(ids))
            notes[k].append(f"tower bottom to top as the order words say: {list(ids)}")
        elif d.pattern == "spatial":
            goal = Goal("spatial", tuple(sorted(ids)), d.relation, anchor, anchors)
        elif d.pattern == "tower" and len(d.moved) > 1 and all(len(_definite_ids(r, scene)) == 1 for r in d.moved
                                                               if r.mode != "choose"):
            goal = Goal("tower", tuple(ids))  # "stack C, B and A": one by one, the first named at the bottom
            notes[k].append(f"tower bottom to top in the order the objects are named: {list(ids)}")
        else:
            goal = Goal(d.pattern, tuple(sorted(ids)))
            if d.pattern == "tower" and len(ids) > 1:
                notes[k].append("tower bottom to top in id order (the instruction gives no order)")
        goals.append(goal)
        object_words = " + ".join(r.words for r in d.moved) or ("anything else" if d.rest else "")
        if d.pair_tower:
            object_words = f"{object_words} on {d.anchor.words}"
        evidence.append(GoalEvidence(k, d.clause, goal.pattern, d.pattern_words, d.match, object_words,
                                     goal.objects, goal.relation, d.relation_words, goal.anchor,
                                     d.anchor.words if d.anchor is not None and not d.pair_tower else "",
                                     tuple(dict.fromkeys(notes[k]))))
    goals, evidence = _merge_chained_towers(goals, evidence)
    goals, evidence = _merge_relation_pairs(goals, evidence)
    _refuse_shared_arrangements(goals, scene)
    _refuse_relations_inside_towers(goals, scene)
    gs = GoalSet(tuple(goals))
    try:
        validate_goals(gs, scene)
    except GoalError as exc:
        raise ParseError(f"the instruction gives goals that do not fit the scene: {exc.message}",
                         remedy=exc.remedy or "Name more objects or another pattern.") from None
    return ParseResult(gs, tuple(evidence), "offline")


_ARRANGEMENTS = ("line", "circle", "rectangle")
_SIDES = frozenset(("left", "right", "front", "behind"))


def _refuse_relations_inside_towers(goals: list[Goal], scene: Scene) -> None:
    """"Stack the cups and put the red cup left of the white cup": two objects of one tower stand one on
    the other, never side by side; a left/right/front/behind relation between them is a contradiction."""
    for a, t in enumerate(goals):
        if t.pattern != "tower":
            continue
        members = set(t.objects)
        for b, g in enumerate(goals):
            if g.pattern != "spatial" or not (set(g.relation) & _SIDES):
                continue
            refs = {g.anchor} if g.anchor is not None else set()
            refs |= set(getattr(g, "anchors", ()) or ())
            moved = sorted(set(g.objects) & members)
            inside = sorted(refs & members)
            if moved and inside:
                raise ParseError(f"the instruction stacks {_labels(scene, sorted(members))} (goal #{a + 1}, a tower) "
                                 f"but puts {_labels(scene, moved)} {'/'.join(g.relation)} of "
                                 f"{_labels(scene, inside)} (goal #{b + 1}); objects of one tower stand on each other, "
                                 f"never side by side.",
                                 remedy="Take the objects of the relation out of the tower, or give the tower's order "
                                        "with on top / at the bottom instead.")


def _refuse_shared_arrangements(goals: list[Goal], scene: Scene) -> None:
    """An object in two arrangements ("the cups in a line and the cups in a circle") cannot be in both."""
    for a in range(len(goals)):
        for b in range(a + 1, len(goals)):
            ga, gb = goals[a], goals[b]
            if ga.pattern in _ARRANGEMENTS and gb.pattern in _ARRANGEMENTS and ga != gb:  # a repeat is harmless
                shared = sorted(set(ga.objects) & set(gb.objects))
                if shared:
                    raise ParseError(f"the instruction puts {_labels(scene, shared)} both in a {ga.pattern} (goal #{a + 1}) "
                                     f"and in a {gb.pattern} (goal #{b + 1}); an object can be in one arrangement.",
                                     remedy="Give each arrangement its own objects.")


def _merge_chained_towers(goals: list[Goal], evidence: list[GoalEvidence]):
    """Towers that chain ("B on A, and C on B": the top of one is the bottom of the next) are one tower."""
    merged = True
    while merged:
        merged = False
        for i, a in enumerate(goals):
            for j, b in enumerate(goals):
                if i == j or a.pattern != "tower" or b.pattern != "tower" or a.objects[-1] != b.objects[0] \
                        or set(a.objects) & set(b.objects[1:]):
                    continue
                goals[i] = Goal("tower", a.objects + b.objects[1:])
                ea, eb = evidence[i], evidence[j]
                evidence[i] = replace(ea, objects=goals[i].objects, object_words=f"{ea.object_words} + {eb.object_words}",
                                      notes=ea.notes + eb.notes + (f"towers {list(a.objects)} and {list(b.objects)} "
                                                                   f"chain: one tower {list(goals[i].objects)}",))
                del goals[j], evidence[j]
                merged = True
                break
            if merged:
                break
    evidence = [replace(e, goal_index=k) for k, e in enumerate(evidence)]
    return goals, evidence


_LATERAL, _DEPTH = ("left", "right"), ("front", "behind")


def _merge_relation_pairs(goals: list[Goal], evidence: list[GoalEvidence]):
    """Two relations of the same objects to the same anchor, one lateral and one in depth ("in front
    of the heart and to the left of it"), are one diagonal goal: each alone asks for the sector straight
    in front or straight to the left, which no position satisfies at once."""
    k = 0
    while k < len(goals):
        a = goals[k]
        for j in range(k + 1, len(goals)):
            b = goals[j]
            if a.pattern != "spatial" or b.pattern != "spatial" or set(a.objects) != set(b.objects) \
                    or (a.anchor, a.anchors) != (b.anchor, b.anchors) or len(a.relation) + len(b.relation) != 2:
                continue
            both = set(a.relation) | set(b.relation)
            lateral, depth = both & set(_LATERAL), both & set(_DEPTH)
            if len(lateral) != 1 or len(depth) != 1:
                continue
            relation = (lateral.pop(), depth.pop())
            goals[k] = Goal("spatial", a.objects, relation, a.anchor, a.anchors)
            ea, eb = evidence[k], evidence[j]
            evidence[k] = replace(ea, relation=relation, relation_words=f"{ea.relation_words} + {eb.relation_words}",
                                  notes=ea.notes + eb.notes + (f"{a.relation[0]} and {b.relation[0]} of the same "
                                                               f"anchor: one goal, {' and '.join(relation)}",))
            del goals[j], evidence[j]
            break  # goal k changed: look at it again
        else:
            k += 1
    evidence = [replace(e, goal_index=i) for i, e in enumerate(evidence)]
    return goals, evidence


def _refuse_named_anchor(d: Draft, anchor: int, scene: Scene) -> None:
    """"Put the blue cup and the banana behind the blue cup": the anchor is named on its own among the
    moved objects, which no reading makes sense of (dropping it from them, as for a group word that
    includes it, "all the cups behind the blue cup", would act on a sentence the user did not say)."""
    named = next((r for r in d.moved if r.mode == "the" and r.count == 1 and r.candidates == (anchor,)), None)
    if named is None:
        return
    what = "on" if d.pair_tower and not d.pair_under else "under" if d.pair_tower else "/".join(d.relation)
    raise ParseError(f"'{d.clause}': '{named.words}' ({_labels(scene, [anchor])}) is among the objects to move and "
                     f"is also the reference object; it cannot be placed relative to itself ({what}).",
                     remedy=f"Take '{named.words}' out of the objects to move, or name another reference object.")


def _refuse_group_anchor(d: Draft, anchor: int, ids: tuple[int, ...], scene: Scene) -> None:
    """"Put the mugs in front of the red mug": the objects to move include the reference object through
    a group word. Reading it as "the other mugs" guesses at a sentence the user did not write (blind
    testers label it a refusal), so the parser names that reading and asks for it instead."""
    others = [i for i in ids if i != anchor]
    what = "/".join(d.relation)
    raise ParseError(f"'{d.clause}': the objects to move ({_labels(scene, ids)}) include the reference object "
                     f"{_labels(scene, [anchor])}, which cannot be placed relative to itself ({what}). "
                     f"Readings considered: the others ({_labels(scene, others)}) {what} of it; or a slip.",
                     remedy="Say which to move, e.g. 'all ... except the ... one', or name the objects to move.")


def _labels(scene: Scene, ids) -> str:
    return ", ".join(scene.obj(i).describe() for i in ids)


def _definite_ids(r: ObjectRef, scene: Scene) -> tuple[int, ...]:
    if not r.candidates:
        raise ParseError(f"no object in the scene is '{r.words}'.",
                         remedy=f"The scene has: {scene.describe() or 'no objects'}.")
    if r.mode == "the" and r.count is not None and len(r.candidates) != r.count:
        if len(r.candidates) < r.count:
            raise ParseError(f"'{r.words}' asks for {r.count} objects but the scene has only "
                             f"{len(r.candidates)}: {list(r.candidates)}.", remedy="Check the number.")
        raise ParseError(f"'{r.words}' is ambiguous: it could be any of {_labels(scene, r.candidates)}.",
                         remedy="Add a colour, use an id ('object 3'), say 'all ...', or say 'one ...' "
                                "to let the parser choose.")
    return r.candidates


def _choose(r: ObjectRef, *, prefer_not: set[int]) -> tuple[int, ...]:
    n = r.count or 1
    if len(r.candidates) < n:
        raise ParseError(f"'{r.words}' asks for {n} objects but the scene has only {len(r.candidates)} "
                         f"such: {list(r.candidates)}.", remedy="Ask for fewer objects.")
    order = sorted(r.candidates, key=lambda i: (i in prefer_not, i))
    return tuple(sorted(order[:n]))


def _room_m(scene: Scene, obj_id: int, relation: tuple[str, ...]) -> float:
    """Table (m) between the object's footprint and the workspace edge in the relation's direction(s)."""
    p, ws = scene.pose(obj_id), scene.workspace
    beyond = {"left": ws.y[1] - p.y, "right": p.y - ws.y[0], "front": p.x - ws.x[0], "behind": ws.x[1] - p.x}
    return min(beyond[r] for r in relation) - scene.obj(obj_id).radius if relation else float("inf")


def _anchor(r: ObjectRef, moved: tuple[int, ...], all_moved: set[int], scene: Scene, notes: list[str],
            relation: tuple[str, ...] = ()) -> int:
    if r.mode == "choose":
        if (r.count or 1) != 1:
            raise ParseError(f"'{r.words}' names {r.count} reference objects; a relation has one.",
                             remedy="Say 'one ...' or name a single object.")
        if not r.candidates:
            raise ParseError(f"no object in the scene is '{r.words}'.",
                             remedy=f"The scene has: {scene.describe() or 'no objects'}.")
        pool = [i for i in r.candidates if i not in moved] or list(r.candidates)

        need = 2.0 * max((scene.obj(i).radius for i in moved), default=0.0) + ANCHOR_ROOM_MARGIN_M

        def cramped(i: int) -> bool:  # known to stand by the edge (objects other goals move: unknown)
            return i not in all_moved and _room_m(scene, i, relation) < need

        best = min(pool, key=lambda i: (i in all_moved, cramped(i), i))
        if best in all_moved:
            why = "lowest id not moved by this goal (every candidate is moved by some goal)"
        elif cramped(best):
            why = f"lowest id not moved by any goal (none has {need:.2f} m of table in that direction)"
        else:
            why = f"lowest id not moved by any goal with {need:.2f} m of table in that direction"
        notes.append(f"'{r.words}' -> chose {_labels(scene, [best])} (the planner may use any of "
                     f"{list(r.candidates)}; chose deterministically: {why})")
        return best
    ids = _definite_ids(r, scene)
    if len(ids) != 1:
        raise ParseError(f"the reference object '{r.words}' is {len(ids)} objects ({list(ids)}); a relation "
                         f"needs one.", remedy=f"Say 'one {r.words.split()[-1]}' or name a single object.")
    return ids[0]
