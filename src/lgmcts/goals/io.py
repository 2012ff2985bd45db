"""The ``lgmcts.goal/1`` file format: load, save, JSON Schema.

Structural validation happens here; validation against a scene and the pattern registry
is :func:`lgmcts.patterns.validate.validate_goals`.

>>> gs = goals_from_dict({"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": [0, 1]}]})
>>> gs.goals[0].objects
(0, 1)
"""

from __future__ import annotations

import json
from pathlib import Path
from types import SimpleNamespace

from lgmcts.jsonfile import read_json_file
from lgmcts.errors import GoalError
from lgmcts.goals.model import Goal, GoalSet
from lgmcts.outputs import write_atomic
from lgmcts.scene import limits

GOAL_FORMAT = "lgmcts.goal/1"
_GOAL_FIELDS = {"pattern", "objects", "relation", "anchor", "anchors"}
_RELATIONS = frozenset(("left", "right", "front", "behind"))


def goal_json_schema(patterns: list[str] | None = None) -> dict:
    """The JSON Schema of ``lgmcts.goal/1``.

    Args:
        patterns: if given, restrict ``pattern`` to these names (for LLM structured output).
    """
    from lgmcts.goals.spec import GoalFileSpec  # deferred: pydantic (~0.1 s) only for schemas and bad files

    schema = GoalFileSpec.model_json_schema()
    schema["title"] = "lgmcts.goal/1"
    if patterns:
        schema["$defs"]["GoalSpec"]["properties"]["pattern"]["enum"] = list(patterns)
    return schema


def goals_from_dict(raw, *, source: str | None = None) -> GoalSet:
    """Build a :class:`GoalSet` from decoded JSON; raises :class:`GoalError` naming the field."""
    w = f"{source}: " if source else ""
    if not isinstance(raw, dict):
        raise GoalError(f"{w}the goal file must be a JSON object, got {type(raw).__name__}.",
                        remedy='Start it with {"format": "lgmcts.goal/1", "goals": [...]}.')
    if raw.get("format", GOAL_FORMAT) != GOAL_FORMAT:
        raise GoalError(f"{w}field 'format' is {raw.get('format')!r}, expected {GOAL_FORMAT!r}.",
                        remedy=f'Set "format": "{GOAL_FORMAT}".')
    spec = _plain_spec(raw) or _model_spec(raw, w)
    for k, g in enumerate(spec.goals):
        if g.anchor is not None and g.anchors:
            raise GoalError(f"{w}goal #{k + 1} gives both 'anchor' and 'anchors'.",
                            remedy="Give 'anchor' for one reference object, or 'anchors' for a choice among several.")
    goals = tuple(
        Goal(g.pattern.strip().lower(), tuple(g.objects), tuple(g.relation or ()), g.anchor,
             tuple(dict.fromkeys(g.anchors or ())))
        for g in spec.goals
    )
    return GoalSet(goals)


def _ids(v, *, max_items: int | None = None) -> bool:
    return (type(v) is list and 1 <= len(v) <= (max_items or len(v))
            and all(type(i) is int and 0 <= i <= 2**53 for i in v))


def _plain_spec(raw: dict):
    """The document as :class:`~lgmcts.goals.spec.GoalFileSpec` would read it, for documents
    that plainly satisfy it, else None. It may decline a valid document (the models then
    decide) but never accepts one they reject (tests/goals/test_goals_plain_spec.py)."""
    goals = raw.get("goals")
    if (not set(raw) <= {"format", "goals"} or raw.get("format", GOAL_FORMAT) != GOAL_FORMAT or type(goals) is not list
            or not 1 <= len(goals) <= limits.MAX_GOALS):
        return None
    out = []
    for g in goals:
        if type(g) is not dict or not {"pattern", "objects"} <= set(g) <= _GOAL_FIELDS:
            return None
        pattern, relation, anchor, anchors = g["pattern"], g.get("relation"), g.get("anchor"), g.get("anchors")
        if (type(pattern) is not str or not 1 <= len(pattern) <= limits.MAX_NAME_CHARS
                or not _ids(g["objects"], max_items=limits.MAX_OBJECTS)
                or not (relation is None or (type(relation) is list and 1 <= len(relation) <= 2
                                             and all(type(r) is str and r in _RELATIONS for r in relation)))
                or not (anchor is None or (type(anchor) is int and 0 <= anchor <= 2**53))
                or not (anchors is None or _ids(anchors))):
            return None
        out.append(SimpleNamespace(pattern=pattern, objects=list(g["objects"]), relation=relation, anchor=anchor,
                                   anchors=anchors))
    return SimpleNamespace(format=GOAL_FORMAT, goals=out)


def _model_spec(raw: dict, w: str):
    """The document validated by :class:`~lgmcts.goals.spec.GoalFileSpec`; raises GoalError naming the field."""
    from pydantic import ValidationError  # deferred: pydantic (~0.1 s) only for documents _plain_spec declines

    from lgmcts.goals.spec import GoalFileSpec

    try:
        return GoalFileSpec.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = list(err["loc"])
        where = f"field '{'.'.join(str(p) for p in loc)}'"
        if len(loc) >= 2 and loc[0] == "goals" and isinstance(loc[1], int):
            where = f"goal #{loc[1] + 1}, field '{'.'.join(str(p) for p in loc[2:]) or '(goal)'}'"
        got = repr(err.get("input"))
        got = got if len(got) <= 80 else got[:77] + "..."
        remedy = "See `lgmcts schema goal` for the expected fields."
        if err["type"] == "int_type":
            remedy = "Write object ids as JSON integers (0, not \"0\")."
        raise GoalError(f"{w}{where}: {err['msg']} (got {got}).", remedy=remedy) from None


def goals_to_dict(goals: GoalSet) -> dict:
    """The ``lgmcts.goal/1`` JSON document (round-trips through goals_from_dict)."""
    return {"format": GOAL_FORMAT, "goals": [g.to_dict() for g in goals.goals]}


def load_goals(path: str | Path) -> GoalSet:
    """Load a ``lgmcts.goal/1`` file (structure only; see validate_goals for the scene)."""
    raw = read_json_file(path, GoalError, "goal", schema_hint="lgmcts schema goal")
    return goals_from_dict(raw, source=str(path))


def save_goals(goals: GoalSet, path: str | Path) -> None:
    """Write ``goals`` as a ``lgmcts.goal/1`` file, atomically (see :mod:`lgmcts.outputs`)."""
    write_atomic(path, json.dumps(goals_to_dict(goals), indent=1) + "\n")
