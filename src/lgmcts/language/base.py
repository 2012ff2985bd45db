"""The parser contract: what every backend returns and the interface it answers.

A parser turns an instruction in words and a :class:`~lgmcts.scene.Scene` into a
:class:`ParseResult`: the :class:`~lgmcts.goals.GoalSet` plus the *evidence*, which words
chose which pattern and which objects, and any choice the parser made on the user's behalf
("'one block' -> chose block 3 ..."). Backends (the offline rule-based parser, the LLM
backend) are interchangeable: each is an object with ``name`` and
``parse(instruction, scene) -> ParseResult`` and passes the same test suite.

>>> from lgmcts.goals import Goal, GoalSet
>>> ev = GoalEvidence(0, "line up the bowls", "line", "line up", "exact key 'line up'", "the bowls", (1, 2))
>>> r = ParseResult(GoalSet((Goal("line", (1, 2)),)), (ev,), "offline")
>>> print(r.explain())
goal 1: line of objects [1, 2]
  pattern 'line' from 'line up' (exact key 'line up')
  objects [1, 2] from 'the bowls'
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from lgmcts.goals import GoalSet, goals_to_dict
from lgmcts.scene.model import Scene

_RELATION_WORDS = {"left": "left of", "right": "right of", "front": "in front of", "behind": "behind"}


@dataclass(frozen=True)
class GoalEvidence:
    """Why one goal looks the way it does.

    Attributes:
        goal_index: index of the goal in ``ParseResult.goals``.
        clause: the sub-instruction the goal came from.
        pattern: the chosen pattern name.
        pattern_words: the words that chose the pattern.
        match: how the words were matched: ``"exact key '...'"``, ``"embedding: cos 0.71 to
            key '...'"``, ``"llm"``, ...
        object_words: the words that chose the moved objects.
        objects: the chosen ids (the goal's ``objects``).
        relation: spatial relation, if any.
        relation_words: the words that chose the relation.
        anchor: spatial anchor id, if any.
        anchor_words: the words that chose the anchor.
        notes: choices made on the user's behalf and other remarks, one sentence each.
    """

    goal_index: int
    clause: str
    pattern: str
    pattern_words: str
    match: str
    object_words: str
    objects: tuple[int, ...]
    relation: tuple[str, ...] = ()
    relation_words: str = ""
    anchor: int | None = None
    anchor_words: str = ""
    notes: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        d = {"goal": self.goal_index, "clause": self.clause, "pattern": self.pattern,
             "pattern_words": self.pattern_words, "match": self.match,
             "object_words": self.object_words, "objects": list(self.objects)}
        if self.relation:
            d["relation"] = list(self.relation)
            d["relation_words"] = self.relation_words
        if self.anchor is not None:
            d["anchor"] = self.anchor
            d["anchor_words"] = self.anchor_words
        if self.notes:
            d["notes"] = list(self.notes)
        return d


@dataclass(frozen=True)
class ParseResult:
    """The goals an instruction asks for, and why.

    Attributes:
        goals: the goals, validated against the scene and the pattern registry.
        evidence: one :class:`GoalEvidence` per goal, same order.
        backend: name of the parser that produced the result ("offline", "llm:MODEL").
        notes: remarks about the whole instruction (e.g. how it was split).
    """

    goals: GoalSet
    evidence: tuple[GoalEvidence, ...] = ()
    backend: str = ""
    notes: tuple[str, ...] = field(default_factory=tuple)

    def to_dict(self) -> dict:
        """The ``lgmcts.goal/1`` document plus ``evidence``/``backend`` (for ``--json``)."""
        return goals_to_dict(self.goals)

    def evidence_dict(self) -> dict:
        return {"backend": self.backend, "notes": list(self.notes),
                "evidence": [e.to_dict() for e in self.evidence]}

    def explain(self, scene: Scene | None = None) -> str:
        """A readable account: which objects go into which pattern, chosen by which words.

        With ``scene``, objects are labelled ("red block (id 0)") instead of bare ids.
        """

        def label(ids) -> str:
            if scene is None:
                return str(list(ids))
            return ", ".join(scene.obj(i).describe() if scene.has(i) else f"id {i}" for i in ids)

        lines: list[str] = []
        for k, g in enumerate(self.goals.goals):
            head = f"goal {k + 1}: "
            if g.relation and g.anchor_choices:
                rel = " and ".join(_RELATION_WORDS.get(r, r) for r in g.relation)
                ref = label([g.anchor]) if g.anchor is not None else f"any one of {label(g.anchors)}"
                head += f"{label(g.objects)} {rel} {ref}"
            else:
                head += f"{g.pattern} of {'objects ' if scene is None else ''}{label(g.objects)}"
            lines.append(head)
            ev = self.evidence[k] if k < len(self.evidence) else None
            if ev is None:
                continue
            lines.append(f"  pattern '{ev.pattern}' from '{ev.pattern_words}' ({ev.match})")
            if ev.relation:
                lines.append(f"  relation {list(ev.relation)} from '{ev.relation_words}'")
            lines.append(f"  objects {list(ev.objects)} from '{ev.object_words}'")
            if ev.anchor is not None:
                lines.append(f"  anchor {ev.anchor} from '{ev.anchor_words}'")
            lines.extend(f"  note: {n}" for n in ev.notes)
        lines.extend(f"note: {n}" for n in self.notes)
        return "\n".join(lines)


@runtime_checkable
class Parser(Protocol):
    """What every parsing backend answers.

    ``parse`` raises :class:`~lgmcts.errors.ParseError` (offline: words it could not place)
    or :class:`~lgmcts.errors.LLMError` (endpoint failures, answers that stay invalid); it
    never returns goals that fail :func:`lgmcts.patterns.validate_goals` for ``scene``.
    """

    name: str

    def parse(self, instruction: str, scene: Scene) -> ParseResult:
        ...
