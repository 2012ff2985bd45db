"""Words that point back: "the other one", "the soap and its dish".

* :func:`other_noun`: the noun "the other one" stands for. It is the most recent noun of the
  instruction that still has a member not named before ("the blue toothbrush left of the towel
  and the other one right of the towel": the scene has one towel, named, so "the other one" is
  the other toothbrush). None when no noun before has such a member. When the last reference to that noun
  has a colour that leaves exactly one member not named ("the gold coin ... and the other one", two
  gold coins among more coins), it is that colour and the noun ("gold coin").
* :func:`possessive_nouns`: "its N" / "their N" where N is a scene noun: the N stacked with the
  object(s) the possessive points back to (the most recent noun phrase before it): "the soap and
  its dish" is the dish the soap stands on. No such N stacked with them, or several for "its",
  is a :class:`ParseError`: the parser never guesses what "its" links.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> dish = SceneObject(0, "soap dish", "white", Box((0.1, 0.1, 0.02)), Pose2D(0.5, 0.0, 0.0))
>>> soap = SceneObject(1, "soap", "green", Box((0.05, 0.05, 0.02)), Pose2D(0.5, 0.0, 0.0), on=0)
>>> v = SceneVocabulary(Scene(Workspace(), (dish, soap)))
>>> " ".join(possessive_nouns("leave the soap and its dish alone".split(), v, [])[0:])
'leave the soap and object 0 alone'
"""

from __future__ import annotations

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.spans import find_refs
from lgmcts.language.vocabulary import SceneVocabulary

_SENTENCE_END = frozenset((";", ".", "!", "?", ":"))


def _refs(tokens: list[str], vocab: SceneVocabulary):
    try:
        return find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return []


def other_noun(tokens: list[str], end: int, vocab: SceneVocabulary) -> str | None:
    """The noun (as written) that "the other one" at ``end`` stands for, or None (see the module docstring)."""
    named: set[int] = set()
    for r in _refs(tokens[:end], vocab):
        if r.mode != "choose":
            named |= set(r.candidates)
    nouns: list[tuple[str, frozenset[int]]] = []
    k = 0
    while k < end:
        m = vocab.match_noun(tokens, k)
        if m is not None and m[0] <= end:
            nouns.append((tokens[m[0] - 1], m[1]))
            k = m[0]
            continue
        k += 1
    for word, ids in reversed(nouns):
        if ids - named and ids & named:
            return _same_colour(tokens, end, vocab, word, ids, named)
    return None


def _same_colour(tokens: list[str], end: int, vocab: SceneVocabulary, word: str, ids: frozenset[int],
                 named: set[int]) -> str:
    """"the gold coin ... and the other one": the other GOLD coin when the colour of the last reference to
    the noun leaves exactly one member not named before (and the noun alone leaves several)."""
    if len(ids - named) < 2:
        return word
    for r in reversed(_refs(tokens[:end], vocab)):
        if not set(r.candidates) or not set(r.candidates) <= ids:
            continue
        words = r.words.split()
        for i in range(len(words)):
            m = vocab.match_color(words, i)
            if m is not None and len((m[2] & ids) - named) == 1:
                return f"{m[1]} {word}"
        return word
    return word


def possessive_nouns(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"its N" -> "object K", K the N stacked with the antecedent (see the module docstring)."""
    scene = vocab.scene
    for p, t in enumerate(tokens):
        if t not in ("its", "their") or p + 1 >= len(tokens):
            continue
        m = vocab.match_noun(tokens, p + 1)
        if m is None:
            continue
        s = p
        while s > 0 and tokens[s - 1] not in _SENTENCE_END:
            s -= 1
        before = [r for r in _refs(tokens[s:p], vocab) if r.end == p - s or tokens[s + r.end:p] in (["and"], [","])]
        if not before or before[-1].mode == "choose":
            continue  # nothing definite right before it: the clause reader refuses the phrase as before
        ante = frozenset(before[-1].candidates)
        stacked = sorted(i for i in m[1] - ante
                         if scene.obj(i).on in ante or any(scene.obj(a).on == i for a in ante))
        said = " ".join(tokens[p:m[0]])
        if not stacked or (t == "its" and len(stacked) > 1):
            raise ParseError(f"'{said}' (of '{before[-1].words}'): "
                             f"{'no' if not stacked else 'more than one'} {lx.singular(tokens[m[0] - 1])} stands "
                             f"on it or under it, so the parser cannot tell which one '{t}' means.",
                             remedy=f"Name the {lx.singular(tokens[m[0] - 1])} by colour or id.")
        new = ["object", str(stacked[0])] if len(stacked) == 1 else \
            ["objects", *" , ".join(str(i) for i in stacked).split()]
        notes.append(f"'{said}' -> {' '.join(new)} (stacked with '{before[-1].words}')")
        return possessive_nouns(tokens[:p] + new + tokens[m[0]:], vocab, notes)
    return tokens
