"""The pydantic models of the ``lgmcts.goal/1`` format: its definition.

:func:`lgmcts.goals.io.goals_from_dict` reads ordinary files on a plain path and validates
with these models only when that path declines a document (to name the field that is
wrong), and :func:`~lgmcts.goals.io.goal_json_schema` prints their JSON Schema (also the
structured-output schema given to LLMs).

>>> GoalFileSpec.model_validate({"goals": [{"pattern": "line", "objects": [0, 1]}]}).goals[0].objects
[0, 1]
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from lgmcts.goals.io import GOAL_FORMAT
from lgmcts.scene import limits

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
