"""Negated clauses: "do not move X" and its paraphrases become ``keep`` goals; others are refused.

:func:`read_keep` reads one clause as a keep goal when it has one of these forms (``REFS``:
object references joined by "and"/","; ``TAIL``: "where it is", "in place", "alone", ...
from :data:`lgmcts.language.lexicon.KEEP_TAILS`):

* ``do not | don't | never  VERB  REFS``  with VERB one of move, touch, disturb, shift, ...;
* ``without  VERB-ing  REFS``  ("stack the blocks without touching the phone");
* ``leave | keep  REFS  TAIL``  ("leave the bowl where it is", "keep the bottle in place");
* ``REFS  (must | should)? stay | remain  TAIL?``  ("the red bowl stays where it is");
* ``(make sure)? REFS  (must | should | does)? not | never  (be)? VERB  TAIL?``  ("the phones must not
  move", "make sure the heart does not move", "the cups should not be touched");

and "anything else" / "everything else" / "the rest" in place of REFS: every object that no
other goal of the instruction names. :func:`negation_words` finds negation words a clause
still has once its references are read ("the blocks that are not red" is a reference, not
a negation); the parser refuses such a clause rather than reading it without its "not".

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> objs = (SceneObject(0, "cup", "red", Box((0.04, 0.04, 0.04)), Pose2D(0.4, 0.0, 0.0)),)
>>> k = read_keep("do not move the cup".split(), SceneVocabulary(Scene(Workspace(), objs)))
>>> [r.candidates for r in k.refs], k.rest
([(0,)], False)
"""

from __future__ import annotations

from dataclasses import dataclass

from lgmcts.language import lexicon as lx
from lgmcts.language.grounding import ObjectRef
from lgmcts.language.vocabulary import SceneVocabulary
from lgmcts.language.spans import find_refs

_LEAD_FILLERS = frozenset(("and", "but", ",", "please", "pls", "plz", "also", "just", "however", "so", "kindly", "then",
                           "while", "you", "now", "ok", "okay"))
_TRAIL_FILLERS = frozenset(("please", "pls", "plz", "at", "all", "though", "either", ",", "!", ".", "?", "anyway",
                            "for", "me", "thanks", "thank", "you"))
# "could you / can you / would you (please)": a polite question around the keep clause ("can" alone may be an object)
_QUESTION_MODALS = frozenset(("could", "can", "would", "will"))
_NEGATORS = (("do", "not"), ("dont",), ("never",), ("please", "do", "not"), ("do", "never"), ("you", "must", "not"),
             ("must", "not"), ("should", "not"), ("try", "not", "to"), ("make", "sure", "not", "to"),
             ("be", "careful", "not", "to"), ("careful", "not", "to"), ("not",),
             # "no need to move X", "there is no need to touch X", "do not bother moving X", "you need not move X"
             ("no", "need", "to"), ("there", "is", "no", "need", "to"), ("there", "is", "no"), ("no",),
             ("do", "not", "bother"), ("dont", "bother"), ("no", "point"), ("there", "is", "no", "point"),
             ("do", "not", "need", "to"), ("need", "not"), ("you", "need", "not"), ("you", "do", "not", "need", "to"),
             ("there", "is", "no", "need", "for", "you", "to"), ("no", "need", "for", "you", "to"),
             ("do", "not", "have", "to"), ("you", "do", "not", "have", "to"))
_MODALS = frozenset(("must", "should", "will", "has", "have", "to", "needs", "need", "can", "shall"))


@dataclass(frozen=True)
class KeepClause:
    """A clause read as a keep goal.

    Attributes:
        refs: the kept objects' references (empty when ``rest``).
        rest: "anything else": every object the instruction's other goals do not name.
        words: the words that made it a keep goal ("do not move").
    """

    refs: tuple[ObjectRef, ...]
    rest: bool
    words: str


def _strip(tokens: list[str]) -> list[str]:
    toks = list(tokens)
    while toks and (toks[0] in _LEAD_FILLERS or (toks[0] in _QUESTION_MODALS and toks[1:2] == ["you"])
                    or (toks[0] in _MODALS | _QUESTION_MODALS and toks[1:2] and toks[1] in lx.KEEP_LEAD_VERBS)):
        toks = toks[1:]  # "could you ...", "(you) can leave X alone"
    while toks and toks[-1] in _TRAIL_FILLERS:
        toks = toks[:-1]
    return toks


def _objects(toks: list[str], vocab: SceneVocabulary) -> tuple[tuple[ObjectRef, ...], bool] | None:
    """The kept objects of ``toks``: every token must belong to a reference or join two."""
    if tuple(toks) in lx.ELSE_PHRASES:
        return (), True
    if not toks:
        return None
    refs = find_refs(toks, vocab, [False] * len(toks))
    if not refs:
        return None
    covered = [False] * len(toks)
    for r in refs:
        for k in range(r.start, r.end):
            covered[k] = True
    if any(not c and t not in ("and", ",", "or", "nor") for t, c in zip(toks, covered)):  # "do not move A nor B"
        return None
    return tuple(refs), False


def _tail_at(toks: list[str], k: int) -> int | None:
    for tail in sorted(lx.KEEP_TAILS, key=len, reverse=True):
        if tuple(toks[k:k + len(tail)]) == tail:
            return k + len(tail)
    return None


# a wish before objects and a keep tail: "i would like X left alone", "we want X (kept) where they are"
_WISH_LEADS = (("i", "would", "like"), ("i", "would", "prefer"), ("i", "want"), ("we", "want"), ("we", "would", "like"),
               ("i", "need"), ("we", "need"), ("i", "would", "love"))
_WISH_PARTICIPLES = frozenset(("left", "kept"))


def _wished_kept(toks: list[str], vocab: SceneVocabulary) -> KeepClause | None:
    """"i would like X left alone": a wish whose object is kept, when a participle ("left", "kept") or the tail
    itself ("untouched", "where they are") follows the objects and the tail ends the clause."""
    lead = next((w for w in _WISH_LEADS if tuple(toks[:len(w)]) == w), None)
    if lead is None:
        return None
    for k in range(len(toks) - 1, len(lead), -1):
        if _tail_at(toks, k) != len(toks):
            continue
        end = k - 1 if toks[k - 1] in _WISH_PARTICIPLES else k
        if toks[end:k] == [] and toks[k] in ("put", "be", "still"):
            continue  # "i want X put ...", "i want X still": no keep without the participle
        got = _objects(toks[len(lead):end], vocab)
        if got is not None:
            return KeepClause(got[0], got[1], " ".join((*lead, *toks[end:])))
    return None


def read_keep(tokens: list[str], vocab: SceneVocabulary) -> KeepClause | None:
    """The clause as a keep goal, or None when it is not one (see the module docstring)."""
    toks = _strip(tokens)
    if not toks:
        return None
    for neg in sorted(_NEGATORS, key=len, reverse=True):
        n = len(neg)
        if tuple(toks[:n]) == neg and n < len(toks) and toks[n] in lx.KEEP_NEGATED_VERBS:
            j = n + 1
            while j < len(toks) and toks[j] in ("up", "around", "over", "away", "at", "with"):
                j += 1
            end = len(toks)
            for k in range(j, len(toks)):
                e = _tail_at(toks, k)
                if e == len(toks):
                    end = k
                    break
            got = _objects(toks[j:end], vocab)
            if got is not None:
                return KeepClause(got[0], got[1], " ".join(toks[:n + 1]))
    if toks[0] == "without" and len(toks) > 2 and toks[1] in lx.KEEP_NEGATED_VERBS:
        got = _objects(toks[2:], vocab)
        if got is not None:
            return KeepClause(got[0], got[1], " ".join(toks[:2]))
    if toks[0] in lx.KEEP_LEAD_VERBS:
        for k in range(len(toks) - 1, 1, -1):
            if _tail_at(toks, k) == len(toks):
                got = _objects(toks[1:k], vocab)
                if got is not None:
                    return KeepClause(got[0], got[1], f"{toks[0]} ... {' '.join(toks[k:])}")
    wished = _wished_kept(toks, vocab)
    if wished is not None:
        return wished
    subject = _subject_negated(toks, vocab)
    if subject is not None:
        return subject
    for k, t in enumerate(toks):
        if t in lx.KEEP_STAY_VERBS and k > 0:
            s = k
            while s > 0 and toks[s - 1] in _MODALS:
                s -= 1
            rest = toks[k + 1:]
            if rest and rest != ["put"] and _tail_at(toks, k + 1) != len(toks):
                return None
            got = _objects(toks[:s], vocab)
            if got is not None:
                return KeepClause(got[0], got[1], " ".join(toks[s:]))
            return None
    return None


def _subject_negated(toks: list[str], vocab: SceneVocabulary) -> KeepClause | None:
    """``(make sure)? REFS (must|should|does|...)? not (be)? VERB TAIL?``: "the phones must not move",
    "make sure the heart does not move", "the cups should not be touched"."""
    if toks[:2] in (["make", "sure"], ["be", "sure"]) or toks[:1] == ["ensure"]:
        toks = toks[2:] if toks[0] != "ensure" else toks[1:]
        if toks[:1] == ["that"]:
            toks = toks[1:]
    for k, t in enumerate(toks):
        if t not in ("not", "never") or k == 0:
            continue
        s = k
        while s > 0 and toks[s - 1] in _MODALS | _AUX:
            s -= 1
        j = k + 1
        while j < len(toks) and toks[j] in ("be", "get", "been"):
            j += 1
        if j >= len(toks) or toks[j] not in lx.KEEP_NEGATED_VERBS | _MOVE_FORMS:
            return None
        e = j + 1
        while e < len(toks) and toks[e] in ("at", "all", "around", "an", "inch", "ever"):
            e += 1
        if e < len(toks) and _tail_at(toks, e) != len(toks):
            return None
        got = _objects(toks[:s], vocab)
        if got is None:
            return None
        return KeepClause(got[0], got[1], " ".join(toks[s:j + 1]))
    return None


_AUX = frozenset(("does", "do", "did", "may", "could", "would", "is", "are"))
_MOVE_FORMS = frozenset(("moves", "touches", "shifts", "budges", "budged", "shifted", "relocated", "displaced"))


def negation_words(tokens: list[str], covered: list[bool]) -> list[str]:
    """Negation words of a clause outside its object references."""
    return [t for t, c in zip(tokens, covered) if not c and t in lx.NEGATION_WORDS]
