"""References by what an object stands on: "the packet that's on the tray", "the cups not on a plate".

:func:`read_support` continues a noun phrase whose candidates are known and narrows them by the
scene's stacking (``SceneObject.on``): ``that is on REF`` keeps the candidates standing on one of
REF's objects, ``that are not on REF`` removes them, ``that is under REF`` keeps those REF stands
on. The relative words are needed ("that is", "which are", "sitting", "lying", ...): a bare "on"
after a noun phrase is the tower goal of "put the packet on the tray", never read here;
:func:`on_between` finds such an "on" (the clause parser refuses one next to a relation, so that
"A on B and C behind D" is split into its two goals instead of moving A, B and C behind D).

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.grounding import match_reference
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> tray = SceneObject(0, "tray", "black", Box((0.2, 0.2, 0.02)), Pose2D(0.5, 0.0, 0.0))
>>> a = SceneObject(1, "packet", "red", Box((0.04, 0.04, 0.01)), Pose2D(0.5, 0.0, 0.0), on=0)
>>> b = SceneObject(2, "packet", "blue", Box((0.04, 0.04, 0.01)), Pose2D(0.3, 0.2, 0.0))
>>> v = SceneVocabulary(Scene(Workspace(), (tray, a, b)))
>>> match_reference("the packet that is on the tray".split(), 0, v).candidates
(1,)
>>> match_reference("the packets that are not on the tray".split(), 0, v).candidates
(2,)
"""

from __future__ import annotations

import re
from collections.abc import Callable

from lgmcts.language.vocabulary import SceneVocabulary

_SUPPORT_RE = re.compile(
    r"^(?:(?:that|which) (?:is|are)(?P<neg> not)?(?: (?:sitting|lying|laying|resting|stacked|placed|standing|kept))?"
    r"|(?:sitting|lying|laying|resting|stacked|standing))"
    r" (?P<rel>on top of|on|upon|atop|under|underneath|beneath|below)(?= )")
_UNDER = frozenset(("under", "underneath", "beneath", "below"))


def read_support(tokens: list[str], start: int, end: int, v: SceneVocabulary, cands: frozenset[int],
                 notes: list[str], match: Callable) -> tuple[int, frozenset[int]] | None:
    """``(new end, candidates)`` when ``tokens[end:]`` is a support clause with a reference, else None.

    Args:
        tokens, start, end: the tokens, the noun phrase's start and the position after its head.
        cands: ids the head describes. notes: receives one remark, for the evidence.
        match: reads the reference after "on" (:func:`lgmcts.language.grounding.match_reference`).
    """
    m = _SUPPORT_RE.match(" ".join(tokens[end:]) + " ")
    if not m:
        return None
    k = end + len(m.group(0).split())
    ref = match(tokens, k, v, allow_postmodifiers=False)
    if ref is None:
        return None
    scene = v.scene
    base = frozenset(ref.candidates)
    if m.group("rel") in _UNDER:  # "the dish that is under the soap": what the soap stands on
        related = frozenset(scene.obj(i).on for i in base if scene.obj(i).on is not None)
    else:
        related = frozenset(i for i in cands if scene.obj(i).on in base)
    kept = cands - related if m.group("neg") else cands & related
    said = " ".join(tokens[start:ref.end])
    notes.append(f"'{said}': by what stands on what in the scene, {sorted(kept)}")
    return ref.end, frozenset(kept)


_ON_WORDS = (("on", "top", "of"), ("on",), ("upon",), ("atop",), ("onto",))


def on_between(tokens: list[str], refs) -> bool:
    """True when "on" (or "on top of", "onto") stands right between two of ``refs`` ("A on B")."""
    return any(tuple(tokens[a.end:b.start]) in _ON_WORDS for a, b in zip(refs, refs[1:]))
