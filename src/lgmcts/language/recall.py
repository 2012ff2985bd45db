"""Words that point back at an object named before: "the same X", "on top of that".

:func:`recall` runs on the whole instruction's tokens (after :mod:`lgmcts.language.colloquial`
and :mod:`lgmcts.language.discourse`) and returns new tokens and one note per rewrite:

1. **"the same X"** ("that same X", "this same X", "the very same X"; X a scene noun) is the one
   object of kind X named before it by a definite phrase: "put the star behind the green mug and
   then the heart in front of the same mug" -> "... in front of the green mug". **"the same one"**
   is the one object named before as a reference object (after a relation word: "of", "behind",
   "on", ...). Two different ones are a :class:`ParseError` listing them; none, or a phrase that
   names no definite object ("one box ... the same box": the planner picks the box later), leaves
   the words to be refused; "the same colour/place/order" is no such phrase and is left alone.
2. **"on (top of) that"** ("on that one", "onto that", "on top of this", "on top of the last
   one") after "A on B" is A, the object placed last: "stack the yellow block on the blue one,
   and the red block on top of that" -> "... on top of the yellow block" (one tower blue, yellow,
   red). Without an "A on B" before it the words stay, to be refused.
3. **"do the same with X"** ("the same for X", "same goes for X") is the clause before with X in
   place of its first object: "put the star behind the plate, then do the same with the heart".

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("block", "red"), ("block", "blue"), ("mug", "green"), ("star", "red")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> " ".join(recall("put the blue block on the red block and the star on top of that".split(), v)[0])
'put the blue block on the red block and the star on top of the blue block'
>>> " ".join(recall("put the star left of the mug and the red block behind the same mug".split(), v)[0])
'put the star left of the mug and the red block behind the mug'
"""

from __future__ import annotations

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.grounding import ObjectRef
from lgmcts.language.spans import find_refs
from lgmcts.language.vocabulary import SceneVocabulary

_SAME_LEADS = (("the", "very", "same"), ("that", "very", "same"), ("the", "same"), ("that", "same"),
               ("this", "same"))
_ANCHOR_BEFORE = frozenset(("of", "behind", "before", "beyond", "on", "onto", "atop", "upon", "under", "beneath",
                            "below", "than"))
_ON_GAPS = (("on",), ("onto",), ("atop",), ("upon",), ("on", "top", "of"), ("on", "to"), ("on", "the", "top", "of"))
_GAP_LEADS = frozenset(("goes", "go", "is", "be", "should", "must", "sits", "placed", "put", "set", "stacked",
                        "then", "and", "now"))
_THAT_PHRASES = (("that", "one"), ("this", "one"), ("the", "last", "one"), ("that",), ("this",))
_ON_LEADS = (("on", "top", "of"), ("on", "the", "top", "of"), ("on",), ("onto",), ("atop",), ("upon",))


def recall(tokens: list[str], vocab: SceneVocabulary) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` with the rewrites of the module docstring applied."""
    notes: list[str] = []
    if "same" in tokens:
        tokens = _the_same(tokens, vocab, notes)
    if "that" in tokens or "this" in tokens or "last" in tokens:
        tokens = _on_that(tokens, vocab, notes)
    if "same" in tokens:
        tokens = _do_the_same(tokens, vocab, notes)
    return tokens, notes


_SAME_DO = (("do", "the", "same", "thing", "with"), ("do", "the", "same", "with"), ("do", "the", "same", "for"),
            ("do", "the", "same", "to"), ("the", "same", "for"), ("the", "same", "with"), ("same", "for"),
            ("same", "with"), ("same", "goes", "for"))
_CLAUSE_STOPS = frozenset((",", ";", ".", "!", "?", ":", "then", "and"))


def _do_the_same(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"put the star behind the plate, then do the same with the heart" -> "..., then put the heart
    behind the plate": the clause before with its first object replaced."""
    for k in range(len(tokens)):
        lead = next((ld for ld in _SAME_DO if tuple(tokens[k:k + len(ld)]) == ld), None)
        if lead is None:
            continue
        refs_after = _refs(tokens[k + len(lead):], vocab)
        if not refs_after or refs_after[0].start != 0:
            continue
        new_obj = tokens[k + len(lead):k + len(lead) + refs_after[0].end]
        e = k  # the clause before: back over the separators, then to the previous stop
        while e > 0 and tokens[e - 1] in _CLAUSE_STOPS:
            e -= 1
        s = e
        while s > 0 and tokens[s - 1] not in _CLAUSE_STOPS:
            s -= 1
        before = _refs(tokens[s:e], vocab)
        if not before:
            continue
        first = before[0]
        copy = tokens[s:s + first.start] + new_obj + tokens[s + first.end:e]
        rest = k + len(lead) + refs_after[0].end
        notes.append(f"'{' '.join(tokens[k:rest])}' read as '{' '.join(copy)}' (the clause before, for "
                     f"{' '.join(new_obj)})")
        return _do_the_same(tokens[:k] + copy + tokens[rest:], vocab, notes)
    return tokens


def _refs(tokens: list[str], vocab: SceneVocabulary) -> list[ObjectRef]:
    reserved = [t in lx.DIRECTION_WORDS for t in tokens]
    try:
        return find_refs(tokens, vocab, reserved)
    except ParseError:
        return []


def _definite(r: ObjectRef) -> bool:
    return r.mode != "choose" and len(r.candidates) == 1


def _the_same(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    k = 0
    while k < len(tokens):
        lead = next((ld for ld in _SAME_LEADS if tuple(tokens[k:k + len(ld)]) == ld), None)
        if lead is None:
            k += 1
            continue
        h = k + len(lead)
        if h < len(tokens) and tokens[h] == "one":
            end, kind = h + 1, None
        else:
            m = vocab.match_noun(tokens, h)
            if m is None:  # "the same colour", "in the same place": no object noun
                k += 1
                continue
            end, kind = m[0], frozenset(m[1])
        said = " ".join(tokens[k:end])
        every = _refs(tokens[:k], vocab)
        if kind is None:
            every = [r for r in every if r.start > 0 and tokens[r.start - 1] in _ANCHOR_BEFORE]
        else:
            every = [r for r in every if set(r.candidates) & kind]
        fits = [r for r in every if _definite(r)]
        objects = {r.candidates[0] for r in fits}
        if len(objects) != 1 or len(fits) != len(every):  # none, or "one box ... the same box": left to be refused
            if len(objects) > 1:
                raise ParseError(f"'{said}' points back at an object named before, but it could be any of "
                                 f"{[' '.join(tokens[r.start:r.end]) for r in fits]}.",
                                 remedy="Name the object again, e.g. by its colour: 'the green mug'.")
            k += 1
            continue
        src = fits[-1]
        new = tokens[src.start:src.end]
        notes.append(f"'{said}' -> '{' '.join(new)}' (named before)")
        tokens = tokens[:k] + new + tokens[end:]
        k += len(new)
    return tokens


def _on_that(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    for k in range(len(tokens)):
        lead = next((ld for ld in _ON_LEADS if tuple(tokens[k:k + len(ld)]) == ld), None)
        if lead is None:
            continue
        h = k + len(lead)
        that = next((ph for ph in _THAT_PHRASES if tuple(tokens[h:h + len(ph)]) == ph), None)
        if that is None or (len(that) == 1 and vocab.match_noun(tokens, h + 1) is not None):
            continue  # "on that block" is a reference of its own
        refs = _refs(tokens[:k], vocab)
        tops = [a for a, b in zip(refs, refs[1:]) if _on_gap(tokens[a.end:b.start]) and _definite(a)]
        if not tops:
            continue
        top = tops[-1]
        new = tokens[top.start:top.end]
        notes.append(f"'{' '.join(tokens[k:h + len(that)])}' -> '{' '.join([*lead, *new])}' (the object placed last)")
        return _on_that(tokens[:h] + new + tokens[h + len(that):], vocab, notes)
    return tokens


def _on_gap(gap: list[str]) -> bool:
    """The words between A and B say "A on B" ("on", "goes on top of", "should be stacked onto")."""
    k = 0
    while k < len(gap) - 1 and gap[k] in _GAP_LEADS:
        k += 1
    return tuple(gap[k:]) in _ON_GAPS
