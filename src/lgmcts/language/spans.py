"""Marking a clause: pattern keys, spatial relation phrases, object references, "A on B".

Each function takes the clause's tokens and a ``reserved`` mask (True: the token already
belongs to a phrase) and returns the spans it found, marking them reserved, so that the
order of the calls decides which reading wins: pattern keys first ("in a ring" is the
circle even when the scene has a ring), then relation phrases, then object references in
what is left.

>>> from lgmcts.language.priors_db import prior_database
>>> toks = "put the cup to the left of and behind the bowl".split()
>>> reserved = [False] * len(toks)
>>> [(s, e, rel) for s, e, rel, _ in find_relations(toks, reserved, prior_database())]
[(3, 9, ('left', 'behind'))]
"""

from __future__ import annotations

from dataclasses import replace

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.grounding import ObjectRef, match_reference
from lgmcts.language.vocabulary import SceneVocabulary
from lgmcts.language.priors_db import PriorDatabase, PriorMatch

_PATTERN_PREFIX = frozenset(("in", "into", "as", "to", "form", "forming", "make", "making", "create", "creating",
                             "build", "building", "a", "an", "another", "single", "neat", "nice", "big", "small",
                             "perfect", "tidy", "straight", "long", "horizontal", "vertical", "tall", "large",
                             "little", "compact", "regular", "proper", "new", "second"))
_MAKE_VERBS = frozenset(("make", "making", "form", "forming", "create", "creating", "build", "building"))
# Keys with these words also name objects ("arrange the objects in a line"): embedding only.
_KEY_OBJECT_WORDS = frozenset(("them", "objects", "object", "the", "it", "they", "things", "each", "previous"))
_PATTERN_SUFFIX = frozenset(("shape", "pattern", "formation", "arrangement", "configuration", "form", "layout",
                             "of", "with", "from", "using", "out", "shaped"))
_ARTICLE_BEFORE_NOUN_KEY = frozenset(("a", "an", "another", "in", "into", "as", "single"))
_RELATION_START = frozenset(("to", "on", "at", "in", "directly", "just", "slightly", "immediately",
                             "towards", "toward"))
_RELATION_END = frozenset(("of", "side"))
_RELATION_ADVERBS = frozenset(("directly", "just", "slightly", "immediately", "exactly", "somewhere"))
_ON_PHRASES = (("on", "top", "of"), ("on", "to"), ("onto",), ("atop",), ("upon",), ("on",), ("over",),
               ("onto", "the", "top", "of"), ("on", "the", "top", "of"), ("onto", "top", "of"), ("up", "on"))
_UNDER_PHRASES = (("under",), ("underneath",), ("beneath",), ("below",), ("directly", "under"),
                  ("directly", "beneath"), ("right", "under"), ("just", "under"))
_ORDER = ("left", "right", "front", "behind")
_INTENSIFIED = frozenset(("behind", "in", "before", "beyond"))  # "right behind", "right in front of"
_SIDE_BEFORE = frozenset(("the", "to", "on", "at", "and", ",", "front", "back", "rear"))  # "to the right", "back right"


def words_of(tokens) -> str:
    return " ".join(t for t in tokens if t not in lx.PUNCT_TOKENS)


_KEY_CACHE: dict[tuple[int, bool], tuple] = {}


def _sorted_keys(db: PriorDatabase, *, spatial: bool) -> tuple:
    """Keys of ``db`` as token tuples, longest first (non-spatial keys naming objects left out)."""
    ck = (id(db), spatial)
    hit = _KEY_CACHE.get(ck)
    if hit is not None and hit[0] is db:
        return hit[1]
    if spatial:
        keys = sorted(((tuple(k.phrase.split()), k) for k in db.keys if k.pattern == "spatial" and k.relation),
                      key=lambda kv: -len(kv[0]))
    else:
        keys = sorted(((tuple(k.phrase.split()), k) for k in db.keys
                       if k.pattern != "spatial" and not _KEY_OBJECT_WORDS & set(k.phrase.split())),
                      key=lambda kv: -len(kv[0]))
    if len(_KEY_CACHE) > 16:
        _KEY_CACHE.clear()
    _KEY_CACHE[ck] = (db, tuple(keys))
    return tuple(keys)


def find_pattern_keys(tokens, vocab: SceneVocabulary, db: PriorDatabase, reserved: list[bool]):
    """Exact non-spatial keys of ``db`` in ``tokens``, longest first; marks them reserved."""
    keys = _sorted_keys(db, spatial=False)
    spans: list[tuple[int, int, PriorMatch]] = []
    n = len(tokens)
    present = set(tokens)
    for ktoks, key in keys:
        if not present.issuperset(ktoks):
            continue
        L = len(ktoks)
        for i in range(0, n - L + 1):
            if tuple(tokens[i:i + L]) != ktoks or any(reserved[i:i + L]):
                continue
            if vocab.is_noun_word(ktoks[-1]) and not (
                    (L > 1 and ktoks[-2] in _ARTICLE_BEFORE_NOUN_KEY)
                    or (i > 0 and tokens[i - 1] in _ARTICLE_BEFORE_NOUN_KEY)):
                continue  # "the ring" is an object; "in a ring" is the pattern
            s, e = i, i + L
            while s > 0 and not reserved[s - 1] and (tokens[s - 1] in _PATTERN_PREFIX
                                                      or (s == i and L == 1 and tokens[s - 1] == "one")):
                s -= 1  # "in a line", "into one row"
            while e < n and not reserved[e] and tokens[e] in _PATTERN_SUFFIX:
                if tokens[e] == "of" and e + 1 < n and tokens[e + 1] == "each":
                    break
                e += 1
            for k in range(s, e):
                reserved[k] = True
            spans.append((s, e, PriorMatch(key.pattern, (), key.phrase, 1.0, True)))
    spans.sort()
    return spans


def find_relations(tokens, reserved: list[bool], db: PriorDatabase):
    """Spatial relation phrases: exact spatial keys of ``db`` (longest first), then runs of
    direction words ("behind and to the right of"). Returns (start, end, relation, match)."""
    out = []
    n = len(tokens)
    for k in range(n - 1):  # "right behind": directly behind, or behind and to the right?
        if tokens[k] == "right" and tokens[k + 1] in _INTENSIFIED and (k == 0 or tokens[k - 1] not in _SIDE_BEFORE):
            side = "in front of" if tokens[k + 1] == "in" else tokens[k + 1]
            raise ParseError(f"'right {side}' could mean directly {side} or {side} and to the right; the parser "
                             f"will not pick one of the readings.",
                             remedy=f"Say '{side}' alone, or '{side} and to the right of'.")
    keys = _sorted_keys(db, spatial=True)
    present = set(tokens)
    for ktoks, key in keys:
        if not present.issuperset(ktoks):
            continue
        L = len(ktoks)
        for i in range(0, n - L + 1):
            if tuple(tokens[i:i + L]) == ktoks and not any(reserved[i:i + L]):
                e = i + L
                while e < n and tokens[e] in ("of", "than") and not reserved[e]:
                    e += 1
                s = i
                while s > 0 and tokens[s - 1] in _RELATION_ADVERBS and not reserved[s - 1]:
                    s -= 1
                for k in range(s, e):
                    reserved[k] = True
                out.append((s, e, key.relation, PriorMatch("spatial", key.relation, key.phrase, 1.0, True)))
    i = 0
    while i < n:
        if reserved[i] or tokens[i] not in lx.DIRECTION_WORDS:
            i += 1
            continue
        s, e = i, i + 1
        while s > 0 and not reserved[s - 1] and (tokens[s - 1] in lx.RELATION_GLUE or tokens[s - 1] in lx.DIRECTION_WORDS):
            s -= 1
        while e < n and not reserved[e] and (tokens[e] in lx.RELATION_GLUE or tokens[e] in lx.DIRECTION_WORDS):
            e += 1
        while s < i and tokens[s] not in _RELATION_START and tokens[s] not in lx.DIRECTION_WORDS:
            s += 1
        while e > i + 1 and tokens[e - 1] not in _RELATION_END and tokens[e - 1] not in lx.DIRECTION_WORDS:
            e -= 1
        dirs = [lx.DIRECTION_WORDS[t] for t in tokens[s:e] if t in lx.DIRECTION_WORDS]
        rel = tuple(r for r in ("left", "right", "front", "behind") if r in dirs)
        words = words_of(tokens[s:e])
        if {"left", "right"} <= set(rel) or {"front", "behind"} <= set(rel):
            raise ParseError(f"'{words}' names contradictory directions {list(rel)}.",
                             remedy="Use at most one of left/right and one of front/behind.")
        for k in range(s, e):
            reserved[k] = True
        out.append((s, e, rel, None))
        i = e
    out.sort(key=lambda r: r[0])
    return _merge_relations(tokens, out)


def _merge_relations(tokens, spans):
    """Join relation phrases separated only by "and"/"," ("behind" + "and" + "to the left of")."""
    merged: list = []
    for span in spans:
        if merged and all(t in ("and", ",") for t in tokens[merged[-1][1]:span[0]]):
            s0, _, rel0, m0 = merged[-1]
            rel = tuple(r for r in ("left", "right", "front", "behind") if r in rel0 or r in span[2])
            words = words_of(tokens[s0:span[1]])
            if {"left", "right"} <= set(rel) or {"front", "behind"} <= set(rel) or len(rel) > 2:
                raise ParseError(f"'{words}' names contradictory directions {list(rel)}.",
                                 remedy="Use at most one of left/right and one of front/behind.")
            merged[-1] = (s0, span[1], rel, None)
            continue
        merged.append(span)
    return merged


def find_refs(tokens, vocab: SceneVocabulary, reserved: list[bool]) -> list[ObjectRef]:
    """Object references in the unreserved stretches of ``tokens``, left to right."""
    refs: list[ObjectRef] = []
    i, n = 0, len(tokens)
    while i < n:
        if reserved[i]:
            i += 1
            continue
        j = i
        while j < n and not reserved[j]:
            j += 1
        stretch = tokens[i:j]
        k = 0
        while k < len(stretch):
            ref = match_reference(stretch, k, vocab)
            if ref is None or ref.end <= k:
                k += 1
                continue
            refs.append(replace(ref, start=ref.start + i, end=ref.end + i))
            k = ref.end
        i = j
    return refs


_LATE_EXCEPT = (("except", "for"), ("apart", "from"), ("other", "than"), ("save", "for"), ("except",),
                ("excluding",), ("besides",), ("but", "not"))


def late_exclusion(tokens, refs: list[ObjectRef], reserved: list[bool], vocab: SceneVocabulary) -> list[ObjectRef]:
    """"put all the cups in a line except the white one": an exclusion after the pattern phrase
    removes its objects from the one reference before it; the exclusion words are marked reserved.

    Only in a clause with one reference before the exclusion, whose candidates include all the
    excluded ones, or several joined by "and" of which exactly one holds the excluded objects ("the shells
    and the buckets in a circle but not the pink shell"; "except the red ones" after joined groups is refused
    before, by :mod:`lgmcts.language.discourse`); anything else is left alone (and refused later, naming the words).
    """
    for k in range(len(tokens)):
        for words in _LATE_EXCEPT:
            n = len(words)
            if tuple(tokens[k:k + n]) != words or any(reserved[k:k + n]):
                continue
            before = [r for r in refs if r.end <= k]
            after = [r for r in refs if r.start >= k + n]
            if not before or not after or after[0].start != k + n or any(r.mode != "all" for r in before):
                return refs
            if len(before) > 1 and not _one_unit(tokens, before):
                return refs
            head, ex = before[-1], [after[0]]
            j = ex[-1].end
            for r in after[1:]:  # "except the red one and the blue one"
                if all(t in (",", "and") for t in tokens[j:r.start]) and r.start > j:
                    ex.append(r)
                    j = r.end
                else:
                    break
            removed = set().union(*(r.candidates for r in ex))
            if len(before) > 1:  # "the shells and the buckets ... but not the pink shell": the one group holding it,
                # when no other group has an object of the excluded colour ("the mugs and the pots except the red
                # ones", read "the red pots" by the one-anaphora, could mean the red mug too: left to be refused)
                holders = [r for r in before if removed & set(r.candidates)]
                if len(holders) != 1:
                    return refs
                head = holders[0]
                colours = {vocab.scene.obj(i).color for i in removed}
                if any(vocab.scene.obj(i).color in colours for r in before if r is not head for i in r.candidates):
                    return refs
            if not removed or not removed <= set(head.candidates) or not set(head.candidates) - removed:
                return refs
            for i in range(k, k + n):
                reserved[i] = True
            for i in range(k + n, j):  # the excluded references are read: their words are taken
                reserved[i] = True
            if k > 0 and tokens[k - 1] == ",":
                reserved[k - 1] = True
            left = tuple(c for c in head.candidates if c not in removed)
            note = f"'{' '.join(tokens[k:j])}' removed {sorted(removed)} from '{head.words}'"
            new_head = replace(head, candidates=left, notes=head.notes + (note,))
            return [new_head if r is head else r for r in refs if r not in ex]
    return refs


def _one_unit(tokens, refs: list[ObjectRef]) -> bool:
    """Whether ``refs`` are noun phrases joined by "and" / "," only ("the shells and the buckets")."""
    return all(r.start > p.end and set(tokens[p.end:r.start]) <= {"and", ","} for p, r in zip(refs, refs[1:]))


def find_on_pair(tokens, refs: list[ObjectRef], reserved: list[bool]) -> tuple[int, int, bool] | None:
    """"A on (top of) B" or "A under B" between two references: ``(start, end, under)`` of the
    words between them, or None. ``under``: A goes below B ("put the red block under the blue one")."""
    for a, b in zip(refs, refs[1:]):
        gap = tuple(tokens[a.end:b.start])
        if any(reserved[k] and tokens[k] not in _ON_LEAD_WORDS for k in range(a.end, b.start)):
            continue  # "A stacked on B": the tower word may sit in the gap (the pair is the tower)
        lead = 0  # "the red block goes on top of the blue block", "A should be stacked on B"
        while lead < len(gap) - 1 and gap[lead] in _ON_LEAD_WORDS:
            lead += 1
        core = gap[lead:]
        if core in _ON_PHRASES or core in _UNDER_PHRASES:
            for k in range(a.end, b.start):
                reserved[k] = True
            return a.end, b.start, core in _UNDER_PHRASES
    return None


# Words of a description before "on (top of)" / "under": they say the same as "put".
_ON_LEAD_WORDS = frozenset(("goes", "go", "is", "be", "should", "must", "needs", "need", "to", "has", "have",
                            "stacked", "stack", "stacking", "pile", "piled", "placed", "put", "set", "sitting", "sits", "sit", "resting", "rests", "rest",
                            "stands", "standing", "piled", "lying", "lies", "ends", "end", "up", "gets", "get",
                            "will", "would", "can", "could"))


def widen_pattern(span, unplaced, tokens, covered, db: PriorDatabase):
    """Words stuck to a pattern phrase ("in a lengthwise queue"): match the whole phrase with
    the prior database; keep it only when it names the same prior. Returns (matched, unplaced)."""
    s, e, m, words = span
    idx = sorted({k for k, _ in unplaced} | set(range(s, e)))
    lo, hi = idx[0], idx[-1] + 1
    gap = [k for k in range(lo, hi) if k not in idx]
    if any(covered[k] and not (s <= k < e) and not lx.is_filler(tokens[k]) for k in gap) or \
            any(not lx.is_filler(tokens[k]) for k in gap if not covered[k]):
        return [span], unplaced
    if any(covered[k] and not (s <= k < e) for k in range(lo, hi) if k not in {i for i, _ in unplaced}):
        return [span], unplaced  # an object reference sits between the words and the pattern
    phrase = words_of(tokens[lo:hi])
    core = [t for t in tokens[lo:hi] if t not in lx.PUNCT_TOKENS]
    while len(core) > 1 and core[-1] in ("with", "of", "from", "using", "out"):
        core.pop()  # "another circular loop with (the cups)": the glue before the objects is no shape word
    while len(core) > 1 and core[0] in _MAKE_VERBS:
        core.pop(0)  # "make another circular loop": the verb is no shape word either
    try:
        wide = db.match(" ".join(core))
    except ParseError:
        return [span], unplaced
    if (wide.pattern, wide.relation) != (m.pattern, m.relation):
        return [span], unplaced
    return [(lo, hi, wide, phrase)], []


def raise_unplaced(unplaced, tokens, vocab: SceneVocabulary, clause: str) -> None:
    words = [t for _, t in unplaced]
    names = sorted({o.name for o in vocab.scene.objects})
    raise ParseError(f"could not place the words {words} in '{clause}': they are no object name, colour or "
                     f"pattern word the parser knows.",
                     remedy=f"Refer to objects by name, colour or id (the scene has: {', '.join(names) or 'no objects'})"
                            f" and use a pattern such as 'in a line', 'in a circle', 'in a rectangle', 'stack', "
                            f"'left of', 'behind'.")
