"""The ``lgmcts.scene/1`` file format: load, save, JSON Schema.

Loading validates everything and never half-succeeds: it returns a full :class:`Scene` or
raises one :class:`SceneError` naming the file, the object and the field, with a remedy.

>>> d = {"format": "lgmcts.scene/1", "workspace": {"x": [0.3, 0.7], "y": [-0.4, 0.4]},
...      "objects": [{"id": 0, "name": "block", "color": "red",
...                   "shape": {"type": "box", "size": [0.05, 0.05, 0.05]},
...                   "pose": [0.45, 0.1, 0.0]}]}
>>> scene_from_dict(d).obj(0).describe()
'red block (id 0)'
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError
from shapely.geometry import Point

from lgmcts.jsonfile import read_json_file
from lgmcts.errors import SceneError
from lgmcts.scene.geometry import find_overlaps, footprint_inside
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Box, Cylinder, Prism, is_valid_polygon

SCENE_FORMAT = "lgmcts.scene/1"

PositiveLength = Annotated[float, Field(gt=0, description="metres, > 0")]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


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
        Field(min_length=3, description="footprint in the object frame, counter-clockwise (m)"),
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


def scene_json_schema() -> dict:
    """The JSON Schema of ``lgmcts.scene/1`` (printed by ``lgmcts schema scene``)."""
    schema = SceneSpec.model_json_schema()
    schema["$id"] = "https://lgmcts.dev/schema/scene-1.json"
    schema["title"] = "lgmcts.scene/1"
    return schema


def _where(source: str | None) -> str:
    return f"{source}: " if source else ""


def _describe_loc(raw: dict, loc: tuple) -> str:
    """Turn a pydantic error location into "object 2 (block), field shape.size"."""
    if len(loc) >= 2 and loc[0] == "objects" and isinstance(loc[1], int):
        idx = loc[1]
        label = f"object #{idx}"
        try:
            o = raw["objects"][idx]
            label = f"object {o.get('id', '?')} ({o.get('name', '?')})"
        except (KeyError, IndexError, TypeError, AttributeError):
            pass
        rest = [str(p) for p in loc[2:] if p not in ("box", "cylinder", "prism")]
        return f"{label}, field '{'.'.join(rest) or '(object)'}'"
    return f"field '{'.'.join(str(p) for p in loc)}'"


def _shape_from_spec(spec) -> Box | Cylinder | Prism:
    if isinstance(spec, BoxSpec):
        return Box(tuple(float(v) for v in spec.size))
    if isinstance(spec, CylinderSpec):
        return Cylinder(float(spec.radius), float(spec.height))
    return Prism(tuple((float(x), float(y)) for x, y in spec.polygon), float(spec.height))


def scene_from_dict(raw, *, source: str | None = None, check_overlaps: bool = True) -> Scene:
    """Build a validated :class:`Scene` from the parsed JSON of a ``lgmcts.scene/1`` file.

    Args:
        raw: the decoded JSON document.
        source: file name used in error messages.
        check_overlaps: reject overlapping footprints of objects on the table.

    Raises:
        SceneError: on any problem, naming the object and field.
    """
    w = _where(source)
    if not isinstance(raw, dict):
        raise SceneError(f"{w}the scene must be a JSON object, got {type(raw).__name__}.",
                         remedy='Start the file with {"format": "lgmcts.scene/1", ...}.')
    if raw.get("format") != SCENE_FORMAT:
        raise SceneError(f"{w}field 'format' is {raw.get('format')!r}, expected {SCENE_FORMAT!r}.",
                         remedy=f'Add "format": "{SCENE_FORMAT}" at the top level.')
    try:
        spec = SceneSpec.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        where = _describe_loc(raw, tuple(err["loc"]))
        msg = err["msg"]
        remedy = "See `lgmcts schema scene` for the expected fields."
        if err["type"] == "union_tag_invalid" or "tag" in err["type"]:
            remedy = "Use a shape type of 'box', 'cylinder' or 'prism'."
        raise SceneError(f"{w}{where}: {msg} (got {err.get('input')!r}).", remedy=remedy) from None

    ws = Workspace(tuple(spec.workspace.x), tuple(spec.workspace.y))
    if not (ws.x[0] < ws.x[1] and ws.y[0] < ws.y[1]):
        raise SceneError(f"{w}workspace bounds {spec.workspace.x}, {spec.workspace.y} are empty.",
                         remedy="Give each axis as [low, high] with low < high (m).")

    objects: list[SceneObject] = []
    seen: dict[int, str] = {}
    for o in spec.objects:
        label = f"object {o.id} ({o.name})"
        if o.id in seen:
            raise SceneError(f"{w}{label}: id {o.id} is already used by another object ({seen[o.id]}).",
                             remedy="Give every object a unique non-negative integer id.")
        seen[o.id] = o.name
        if not all(math.isfinite(v) for v in o.pose):
            raise SceneError(f"{w}{label}, field 'pose': {o.pose} is not finite.",
                             remedy="Give pose as [x, y, yaw] in metres and radians.")
        if isinstance(o.shape, PrismSpec) and not is_valid_polygon(o.shape.polygon):
            raise SceneError(f"{w}{label}, field 'shape.polygon': the polygon is self-intersecting or has no area.",
                             remedy="List the footprint corners once each, counter-clockwise, without crossings.")
        objects.append(SceneObject(o.id, o.name, o.color, _shape_from_spec(o.shape), Pose2D.from_list(o.pose), o.on))

    by_id = {o.id: o for o in objects}
    for o in objects:
        if o.on is None:
            continue
        if o.on not in by_id:
            raise SceneError(f"{w}object {o.id} ({o.name}), field 'on': object {o.on} does not exist.",
                             remedy=f"Name one of the ids {sorted(by_id)} or remove 'on' to put it on the table.")
        if o.on == o.id:
            raise SceneError(f"{w}object {o.id} ({o.name}), field 'on': an object cannot rest on itself.",
                             remedy="Remove 'on' or name another object.")
    for o in objects:  # cycles in the support relation
        chain = [o.id]
        cur = o
        while cur.on is not None:
            if cur.on in chain:
                cycle = " -> ".join(str(i) for i in chain + [cur.on])
                raise SceneError(f"{w}object {o.id} ({o.name}), field 'on': the support relation forms a cycle {cycle}.",
                                 remedy="Make the bottom object of every stack rest on the table (no 'on').")
            chain.append(cur.on)
            cur = by_id[cur.on]
    for o in objects:
        if not footprint_inside(ws, o.footprint):
            raise SceneError(f"{w}object {o.id} ({o.name}), field 'pose': footprint at {o.pose.as_list()} "
                             f"leaves the workspace x {list(ws.x)}, y {list(ws.y)}.",
                             remedy="Move the object inside the workspace or enlarge the workspace.")
        if o.on is not None and not by_id[o.on].footprint.buffer(1e-6).contains(Point(o.pose.x, o.pose.y)):
            raise SceneError(f"{w}object {o.id} ({o.name}), field 'pose': its centre is not above its support, "
                             f"object {o.on}.", remedy="Place a stacked object's centre over the object it rests on.")

    scene = Scene(ws, tuple(objects))
    if check_overlaps:
        for a, b, area in find_overlaps(scene):
            oa, ob = scene.obj(a), scene.obj(b)
            if oa.on is None and ob.on is None:
                raise SceneError(f"{w}object {a} ({oa.name}) and object {b} ({ob.name}) overlap by "
                                 f"{area * 1e6:.1f} mm^2 on the table.",
                                 remedy="Move one of them, or set 'on' if one rests on the other.")
    return scene


def scene_to_dict(scene: Scene) -> dict:
    """The ``lgmcts.scene/1`` JSON document of ``scene`` (round-trips through scene_from_dict)."""
    objs = []
    for o in scene.objects:
        d = {"id": o.id, "name": o.name, "color": o.color, "shape": o.shape.to_dict(), "pose": o.pose.as_list()}
        if o.on is not None:
            d["on"] = o.on
        objs.append(d)
    return {"format": SCENE_FORMAT,
            "workspace": {"x": list(scene.workspace.x), "y": list(scene.workspace.y)},
            "objects": objs}


def load_scene(path: str | Path) -> Scene:
    """Load and validate a ``lgmcts.scene/1`` file.

    Raises:
        SceneError: missing file, invalid JSON, or any validation problem.
    """
    raw = read_json_file(path, SceneError, "scene", schema_hint="lgmcts schema scene")
    return scene_from_dict(raw, source=str(path))


def save_scene(scene: Scene, path: str | Path) -> None:
    """Write ``scene`` as a ``lgmcts.scene/1`` file (pretty-printed JSON)."""
    Path(path).write_text(json.dumps(scene_to_dict(scene), indent=1) + "\n", encoding="utf-8")
