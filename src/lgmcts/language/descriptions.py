"""Descriptions a scene does not record: materials, looks, sizes and states before a noun.

A scene records each object's name and colour, nothing else. People still describe objects by
what they are made of or how they look ("the tin mugs", "the wooden ruler", "the shiny fork") and
by size or state ("the big bowl", "the dirty plates"). :func:`drop_descriptions` reads them so that
none of them can pick the wrong object:

* **Looks** (``look_words`` in the word book: materials, "shiny", "old", ...) describe the objects
  the noun names: right before a scene noun (colour words may stand between) they are dropped, with a
  note. The noun phrase must still name its objects on its own: "the tin mug" among three mugs stays
  ambiguous and is refused as before.
* **Sizes** the scene's shapes tell apart ("the big brown parcel") are left to the reference reader
  (:mod:`lgmcts.language.sizes`: the clearly largest or smallest by volume, else refused).
* **Selecting words** (``selecting_words``: other sizes and states) may single some objects out, and the
  parser cannot see which: they are dropped only when the noun phrase names one object of the scene
  and is singular ("the dirty stapler" with one stapler). Otherwise ("the big bowl" among two, "the
  empty mugs") the instruction is refused, naming the candidates.
* **Contrasts**: two different such words on phrases that share objects ("the plastic water bottle
  and the metal water bottle") are refused: the scene cannot tell them apart. Phrases a colour tells
  apart ("the small red block on the big blue block") are read.
* **Generic nouns** ("the shiny things", "the wooden toys") are left alone, to be refused: there the
  word is all that says which objects are meant.

Ordinal words in a noun phrase ("the first two mugs", "the first of the mugs", "the last plate") pick
objects by an order the scene does not have: refused (never dropped as the filler "first" is elsewhere).

A word that is part of a scene name or colour ("the tin" in a sewing scene, "the rubber duck", "the
gold coin") is never touched.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("mug", "red"), ("mug", "blue"), ("stapler", "black")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> " ".join(drop_descriptions("put the tin mugs left of the dirty stapler".split(), v, []))
'put the mugs left of the stapler'
"""

from __future__ import annotations

from lgmcts.errors import ParseError
from lgmcts.language.sizes import SIZE_WORDS
from lgmcts.language import lexicon as lx, wordbook
from lgmcts.language.vocabulary import SceneVocabulary


def drop_descriptions(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """``tokens`` without the look and selecting words before scene nouns (see the module docstring);
    appends one note per dropped word to ``notes``; raises ParseError where a word could select."""
    _refuse_ordinals(tokens, vocab)
    looks, selecting = wordbook.word_set("look_words"), wordbook.word_set("selecting_words")
    present = set(tokens) & (looks | selecting)
    if not present:
        return tokens
    content = vocab.content_words()
    described: list[tuple[frozenset[int], str, str]] = []  # (ids, word, phrase)
    out: list[str] = []
    for k, t in enumerate(tokens):
        if t not in present or t in content or vocab.match_color([t], 0) is not None \
                or vocab.match_noun(tokens, k) is not None or t in SIZE_WORDS:  # sizes: the shapes say (sizes.py)
            out.append(t)
            continue
        head = _head(tokens, k + 1, vocab, looks | selecting)
        if head is None:  # no scene noun follows: left for the clause reader (refused there)
            out.append(t)
            continue
        ids, number, end = head
        phrase = " ".join(tokens[k:end])
        if t in selecting and (number == "pl" or len(ids) != 1):
            which = ", ".join(str(i) for i in sorted(ids))
            raise ParseError(f"'{phrase}': the scene records no size or state, so '{t}' could single out any of "
                             f"the objects [{which}] or mean all of them; the parser will not guess.",
                             remedy="Name the objects by colour or id, e.g. 'the red bowl' or 'object 3'.")
        before = next((b for b in described if b[0] & ids and b[1] != t), None)
        if before is not None:  # the colour does not tell them apart ("the small red block ... the big blue block" does)
            raise ParseError(f"'{before[2]}' and '{phrase}': the scene records no material, look, size or state, "
                             f"so the parser cannot tell these objects apart.",
                             remedy="Name them by colour or id, e.g. 'the blue water bottle' or 'object 9'.")
        described.append((ids, t, phrase))
        notes.append(f"'{t}' dropped: the scene records no {'size or state' if t in selecting else 'material or look'},"
                     f" and '{' '.join(tokens[k + 1:end])}' names the objects without it")
    return out


_ORDINALS = frozenset(("first", "second", "third", "fourth", "fifth", "last", "next", "final", "penultimate"))
_DETERMINERS = frozenset(("the", "a", "an", "this", "that", "my", "your", "our"))


def _refuse_ordinals(tokens: list[str], vocab: SceneVocabulary) -> None:
    """"the first two mugs", "the first of the mugs": an order of objects the scene does not have (first by
    what?). A ParseError; "first" is otherwise a filler ("first, stack the cups") and would be dropped."""
    for k, t in enumerate(tokens[1:-1], start=1):
        if t not in _ORDINALS or tokens[k - 1] not in _DETERMINERS:
            continue
        nxt = tokens[k + 1]
        if nxt in ("of", "one", "ones") or lx.parse_number(nxt) is not None or vocab.match_noun(tokens, k + 1) \
                is not None or vocab.match_color([nxt], 0) is not None:
            phrase = " ".join(tokens[k - 1:k + 2])
            raise ParseError(f"'{phrase}': '{t}' picks objects by an order the scene does not have (first from "
                             f"where?); the parser will not guess one.",
                             remedy="Name the objects by colour or id, e.g. 'the red mug' or 'object 2'.")


def _head(tokens: list[str], j: int, vocab: SceneVocabulary, words: frozenset[str]):
    """The scene noun after description and colour words from ``j``: ``(ids, number, end)``."""
    colour_ids = None
    while j < len(tokens):
        if tokens[j] in words:
            j += 1
            continue
        c = vocab.match_color(tokens, j)
        if c is None:
            break
        colour_ids = c[2] if colour_ids is None else colour_ids | c[2]  # "the red and blue mugs"
        j = c[0]
        if j < len(tokens) and tokens[j] in ("and", "or", ","):
            j += 1
    m = vocab.match_noun(tokens, j)
    if m is None:
        return None
    end, kind, number = m
    return kind if colour_ids is None else kind & colour_ids, number, end
