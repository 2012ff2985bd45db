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
from types import SimpleNamespace

from shapely.geometry import Point

from lgmcts.jsonfile import read_json_file
from lgmcts.errors import SceneError
from lgmcts.outputs import write_atomic
from lgmcts.scene import limits
from lgmcts.scene.geometry import find_overlaps, footprint_inside
from lgmcts.scene.model import Scene, SceneObject, Workspace
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Box, Cylinder, Prism, is_valid_polygon

SCENE_FORMAT = "lgmcts.scene/1"
_SHAPE_FIELDS = {"box": ("size",), "cylinder": ("radius", "height"), "prism": ("polygon", "height")}
_OBJECT_FIELDS = {"id", "name", "color", "shape", "pose", "on"}

def scene_json_schema() -> dict:
    """The JSON Schema of ``lgmcts.scene/1`` (printed by ``lgmcts schema scene``)."""
    from lgmcts.scene.spec import SceneSpec  # deferred: pydantic (~0.1 s) only for `lgmcts schema` and bad files

    schema = SceneSpec.model_json_schema()
    schema["$id"] = "https://lgmcts.dev/schema/scene-1.json"
    schema["title"] = "lgmcts.scene/1"
    return schema


def _number(v) -> bool:
    """A finite JSON number (not a boolean): what the strict models take for a float."""
    return (type(v) is float and math.isfinite(v)) or (type(v) is int and abs(v) <= 2**53)


def _numbers(v, n: int) -> bool:
    return type(v) is list and len(v) == n and all(map(_number, v))


def _id(v) -> bool:
    return type(v) is int and 0 <= v <= 2**53


def _plain_shape(d):
    if (type(d) is not dict or type(d.get("type")) is not str or d["type"] not in _SHAPE_FIELDS
            or set(d) != {"type", *_SHAPE_FIELDS[d["type"]]}):
        return None
    kind = d["type"]
    if kind == "box":
        ok = _numbers(d["size"], 3) and min(d["size"]) > 0
        return SimpleNamespace(type=kind, size=[float(v) for v in d["size"]]) if ok else None
    if not (_number(d["height"]) and d["height"] > 0):
        return None
    if kind == "cylinder":
        ok = _number(d["radius"]) and d["radius"] > 0
        return SimpleNamespace(type=kind, radius=float(d["radius"]), height=float(d["height"])) if ok else None
    poly = d["polygon"]
    if type(poly) is not list or len(poly) < 3 or not all(_numbers(p, 2) for p in poly):
        return None
    return SimpleNamespace(type=kind, polygon=[[float(x), float(y)] for x, y in poly], height=float(d["height"]))


def _plain_spec(raw: dict):
    """The document as :class:`~lgmcts.scene.spec.SceneSpec` would read it, for documents that
    plainly satisfy it (every field present, of its type and range; nothing extra), else None.

    It may decline a valid document (the models then decide) but never accepts one they
    reject, nor reads a field differently (tests/scene/test_scene_plain_spec.py checks both).
    """
    ws, objs = raw.get("workspace"), raw.get("objects")
    if (set(raw) != {"format", "workspace", "objects"} or raw["format"] != SCENE_FORMAT or type(ws) is not dict
            or set(ws) != {"x", "y"} or not (_numbers(ws["x"], 2) and _numbers(ws["y"], 2))
            or type(objs) is not list):
        return None
    objects = []
    for o in objs:
        if type(o) is not dict or not {"id", "name", "shape", "pose"} <= set(o) <= _OBJECT_FIELDS:
            return None
        shape, on, color = _plain_shape(o["shape"]), o.get("on"), o.get("color", "")
        if (shape is None or not _id(o["id"]) or type(o["name"]) is not str or type(color) is not str
                or not _numbers(o["pose"], 3) or not (on is None or _id(on))):
            return None
        objects.append(SimpleNamespace(id=o["id"], name=o["name"], color=color, shape=shape,
                                       pose=[float(v) for v in o["pose"]], on=on))
    workspace = SimpleNamespace(x=[float(v) for v in ws["x"]], y=[float(v) for v in ws["y"]])
    return SimpleNamespace(format=SCENE_FORMAT, workspace=workspace, objects=objects)


def _model_spec(raw: dict, w: str):
    """The document validated by :class:`~lgmcts.scene.spec.SceneSpec`; raises SceneError naming the field."""
    from pydantic import ValidationError  # deferred: pydantic (~0.1 s) only for documents _plain_spec declines

    from lgmcts.scene.spec import SceneSpec

    try:
        return SceneSpec.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        where = _describe_loc(raw, tuple(err["loc"]))
        msg = err["msg"]
        remedy = "See `lgmcts schema scene` for the expected fields."
        if err["type"] == "union_tag_invalid" or "tag" in err["type"]:
            remedy = "Use a shape type of 'box', 'cylinder' or 'prism'."
        if err["type"] in ("int_type", "float_type", "list_type") and isinstance(err.get("input"), (str, bool)):
            remedy = "Write ids and numbers as JSON numbers (0, not \"0\"; not true/false)."
        raise SceneError(f"{w}{where}: {msg} (got {_short(repr(err.get('input')), 80)}).", remedy=remedy) from None


def _where(source: str | None) -> str:
    return f"{source}: " if source else ""


def _short(text, limit: int = 40) -> str:
    """``text`` (a string, or any value as its repr) cut to ``limit`` characters, for messages."""
    s = text if isinstance(text, str) else repr(text)
    return s if len(s) <= limit else s[: limit - 3] + "..."


def _label(o) -> str:
    return f"object {o.id} ({_short(o.name)})"


def _check_limits(o, w: str) -> None:
    """Sizes of object spec ``o`` inside :mod:`lgmcts.scene.limits`; raises SceneError."""
    label = _label(o)
    for field_name in ("name", "color"):
        n = len(getattr(o, field_name))
        if n > limits.MAX_NAME_CHARS:
            raise SceneError(f"{w}{label}, field '{field_name}': {n} characters, more than the limit of "
                             f"{limits.MAX_NAME_CHARS}.", remedy=f"Use a shorter {field_name}.")
    x, y, yaw = o.pose
    if max(abs(x), abs(y)) > limits.MAX_ABS_COORD_M or abs(yaw) > limits.MAX_ABS_YAW_RAD:
        raise SceneError(f"{w}{label}, field 'pose': {o.pose} is out of range (|x|, |y| at most "
                         f"{limits.MAX_ABS_COORD_M:g} m, |yaw| at most {limits.MAX_ABS_YAW_RAD:g} rad).",
                         remedy="Give pose as [x, y, yaw] in metres and radians, inside the workspace.")
    shape = o.shape
    if shape.type == "prism":
        if len(shape.polygon) > limits.MAX_POLYGON_VERTICES:
            raise SceneError(f"{w}{label}, field 'shape.polygon': {len(shape.polygon)} vertices, more than the "
                             f"limit of {limits.MAX_POLYGON_VERTICES}.",
                             remedy=f"Simplify the footprint to at most {limits.MAX_POLYGON_VERTICES} vertices "
                                    "(e.g. with shapely's simplify).")
        xs, ys = [p[0] for p in shape.polygon], [p[1] for p in shape.polygon]
        if max(map(abs, xs + ys)) > limits.MAX_WORKSPACE_SIDE_M:
            raise SceneError(f"{w}{label}, field 'shape.polygon': a vertex lies more than "
                             f"{limits.MAX_WORKSPACE_SIDE_M:g} m from the object's centre.",
                             remedy="Give the footprint in the object frame, in metres.")
        sizes = {"shape.polygon (extent along x)": max(xs) - min(xs),
                 "shape.polygon (extent along y)": max(ys) - min(ys), "shape.height": shape.height}
    elif shape.type == "box":
        sizes = {f"shape.size[{k}]": v for k, v in enumerate(shape.size)}
    else:
        sizes = {"shape.radius": shape.radius, "shape.height": shape.height}
    for field_name, v in sizes.items():
        if v < limits.MIN_SIZE_M:
            raise SceneError(f"{w}{label}, field '{field_name}': {v:g} m is below the minimum size of "
                             f"{limits.MIN_SIZE_M:g} m.",
                             remedy=f"Give sizes in metres, at least {limits.MIN_SIZE_M:g} m (5 mm).")
    height = shape.size[2] if shape.type == "box" else shape.height
    if height > limits.MAX_HEIGHT_M:
        raise SceneError(f"{w}{label}, field 'shape': height {height:g} m is more than the limit of "
                         f"{limits.MAX_HEIGHT_M:g} m.", remedy="Give sizes in metres.")


def _check_workspace(spec, w: str) -> None:
    for axis in ("x", "y"):
        lo, hi = getattr(spec, axis)
        if hi - lo > limits.MAX_WORKSPACE_SIDE_M:
            raise SceneError(f"{w}workspace {axis} bounds {[lo, hi]} span {hi - lo:g} m, more than the limit of "
                             f"{limits.MAX_WORKSPACE_SIDE_M:g} m.", remedy="Give a table-sized workspace, in metres.")
        if max(abs(lo), abs(hi)) > limits.MAX_ABS_COORD_M:
            raise SceneError(f"{w}workspace {axis} bounds {[lo, hi]} are out of range (at most "
                             f"{limits.MAX_ABS_COORD_M:g} m from the origin).", remedy="Give the bounds in metres.")


def _counter_clockwise(polygon) -> tuple[tuple[float, float], ...]:
    """The polygon's vertices counter-clockwise (clockwise input is reversed)."""
    pts = [(float(x), float(y)) for x, y in polygon]
    area2 = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]))
    return tuple(pts if area2 >= 0 else reversed(pts))


def _describe_loc(raw: dict, loc: tuple) -> str:
    """Turn a pydantic error location into "object 2 (block), field shape.size"."""
    if len(loc) >= 2 and loc[0] == "objects" and isinstance(loc[1], int):
        idx = loc[1]
        label = f"object #{idx}"
        try:
            o = raw["objects"][idx]
            label = f"object {_short(o.get('id', '?'))} ({_short(o.get('name', '?'))})"
        except (KeyError, IndexError, TypeError, AttributeError):
            pass
        rest = [str(p) for p in loc[2:] if p not in ("box", "cylinder", "prism")]
        return f"{label}, field '{'.'.join(rest) or '(object)'}'"
    return f"field '{'.'.join(str(p) for p in loc)}'"


def _shape_from_spec(spec) -> Box | Cylinder | Prism:
    if spec.type == "box":
        return Box(tuple(float(v) for v in spec.size))
    if spec.type == "cylinder":
        return Cylinder(float(spec.radius), float(spec.height))
    return Prism(_counter_clockwise(spec.polygon), float(spec.height))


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
    n_objects = len(raw["objects"]) if isinstance(raw.get("objects"), list) else 0
    if n_objects > limits.MAX_OBJECTS:
        raise SceneError(f"{w}the scene has {n_objects} objects, more than the limit of {limits.MAX_OBJECTS}.",
                         remedy=f"Split the scene; at most {limits.MAX_OBJECTS} objects per scene are supported.")
    spec = _plain_spec(raw) or _model_spec(raw, w)

    _check_workspace(spec.workspace, w)
    ws = Workspace(tuple(spec.workspace.x), tuple(spec.workspace.y))
    if not (ws.x[0] < ws.x[1] and ws.y[0] < ws.y[1]):
        raise SceneError(f"{w}workspace bounds {spec.workspace.x}, {spec.workspace.y} are empty.",
                         remedy="Give each axis as [low, high] with low < high (m).")

    objects: list[SceneObject] = []
    seen: dict[int, str] = {}
    for o in spec.objects:
        label = _label(o)
        if o.id in seen:
            raise SceneError(f"{w}{label}: id {o.id} is already used by another object ({seen[o.id]}).",
                             remedy="Give every object a unique non-negative integer id.")
        seen[o.id] = o.name
        _check_limits(o, w)
        if not all(math.isfinite(v) for v in o.pose):
            raise SceneError(f"{w}{label}, field 'pose': {o.pose} is not finite.",
                             remedy="Give pose as [x, y, yaw] in metres and radians.")
        if o.shape.type == "prism" and not is_valid_polygon(o.shape.polygon):
            raise SceneError(f"{w}{label}, field 'shape.polygon': the polygon is self-intersecting or has no area.",
                             remedy="List the footprint corners once each, in order around it, without crossings.")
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
    write_atomic(path, json.dumps(scene_to_dict(scene), indent=1, allow_nan=False) + "\n")
