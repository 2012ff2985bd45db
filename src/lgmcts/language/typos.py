"""Typo tolerance: unknown words corrected to a scene name, colour or lexicon word, or left alone.

:func:`correct_tokens` looks at every token that is no word the parser knows and compares it
with the *target words* (the scene's names and colours, direction, pattern and order words)
by optimal-string-alignment distance (rapidfuzz: one edit per insertion, deletion,
substitution or swap of neighbours). A token is corrected only when

* it is no ordinary English word (:data:`lgmcts.language.lexicon.COMMON_WORDS`: "spaced" is never
  "stacked", "orderly" never "order");
* it has at least ``MIN_TYPO_LEN`` letters and is no number (a 3-letter token only when
  two letters are swapped or one is left out: "teh", "pnk", never "cap" for "cup");
* the best target is within ``max_edits(len)`` edits (1 up to 5 letters, 2 from 6);
* one word that is the token with two neighbouring letters swapped wins over rivals by other edits
  ("plaets" is "plates", not "plants"; "pnes" is "pens", not "phones"), unless a rival is a direction
  word and it is not, or the other way round;
* no rival (another word, not merely another form of the same word) comes close: a rival
  at the same distance whose similarity (rapidfuzz ``fuzz.ratio``) is within
  ``RIVAL_MARGIN`` of the best one (any rival at the same distance when one of the two is a
  direction word and the other is not: "balck" is "back" or "black"), or a rival one edit further that is *more* similar
  ("botl": "bowl" by one edit, "bottle" by two but closer in letters), makes the token
  ambiguous; it is left alone (the parser then refuses it, naming the word) and the
  candidates are recorded.

A tie is resolved by the grammar only where one reading fits: between a determiner ("the",
"a", ...) and a scene noun only a colour fits ("the balck star" is "the black star": "back"
cannot stand there), so when exactly one candidate is a colour and the caller says which
words are colours and nouns, that one is taken (recorded); before the second word of a scene name only the name's first word
fits ("the pil bottles": 'pill' or 'pile', and the scene has pill bottles). Right before "of" only a side fits
("to the lft of": 'left' or the verb 'lift'), so a direction word against rivals that are no
colour and no noun is taken. Anywhere else ("move it balck", "to the balck of the cup": a colour
rival) the tie stays refused.

Every correction is recorded ("'blokcs' read as 'blocks' (1 edit)") for the evidence.

>>> correct_tokens(["put", "the", "blokcs", "in", "a", "row"], frozenset({"blocks", "block", "row"}))[0]
['put', 'the', 'blocks', 'in', 'a', 'row']
>>> correct_tokens(["botl"], frozenset({"bowl", "bottle"}))[1]
["'botl' could be 'bottle' or 'bowl': not corrected"]
"""

from __future__ import annotations

from rapidfuzz import fuzz
from rapidfuzz.distance import OSA

from lgmcts.language import lexicon as lx

MIN_TYPO_LEN = 3  # letters: shorter tokens (articles, letter names) are never corrected
RIVAL_MARGIN = 5.0  # fuzz.ratio points: a rival this close to the best candidate makes a tie


def max_edits(length: int) -> int:
    """Edits allowed for a token of ``length`` letters."""
    return 1 if length <= 5 else 2


def _lemma(word: str) -> str:
    return lx.PATTERN_WORD_FAMILIES.get(word) or lx.singular(word)


def _tie_by_grammar(token: str, options: tuple[str, ...], prev: str, nxt: str, colors: frozenset[str],
                    nouns: frozenset[str], note: str,
                    names: frozenset[tuple[str, str]] = frozenset()) -> tuple[str | None, str]:
    """A tie between a determiner and a scene noun: the one colour among ``options``, if exactly one;
    before "of", the one direction word when every rival is a verb (no colour or noun); before the
    second word of a scene name, the one option that is its first word ("the pil bottles")."""
    if nxt == "of":  # "to the lft of": 'left' or the verb 'lift'; only a side stands before 'of'
        sides = [o for o in options if o in lx.DIRECTION_WORDS]
        if len(sides) == 1 and not any(o in colors or o in nouns for o in options):
            return sides[0], (f"'{token}' could be {' or '.join(repr(o) for o in options)}; before 'of' only "
                              f"the direction fits: read as '{sides[0]}'")
        return None, note
    named = [o for o in options if (o, nxt) in names]
    if len(named) == 1:  # "the pil bottles": 'pill' or 'pile'; only "pill bottles" names objects of the scene
        return named[0], (f"'{token}' could be {' or '.join(repr(o) for o in options)}; before '{nxt}' only "
                          f"'{named[0]} {nxt}' names objects of the scene: read as '{named[0]}'")
    if prev not in _DETERMINERS or nxt not in nouns:
        return None, note
    fits = [o for o in options if o in colors]
    if len(fits) != 1:
        return None, note
    return fits[0], (f"'{token}' could be {' or '.join(repr(o) for o in options)}; between '{prev}' and the noun "
                     f"'{nxt}' only the colour fits: read as '{fits[0]}'")


def correct_word(token: str, targets: frozenset[str]) -> tuple[str | None, str]:
    """``(correction or None, note)`` for one unknown token (see module docstring)."""
    fix, note, _ = _choose(token, targets)
    return fix, note


def _choose(token: str, targets: frozenset[str]) -> tuple[str | None, str, tuple[str, ...]]:
    """``(correction or None, note, the tied candidates when it is a tie)``."""
    if len(token) < MIN_TYPO_LEN or not token.isalpha():
        return None, "", ()
    limit = max_edits(len(token))
    scored = []
    for w in targets:
        if abs(len(w) - len(token)) > limit + 1:
            continue
        d = OSA.distance(token, w, score_cutoff=limit + 1)
        if d <= limit + 1:
            scored.append((d, -fuzz.ratio(token, w), w))
    if not scored:
        return None, "", ()
    scored.sort()
    best_d, best_neg_ratio, best = scored[0]
    if best_d > limit or (len(token) == MIN_TYPO_LEN and best_d > 0 and sorted(token) != sorted(best)
                          and not _dropped_letter(token, best)):
        return None, "", ()  # 3-letter tokens: only swapped letters ("teh") or one dropped letter ("pnk")
    swaps = [(d, neg, w) for d, neg, w in scored if d == 1 and _swapped_neighbours(token, w)]
    if best_d == 1 and len({_lemma(w) for _, _, w in swaps}) == 1:
        # one word with two neighbouring letters swapped ("plaets": "plates", not "plants" by a changed letter;
        # "pnes": "pens", not "phones" by two added ones) is the reading, unless a rival's stakes differ
        best_d, best_neg_ratio, best = swaps[0]
        scored = [swaps[0]] + [x for x in scored if x != swaps[0] and (x in swaps or _stakes(best, x[2]))]
    best_ratio = -best_neg_ratio
    rivals = [w for d, neg, w in scored[1:] if _lemma(w) != _lemma(best) and (
        (d == best_d and (-neg >= best_ratio - RIVAL_MARGIN or _stakes(best, w)))
        or (d == best_d + 1 and -neg > best_ratio))]
    if rivals:
        options = sorted({best, *rivals})
        return None, f"'{token}' could be {' or '.join(repr(o) for o in options)}: not corrected", tuple(options)
    same = [w for d, neg, w in scored if d == best_d and _lemma(w) == _lemma(best)]
    if len(same) > 1:  # "boxs": box or boxes; keep the plural when the token ends in s
        plural = [w for w in same if w != _lemma(w)]
        swapped = [w for w in same if sorted(w) == sorted(token)]  # "packest": every letter of "packets"
        best = swapped[0] if len(swapped) == 1 else plural[0] if token.endswith("s") and plural else _lemma(best)
    return best, f"'{token}' read as '{best}' ({best_d} edit{'s' if best_d != 1 else ''})", ()


def _stakes(best: str, rival: str) -> bool:
    """A direction word against a word of another kind ("balck": "back" or "black"): a tie at the
    same distance whatever the letters say, since reading the wrong one moves objects elsewhere."""
    return (best in lx.DIRECTION_WORDS) != (rival in lx.DIRECTION_WORDS)


def _swapped_neighbours(token: str, word: str) -> bool:
    """``token`` is ``word`` with two neighbouring letters swapped ("pnes" for "pens")."""
    return len(token) == len(word) and any(
        token[:k] + token[k + 1] + token[k] + token[k + 2:] == word for k in range(len(token) - 1))


def _dropped_letter(token: str, word: str) -> bool:
    """``token`` is ``word`` with one letter left out."""
    return len(word) == len(token) + 1 and any(word[:k] + word[k + 1:] == token for k in range(len(word)))


_DETERMINERS = frozenset(("the", "a", "an", "this", "that", "these", "those", "each", "every", "one", "any",
                          "both", "all", "two", "three", "four"))


def correct_tokens(tokens: list[str], targets: frozenset[str], known: frozenset[str] = frozenset(), *,
                   colors: frozenset[str] = frozenset(), nouns: frozenset[str] = frozenset(),
                   names: frozenset[tuple[str, str]] = frozenset()) -> tuple[list[str], list[str]]:
    """Tokens with typos corrected, and one note per correction or refused correction.

    Args:
        tokens: normalised tokens (:func:`lgmcts.language.lexicon.tokenize`).
        targets: words a typo may be corrected to.
        known: further words that are never corrected (fillers, verbs, ...).
        colors, nouns: the scene's colour words and noun words (for a tie between a determiner
            and a noun, see the module docstring); empty: no tie is resolved.
        names: the first two words of the scene's names of two or more words, the second also in
            the plural (("pill", "bottle"), ("pill", "bottles")): a tie before a second word is
            resolved to the one option that starts such a name.
    """
    out, notes = [], []
    cache: dict[str, tuple[str | None, str, tuple[str, ...]]] = {}
    for k, t in enumerate(tokens):
        if t in targets or t in known or t in lx.COMMON_WORDS or t in lx.PUNCT_TOKENS or not t.isalpha():
            out.append(t)
            continue
        if t not in cache:
            cache[t] = _choose(t, targets)
        fix, note, options = cache[t]
        if fix is None and options:
            fix, note = _tie_by_grammar(t, options, out[-1] if out else "",
                                        tokens[k + 1] if k + 1 < len(tokens) else "", colors, nouns, note, names)
        if note and note not in notes:
            notes.append(note)
        out.append(fix if fix is not None else t)
    return out, notes
