"""Objects, the workspace and the scene: immutable values.

Changing anything returns a new value, so search nodes can share scenes safely.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> s = Scene(Workspace((0.3, 0.7), (-0.4, 0.4)),
...           (SceneObject(0, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.45, 0.1, 0.0)),))
>>> s.with_pose(0, Pose2D(0.5, 0.0, 0.0)).obj(0).pose.x
0.5
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Iterable

from shapely.geometry import Polygon, box as shapely_box

from lgmcts.errors import SceneError
from lgmcts.scene.geometry import footprint_at
from lgmcts.scene.pose import Pose2D
from lgmcts.scene.shapes import Shape, bounding_radius


@dataclass(frozen=True)
class Workspace:
    """The usable table area, an axis-aligned rectangle in the world frame (m)."""

    x: tuple[float, float] = (0.3, 0.7)
    y: tuple[float, float] = (-0.4, 0.4)

    @cached_property
    def polygon(self) -> Polygon:
        return shapely_box(self.x[0], self.y[0], self.x[1], self.y[1])

    @property
    def width_x(self) -> float:
        return self.x[1] - self.x[0]

    @property
    def width_y(self) -> float:
        return self.y[1] - self.y[0]

    @property
    def area(self) -> float:
        return self.width_x * self.width_y

    def contains_xy(self, x: float, y: float) -> bool:
        return self.x[0] <= x <= self.x[1] and self.y[0] <= y <= self.y[1]


@dataclass(frozen=True)
class SceneObject:
    """One rigid object.

    Attributes:
        id: unique non-negative integer.
        name: free text label ("block", "letter L"), lower case by convention.
        color: free text color ("red").
        shape: a Box, Cylinder or Prism.
        pose: ``world_from_object`` planar pose.
        on: id of the object this one rests on, or None for the table.
    """

    id: int
    name: str
    color: str
    shape: Shape
    pose: Pose2D
    on: int | None = None

    @cached_property
    def footprint(self) -> Polygon:
        """The footprint in the world frame at the current pose."""
        return footprint_at(self.shape, self.pose)

    @property
    def height(self) -> float:
        return self.shape.height

    @cached_property
    def radius(self) -> float:
        """Bounding-circle radius of the footprint (m)."""
        return bounding_radius(self.shape)

    def moved(self, pose: Pose2D, on: int | None = None) -> "SceneObject":
        out = SceneObject(self.id, self.name, self.color, self.shape, pose, on)  # replace(), without its field scan
        if "radius" in self.__dict__:
            out.__dict__["radius"] = self.__dict__["radius"]  # the shape did not change
        return out

    def describe(self) -> str:
        """Short human label: ``"red block (id 0)"``."""
        label = f"{self.color} {self.name}".strip()
        return f"{label} (id {self.id})"


@dataclass(frozen=True)
class Scene:
    """A workspace and its objects. Objects keep their file order.

    Construct through :func:`lgmcts.scene.io.scene_from_dict` or :func:`load_scene` to get
    full validation; the constructor itself only checks ids are unique.
    """

    workspace: Workspace
    objects: tuple[SceneObject, ...] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        ids = [o.id for o in self.objects]
        if len(set(ids)) != len(ids):
            dup = sorted({i for i in ids if ids.count(i) > 1})
            raise SceneError(f"duplicate object ids {dup}.", remedy="Give every object a unique id.")

    @cached_property
    def _index(self) -> dict[int, int]:
        return {o.id: k for k, o in enumerate(self.objects)}

    @property
    def ids(self) -> tuple[int, ...]:
        return tuple(o.id for o in self.objects)

    def has(self, obj_id: int) -> bool:
        return obj_id in self._index

    def position_of(self, obj_id: int) -> int:
        """Index of ``obj_id`` in ``objects`` (the file order); raises :class:`SceneError` if unknown.

        >>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
        >>> blk = Box((0.05, 0.05, 0.05))
        >>> Scene(Workspace(), (SceneObject(4, "block", "red", blk, Pose2D(0.4, 0.0)),
        ...                     SceneObject(2, "block", "blue", blk, Pose2D(0.6, 0.0)))).position_of(2)
        1
        """
        try:
            return self._index[obj_id]
        except KeyError:
            raise SceneError(
                f"unknown object id {obj_id!r}.",
                remedy=f"Use one of the scene's ids: {list(self.ids)}.",
            ) from None

    def obj(self, obj_id: int) -> SceneObject:
        try:
            return self.objects[self._index[obj_id]]
        except KeyError:
            raise SceneError(
                f"unknown object id {obj_id!r}.",
                remedy=f"Use one of the scene's ids: {list(self.ids)}.",
            ) from None

    def pose(self, obj_id: int) -> Pose2D:
        return self.obj(obj_id).pose

    def with_pose(self, obj_id: int, pose: Pose2D, on: int | None = None) -> "Scene":
        """A new scene with ``obj_id`` moved to ``pose`` resting on ``on`` (None: table)."""
        k = self._index[obj_id]
        objs = list(self.objects)
        objs[k] = objs[k].moved(pose, on)
        out = Scene(self.workspace, tuple(objs))
        out.__dict__["_index"] = self._index  # same ids in the same order (the dict is never mutated)
        return out

    def with_objects(self, objects: Iterable[SceneObject]) -> "Scene":
        return replace(self, objects=tuple(objects))

    @cached_property
    def _children(self) -> dict[int, tuple[int, ...]]:
        out: dict[int, list[int]] = {o.id: [] for o in self.objects}
        for o in self.objects:
            if o.on is not None and o.on in out:
                out[o.on].append(o.id)
        return {k: tuple(v) for k, v in out.items()}

    def children(self, obj_id: int) -> tuple[int, ...]:
        """Ids of the objects resting directly on ``obj_id``."""
        return self._children.get(obj_id, ())

    def is_clear(self, obj_id: int) -> bool:
        """True when nothing rests on ``obj_id`` (it can be picked)."""
        return not self.children(obj_id)

    def above(self, obj_id: int) -> tuple[int, ...]:
        """Every object resting directly or indirectly on ``obj_id``, nearest first."""
        out: list[int] = []
        frontier = list(self.children(obj_id))
        while frontier:
            nxt = frontier.pop(0)
            out.append(nxt)
            frontier.extend(self.children(nxt))
        return tuple(out)

    def base_z(self, obj_id: int) -> float:
        """Height (m) of the object's bottom face above the table (stacks add up)."""
        z = 0.0
        seen = set()
        o = self.obj(obj_id)
        while o.on is not None and o.on not in seen:
            seen.add(o.on)
            o = self.obj(o.on)
            z += o.height
        return z

    def on_table(self) -> tuple[SceneObject, ...]:
        return tuple(o for o in self.objects if o.on is None)

    def describe(self) -> str:
        return ", ".join(o.describe() for o in self.objects)
