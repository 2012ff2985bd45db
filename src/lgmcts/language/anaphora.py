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

* :func:`colour_possessives`: "the pawns of its colour" (or "of the same colour as it"), "the deck that
  shares their colour": "its
  colour" is "the colour of ANTE", ANTE the most recent noun phrase of the pronoun's number before
  the phrase the comparison narrows (never that phrase itself). Two such phrases of different colours,
  a closest phrase of the other number only, or one that names no definite object, is a
  :class:`ParseError` listing the readings.
* :func:`support_pronouns`: "the tray and the cupcake on it": "B on it" right after "A and/or" is
  "B that is on A" when the scene has one of B standing on one of A (a description, not a tower: nothing
  can be stacked on A and also be A's neighbour in a list).

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> dish = SceneObject(0, "soap dish", "white", Box((0.1, 0.1, 0.02)), Pose2D(0.5, 0.0, 0.0))
>>> soap = SceneObject(1, "soap", "green", Box((0.05, 0.05, 0.02)), Pose2D(0.5, 0.0, 0.0), on=0)
>>> v = SceneVocabulary(Scene(Workspace(), (dish, soap)))
>>> " ".join(possessive_nouns("leave the soap and its dish alone".split(), v, [])[0:])
'leave the soap and object 0 alone'
>>> " ".join(support_pronouns("leave the soap dish and the soap on it alone".split(), v, []))
'leave the soap dish and the soap that is on the soap dish alone'
"""

from __future__ import annotations

import re

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.mentions import agrees_with_either, noun_units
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


_COLOUR_NOUNS = frozenset(("colour", "color", "colours", "colors", "shade", "hue"))
# words between the narrowed phrase and "its colour": "the pawns (that match | of | in | sharing) its colour"
_COMPARE_GLUE = frozenset(("that", "which", "who", "is", "are", "of", "in", "with", "match", "matches", "matching",
                           "share", "shares", "sharing", "has", "have", "having", "the", "same", "as"))
_COMPARE_LAST = frozenset(("of", "in", "with", "match", "matches", "matching", "share", "shares", "sharing", "has",
                           "have", "having", "are", "is"))
_SAME_AS_PRONOUN = re.compile(r"\b(?:the )?same (?:colou?r|shade|hue) as (it|them)\b(?! (?:is|are|was|were)\b)")


def colour_possessives(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"of its colour" -> "of the colour of ANTE" (see the module docstring); "of the same colour as it"
    is read as "of its colour" first."""
    if "same" in tokens and ("it" in tokens or "them" in tokens):
        text = " ".join(tokens)
        for m in _SAME_AS_PRONOUN.finditer(text):
            notes.append(f"'{m.group(0)}' read as '{'its' if m.group(1) == 'it' else 'their'} colour'")
        tokens = _SAME_AS_PRONOUN.sub(lambda m: "its colour" if m.group(1) == "it" else "their colour", text).split()
    for p, t in enumerate(tokens):
        if t not in ("its", "their") or p + 1 >= len(tokens) or tokens[p + 1] not in _COLOUR_NOUNS \
                or p == 0 or tokens[p - 1] not in _COMPARE_LAST:
            continue
        s = p
        while s > 0 and tokens[s - 1] not in _SENTENCE_END:
            s -= 1
        g = p
        while g > s and tokens[g - 1] in _COMPARE_GLUE:
            g -= 1
        refs = _refs(tokens[s:g], vocab)  # up to the comparison ("that matches" alone is refused by the reader)
        narrowed = refs[-1] if refs and refs[-1].end == g - s else None
        if narrowed is None:
            continue  # "its colour" narrows no phrase: left to the clause reader, which refuses it
        plural = t == "their"
        units = [u for u in noun_units(tokens[s:p], [r for r in refs if r.end <= narrowed.start])
                 if u[2] == plural or any(agrees_with_either(r, vocab.scene) for r in u[3])]
        said = " ".join(tokens[p:p + 2])
        if not units:
            raise ParseError(f"'{said}' has no {'plural' if plural else 'singular'} phrase before "
                             f"'{narrowed.words}' to refer to.", remedy=f"Name the object instead of '{t}'.")
        colours = [frozenset(vocab.scene.obj(i).color for r in u[3] for i in r.candidates) for u in units]
        rivals = [" ".join(tokens[s + u[0]:s + u[1]]) for u, c in zip(units, colours) if c != colours[-1]]
        if rivals or any(r.mode == "choose" for r in units[-1][3]):
            raise ParseError(f"'{said}' could be the colour of any of "
                             f"{[' '.join(tokens[s + u[0]:s + u[1]]) for u in units]}; the parser will not pick one.",
                             remedy=f"Say the colour, or 'the same colour as' the object, instead of '{said}'.")
        ante = tokens[s + units[-1][0]:s + units[-1][1]]
        new = ["the", "colour", "of", *ante]
        notes.append(f"'{said}' -> '{' '.join(new)}'")
        return colour_possessives(tokens[:p] + new + tokens[p + 2:], vocab, notes)
    return tokens


_SUPPORT_LEAD = (("that", "is"), ("which", "is"), ("that", "are"), ("which", "are"), ("sitting",), ("lying",),
                 ("resting",), ("standing",), ("stacked",), ())
_SUPPORT_ON = (("on", "top", "of"), ("on",), ("upon",), ("atop",))


def support_pronouns(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"A and B on it" -> "A and B that is on A" (see the module docstring)."""
    refs = _refs(tokens, vocab)
    for a, b in zip(refs, refs[1:]):
        if tokens[a.end:b.start] not in (["and"], ["or"], [","], ["nor"], ["as", "well", "as"], ["and", "also"]):
            continue
        k = b.end
        lead = next((w for w in _SUPPORT_LEAD if tuple(tokens[k:k + len(w)]) == w), ())
        k += len(lead)
        on = next((w for w in _SUPPORT_ON if tuple(tokens[k:k + len(w)]) == w), None)
        if on is None or k + len(on) >= len(tokens) or tokens[k + len(on)] not in ("it", "them"):
            continue
        base = frozenset(a.candidates)
        if not any(vocab.scene.obj(i).on in base for i in b.candidates):
            continue  # nothing of B stands on A: left to the clause reader ("put the cup on it": a tower)
        if (tokens[k + len(on)] == "it") != (a.mode == "the" and a.count == 1):
            continue  # "it" for a plural phrase (or "them" for one object): the pronoun reader refuses it
        new = [*tokens[b.start:b.end], "that", "is", "on", *tokens[a.start:a.end]]
        notes.append(f"'{' '.join(tokens[b.start:k + len(on) + 1])}' -> '{' '.join(new)}' (by what stands on what)")
        return support_pronouns(tokens[:b.start] + new + tokens[k + len(on) + 1:], vocab, notes)
    return tokens
