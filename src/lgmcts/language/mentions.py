"""Clauses that only bring objects up: "pick up the cup", "take the soap off the dish".

"Take the white packet off the seed tray and put it left of the tray" asks for one goal: the
packet moves left of the tray. Its first clause names the packet (the object taken, which "it"
stands for) and the tray (where it comes from: a *source*, no antecedent of a later pronoun).

* :func:`is_source` tells whether a noun phrase starting at a position is the source of a take
  verb ("off the dish", "from the tray", "out of the jar" in a clause with "take", "lift", ...).
* :func:`is_mention_clause` tells whether a clause, given its references and the words the
  parser did not place, only mentions objects that a later pronoun resolved to (so it asks for
  nothing of its own).
* :func:`agrees_with_either` is true for a phrase like "the secateurs": a plural-only noun
  (:func:`lgmcts.language.wordbook.is_plural_only`) naming one object agrees with "it" and "them".

>>> is_source("take the soap off the dish".split(), 4)
True
>>> is_source("put the soap left of the dish".split(), 5)
False
"""

from __future__ import annotations

from lgmcts.language import lexicon as lx, wordbook

_SOURCE_WORDS = (("off", "of"), ("out", "of"), ("off",), ("from",), ("away", "from"))
_TAKE_VERBS = frozenset(("take", "taking", "lift", "lifting", "remove", "removing", "pick", "picking", "grab",
                         "grabbing", "get", "getting", "unstack", "unstacking", "move", "moving"))
_BOUNDARY = frozenset((",", ";", ".", ":", "!", "?", "and", "then", "but"))
# words a mention clause may have besides its references: "pick up", "take ... off", "lift ... out of"
_MENTION_GLUE = frozenset(("up", "at", "of", "hold", "off", "from", "out", "away"))


def _source_start(tokens: list[str], start: int) -> int | None:
    """Where the source words before the phrase at ``start`` begin, or None."""
    for words in _SOURCE_WORDS:
        n = len(words)
        if start >= n and tuple(tokens[start - n:start]) == words:
            return start - n
    return None


def is_source(tokens: list[str], start: int) -> bool:
    """True when the noun phrase at ``start`` follows "off"/"from"/"out of" in a clause with a take verb."""
    s = _source_start(tokens, start)
    if s is None:
        return False
    k = s - 1
    while k >= 0 and tokens[k] not in _BOUNDARY:
        if tokens[k] in _TAKE_VERBS:
            return True
        k -= 1
    return False


def is_mention_clause(tokens: list[str], refs, rest: list[str], antecedents: frozenset[str]) -> bool:
    """True for a clause that only mentions objects a later pronoun stands for.

    Args:
        tokens: the clause's tokens; refs: its object references, left to right.
        rest: its words that are no reference and no filler.
        antecedents: the words of every phrase a pronoun of the instruction was resolved to.
    """
    if not refs or not rest or not any(t in lx.MENTION_VERBS for t in rest):
        return False
    if not all(t in lx.MENTION_VERBS or t in lx.VERBS or t in _MENTION_GLUE for t in rest):
        return False
    if " ".join(t for t in tokens[refs[0].start:refs[-1].end] if t not in lx.PUNCT_TOKENS) in antecedents:
        return True  # "pick up the cup and the bowl (and put them ...)"
    return refs[0].words in antecedents and all(is_source(tokens, r.start) for r in refs[1:])


def agrees_with_either(ref, scene=None) -> bool:
    """True for one object named by a plural-form noun: "it" and "them" both fit.

    The noun is plural-only (:func:`lgmcts.language.wordbook.is_plural_only`: "the secateurs"), or,
    given the ``scene``, the object's own name ends in the plural-form word written ("the headphones",
    "the flip flops": a scene object named so is one thing with a plural name).
    """
    if ref is None or len(ref.candidates) != 1 or not ref.words:
        return False
    last = ref.words.split()[-1]
    if wordbook.is_plural_only(last):
        return True
    if scene is None:
        return False
    name = lx.name_tokens(scene.obj(ref.candidates[0]).name)
    return bool(name) and name[-1] == last and lx.singular(last) != last


def noun_units(tokens: list[str], refs) -> list[tuple[int, int, bool, tuple]]:
    """Noun phrases joined by "and"/"," as one plural unit: ``(start, end, plural, refs)``.

    ``refs`` are object references in order (``start``/``end`` token spans); a unit is plural when it
    joins several phrases or its one phrase means several objects ("all", a number).
    """
    units: list[list] = []
    for r in refs:
        gap = tokens[units[-1][-1].end:r.start] if units else []
        if gap and set(gap) <= {"and", ","} and len(gap) <= 2:
            units[-1].append(r)
        else:
            units.append([r])
    return [(u[0].start, u[-1].end, len(u) > 1 or u[0].mode == "all" or (u[0].count or 1) > 1, tuple(u))
            for u in units]
