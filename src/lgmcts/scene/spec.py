"""The pydantic models of the ``lgmcts.scene/1`` format: its definition.

:func:`lgmcts.scene.io.scene_from_dict` reads ordinary files on a plain path and validates
with these models only when that path declines a document (to name the field that is
wrong), and :func:`~lgmcts.scene.io.scene_json_schema` prints their JSON Schema; so the
command line imports pydantic only for a bad file or ``lgmcts schema``.

>>> SceneSpec.model_validate({"format": "lgmcts.scene/1", "workspace": {"x": [0.3, 0.7], "y": [-0.4, 0.4]},
...                          "objects": []}).workspace.x
[0.3, 0.7]
"""

from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field

PositiveLength = Annotated[float, Field(gt=0, description="metres, > 0")]


class _Strict(BaseModel):
    # strict: ids and numbers are JSON numbers, never strings ("0") or booleans; no NaN or Infinity
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


class BoxSpec(_Strict):
    type: Literal["box"]
    size: Annotated[list[PositiveLength], Field(min_length=3, max_length=3, description="full extents x, y, z (m)")]


class CylinderSpec(_Strict):
    type: Literal["cylinder"]
    radius: PositiveLength
    height: PositiveLength


class PrismSpec(_Strict):
    type: Literal["prism"]
    polygon: Annotated[
        list[Annotated[list[float], Field(min_length=2, max_length=2)]],
        Field(min_length=3, description="footprint in the object frame (m), counter-clockwise or clockwise "
                                        "(clockwise is reversed on load)"),
    ]
    height: PositiveLength


ShapeSpec = Annotated[Union[BoxSpec, CylinderSpec, PrismSpec], Field(discriminator="type")]


class ObjectSpec(_Strict):
    id: Annotated[int, Field(ge=0)]
    name: str
    color: str = ""
    shape: ShapeSpec
    pose: Annotated[list[float], Field(min_length=3, max_length=3, description="[x (m), y (m), yaw (rad)]")]
    on: Annotated[int, Field(ge=0)] | None = None


class WorkspaceSpec(_Strict):
    x: Annotated[list[float], Field(min_length=2, max_length=2)]
    y: Annotated[list[float], Field(min_length=2, max_length=2)]


class SceneSpec(_Strict):
    """JSON document of format ``lgmcts.scene/1``."""

    format: Literal["lgmcts.scene/1"]
    workspace: WorkspaceSpec
    objects: list[ObjectSpec]
