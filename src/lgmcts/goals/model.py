"""Goals: the intermediate representation between language and planning.

A :class:`GoalSet` is a list of :class:`Goal` values, each a pattern over object ids.
Several goals may share objects (multi-pattern tasks). Pattern names are looked up in
:mod:`lgmcts.patterns.registry`, so the set of patterns is open.
"""

from __future__ import annotations

from dataclasses import dataclass, field

RELATIONS = ("left", "right", "front", "behind")
# Built-in patterns whose goals hold objects in place instead of moving them.
IMMOVABLE_PATTERNS = frozenset(("keep",))
CONTRADICTORY = {frozenset({"left", "right"}), frozenset({"front", "behind"})}

# Unit direction of each relation in the world frame (front = towards the robot = -x).
RELATION_DIRECTIONS = {"left": (0.0, 1.0), "right": (0.0, -1.0), "front": (-1.0, 0.0), "behind": (1.0, 0.0)}


@dataclass(frozen=True)
class Goal:
    """One pattern goal.

    Attributes:
        pattern: registered pattern name ("line", "circle", "rectangle", "tower", "spatial", ...).
        objects: ids of the objects that form the pattern (``tower``: bottom to top).
        relation: for ``spatial``, one or two of left, right, front, behind.
        anchor: for ``spatial``, the id of the reference object (not moved by this goal).
        anchors: for ``spatial``, instead of ``anchor``: ids of which any one will do as the
            reference ("behind one block"); the planner chooses the one that lets it finish.
    """

    pattern: str
    objects: tuple[int, ...]
    relation: tuple[str, ...] = ()
    anchor: int | None = None
    anchors: tuple[int, ...] = ()

    def to_dict(self) -> dict:
        d: dict = {"pattern": self.pattern, "objects": list(self.objects)}
        if self.relation:
            d["relation"] = list(self.relation)
        if self.anchor is not None:
            d["anchor"] = self.anchor
        if self.anchors:
            d["anchors"] = list(self.anchors)
        return d

    @property
    def anchor_choices(self) -> tuple[int, ...]:
        """The acceptable anchors: ``(anchor,)``, the ``anchors``, or () for goals without one."""
        return (self.anchor,) if self.anchor is not None else tuple(self.anchors)

    def with_anchor(self, anchor: int) -> "Goal":
        """The same goal with one chosen anchor (``anchors`` dropped)."""
        return Goal(self.pattern, self.objects, self.relation, anchor)

    def describe(self) -> str:
        if self.pattern == "spatial":
            ref = f"object {self.anchor}" if self.anchor is not None else f"any of objects {list(self.anchors)}"
            return f"objects {list(self.objects)} {' and '.join(self.relation)} of {ref}"
        return f"{self.pattern} of objects {list(self.objects)}"


@dataclass(frozen=True)
class GoalSet:
    """An ordered list of goals, as in a ``lgmcts.goal/1`` file."""

    goals: tuple[Goal, ...] = field(default_factory=tuple)

    def __iter__(self):
        return iter(self.goals)

    def __len__(self) -> int:
        return len(self.goals)

    @property
    def kept_objects(self) -> tuple[int, ...]:
        """Ids that ``keep`` goals hold in place, ascending."""
        return tuple(sorted({o for g in self.goals if g.pattern in IMMOVABLE_PATTERNS for o in g.objects}))

    @property
    def moved_objects(self) -> tuple[int, ...]:
        """Ids that some goal places, in first-mention order (anchors and kept objects excluded)."""
        seen: dict[int, None] = {}
        for g in self.goals:
            if g.pattern in IMMOVABLE_PATTERNS:
                continue
            for o in g.objects:
                seen.setdefault(o, None)
        return tuple(seen)

    def goals_of(self, obj_id: int) -> tuple[int, ...]:
        """Indices of the goals that place ``obj_id``."""
        return tuple(k for k, g in enumerate(self.goals) if obj_id in g.objects)
