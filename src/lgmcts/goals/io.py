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
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from lgmcts.jsonfile import read_json_file
from lgmcts.errors import GoalError
from lgmcts.goals.model import Goal, GoalSet
from lgmcts.outputs import write_atomic
from lgmcts.scene import limits

GOAL_FORMAT = "lgmcts.goal/1"


# strict: ids are JSON integers, never strings ("0") or booleans -- the rule of every lgmcts file
_STRICT = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


class GoalSpec(BaseModel):
    model_config = _STRICT

    pattern: Annotated[str, Field(min_length=1, max_length=limits.MAX_NAME_CHARS,
                                  description="pattern name: line, circle, rectangle, tower, spatial, ...")]
    objects: Annotated[list[Annotated[int, Field(ge=0)]], Field(min_length=1, max_length=limits.MAX_OBJECTS,
                                                                description="object ids; tower: bottom to top")]
    relation: Annotated[
        list[Annotated[str, Field(pattern="^(left|right|front|behind)$")]] | None,
        Field(min_length=1, max_length=2, description="spatial only: one or two of left, right, front, behind"),
    ] = None
    anchor: Annotated[int | None, Field(ge=0, description="spatial only: id of the reference object")] = None
    anchors: Annotated[
        list[Annotated[int, Field(ge=0)]] | None,
        Field(min_length=1, description="spatial only, instead of 'anchor': ids of which any one will do as the "
                                        "reference object (the planner chooses)"),
    ] = None


class GoalFileSpec(BaseModel):
    """JSON document of format ``lgmcts.goal/1``."""

    model_config = _STRICT

    format: Annotated[str, Field(pattern="^lgmcts\\.goal/1$")] = GOAL_FORMAT
    goals: Annotated[list[GoalSpec], Field(min_length=1, max_length=limits.MAX_GOALS)]


def goal_json_schema(patterns: list[str] | None = None) -> dict:
    """The JSON Schema of ``lgmcts.goal/1``.

    Args:
        patterns: if given, restrict ``pattern`` to these names (for LLM structured output).
    """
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
    try:
        spec = GoalFileSpec.model_validate(raw)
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
