"""The offline parser: rule-based, deterministic, no network (the default backend).

How an instruction becomes goals:

1. **Split** at sentence punctuation, ``;``, ``:`` and the words *then*, *while*, *also*,
   *meanwhile*, *additionally* (with any ``and``/``,`` around them). A piece that does not
   parse as one clause is split again at ``,``/``and`` where both sides parse
   ("put the bowls in a line and the cups in a circle").
2. **Mark pattern words** in a clause: keys of the prior database ("in a row", "stack",
   "on top of each other", any key of a user-registered pattern), spatial relation phrases
   (runs of direction words such as "behind and to the right of"), and "on (top of)" between
   two objects (a two-object tower, the first object at the bottom).
3. **Ground object references** in the remaining words (:mod:`lgmcts.language.grounding`).
4. Words still left are verbs and fillers, or else: with a pattern already found they are an
   error naming them; without one they are the pattern phrase and go to the prior database's
   Sentence-BERT matching (:meth:`PriorDatabase.match`).
5. **Resolve** quantifiers deterministically and record every choice in the evidence:
   ``one X`` as an anchor takes the lowest id among the candidates that this goal does not
   move, preferring objects no goal moves (a static anchor); ``two of the X`` moved takes the
   lowest ids not used elsewhere. An anchor that is also among the moved objects of its goal
   is removed from that goal's objects.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("block", "red"), ("block", "blue"), ("bowl", "red")]))
>>> r = OfflineParser().parse("put the blocks in a row, then the bowl behind one block", Scene(Workspace(), objs))
>>> [g.to_dict() for g in r.goals]
[{'pattern': 'line', 'objects': [0, 1]}, {'pattern': 'spatial', 'objects': [2], 'relation': ['behind'], 'anchor': 0}]
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from lgmcts.errors import GoalError, ParseError
from lgmcts.goals import Goal, GoalSet
from lgmcts.language import lexicon as lx
from lgmcts.language.base import GoalEvidence, ParseResult
from lgmcts.language.grounding import ObjectRef, SceneVocabulary, match_reference
from lgmcts.language.priors_db import PriorDatabase, PriorMatch, SentenceEmbedder, prior_database
from lgmcts.patterns import validate_goals
from lgmcts.scene.model import Scene

MAX_INSTRUCTION_CHARS = 4000  # longer instructions are refused, not truncated
MAX_SPLIT_POINTS = 24  # commas/"and" per sentence; the clause search is quadratic in them
_SPLIT_WORDS = ("then", "while", "also", "meanwhile", "additionally", "afterwards", "simultaneously")
_HARD_PUNCT = (";", ".", "!", "?", ":")
_PATTERN_PREFIX = frozenset(("in", "into", "as", "to", "form", "forming", "make", "making", "create", "creating",
                             "build", "building", "a", "an", "another", "single", "neat", "nice", "big", "small",
                             "perfect", "tidy", "straight", "long", "horizontal", "vertical", "tall", "large",
                             "little", "compact", "regular", "proper", "new", "second"))
# Keys with these words also name objects ("arrange the objects in a line"): embedding only.
_KEY_OBJECT_WORDS = frozenset(("them", "objects", "object", "the", "it", "they", "things", "each", "previous"))
_PATTERN_SUFFIX = frozenset(("shape", "pattern", "formation", "arrangement", "configuration", "form", "layout",
                             "of", "with", "from", "using", "out", "shaped"))
_ARTICLE_BEFORE_NOUN_KEY = frozenset(("a", "an", "another", "in", "into", "as", "single"))
_RELATION_START = frozenset(("to", "on", "at", "in", "directly", "just", "slightly", "immediately",
                             "towards", "toward"))
_RELATION_END = frozenset(("of", "side"))
_RELATION_ADVERBS = frozenset(("directly", "just", "slightly", "immediately", "exactly", "somewhere"))
_ON_PHRASES = (("on", "top", "of"), ("on", "to"), ("onto",), ("atop",), ("upon",), ("on",), ("over",))
_CONJ_WORDS = frozenset((",", "and", "plus", "with"))


@dataclass(frozen=True)
class _Draft:
    """One goal before its references are resolved to ids."""

    clause: str
    pattern: str
    relation: tuple[str, ...]
    pattern_words: str
    match: str
    relation_words: str
    moved: tuple[ObjectRef, ...]
    anchor: ObjectRef | None = None
    pair_tower: bool = False  # "A on top of B": tower (B, A...)
    inherited: bool = False  # the moved objects come from the previous clause


def _words(tokens) -> str:
    return " ".join(t for t in tokens if t not in lx.PUNCT_TOKENS)


class OfflineParser:
    """Rule-based parser. See the module docstring for the algorithm.

    Args:
        database: the prior database; default: built from the pattern registry at each parse.
        embedder: Sentence-BERT embedder for unknown phrases (default: the shared lazy one).
    """

    name = "offline"

    def __init__(self, *, database: PriorDatabase | None = None, embedder: SentenceEmbedder | None = None) -> None:
        self._database = database
        self._embedder = embedder

    # -- entry point ---------------------------------------------------------------------
    def parse(self, instruction: str, scene: Scene) -> ParseResult:
        """Goals for ``instruction`` in ``scene``; raises ParseError naming unplaced words."""
        if not isinstance(instruction, str):
            raise ParseError(f"the instruction must be text, got {type(instruction).__name__}.",
                             remedy="Pass the instruction as a string.")
        if len(instruction) > MAX_INSTRUCTION_CHARS:
            raise ParseError(f"the instruction is {len(instruction)} characters long (limit "
                             f"{MAX_INSTRUCTION_CHARS}).", remedy="Split it into shorter instructions.")
        db = self._database or prior_database(self._embedder)
        tokens = lx.tokenize(instruction)
        if not any(t not in lx.PUNCT_TOKENS for t in tokens):
            raise ParseError("the instruction is empty.",
                             remedy="Say what to do, e.g. 'put all blocks in a line'.")
        vocab = SceneVocabulary(scene)
        drafts: list[_Draft] = []
        for piece in _split_hard(tokens):
            drafts.extend(self._parse_piece(piece, vocab, db))
        if not drafts:
            raise ParseError(f"no goal found in '{instruction.strip()}'.",
                             remedy="Say what to do, e.g. 'put all blocks in a line'.")
        return _resolve(drafts, scene)

    # -- splitting -----------------------------------------------------------------------
    def _parse_piece(self, tokens: list[str], vocab: SceneVocabulary, db: PriorDatabase) -> list[_Draft]:
        memo: dict[tuple[int, int], list[_Draft] | ParseError] = {}
        splits = [k for k, t in enumerate(tokens) if t in (",", "and")]
        if len(splits) > MAX_SPLIT_POINTS:
            raise ParseError(f"one sentence joins {len(splits)} parts with commas or 'and' "
                             f"(limit {MAX_SPLIT_POINTS}): '{_words(tokens)[:80]}...'.",
                             remedy="Separate the clauses with ';' or '.'.")

        def span(a: int, b: int) -> list[_Draft] | ParseError:
            if (a, b) in memo:
                return memo[(a, b)]
            try:
                out: list[_Draft] | ParseError = self._parse_clause(tokens[a:b], vocab, db)
            except ParseError as direct:
                out = direct
                for k in splits:
                    if not a < k < b - 1:
                        continue
                    left = span(a, k)
                    if isinstance(left, ParseError):
                        continue
                    right = span(k + 1, b)
                    if isinstance(right, ParseError):
                        if not _is_missing_pattern(right):
                            out = right
                        continue
                    out = left + _inherit(left, right)
                    break
            memo[(a, b)] = out
            return out

        got = span(0, len(tokens))
        if isinstance(got, ParseError):
            raise got
        return got

    # -- one clause ----------------------------------------------------------------------
    def _parse_clause(self, tokens: list[str], vocab: SceneVocabulary, db: PriorDatabase) -> list[_Draft]:
        clause = _words(tokens)
        reserved = [False] * len(tokens)
        pattern_spans = _find_pattern_keys(tokens, vocab, db, reserved)
        relation_spans = _find_relations(tokens, reserved, db)
        refs = _find_refs(tokens, vocab, reserved)
        pair = _find_on_pair(tokens, refs, reserved) if not relation_spans else None

        covered = list(reserved)
        for r in refs:
            for k in range(r.start, r.end):
                covered[k] = True
        left_over = [(k, t) for k, t in enumerate(tokens) if not covered[k]]
        unplaced = [(k, t) for k, t in left_over if not lx.is_filler(t) and t not in lx.VERBS]

        matched: list[tuple[int, int, PriorMatch, str]] = []  # (start, end, match, words), in order
        for s, e, m in pattern_spans:
            matched.append((s, e, m, _words(tokens[s:e])))
        if unplaced and not pattern_spans and not relation_spans and pair is None:
            phrase_idx = [k for k, t in left_over if t not in lx.VERBS and t not in lx.PUNCT_TOKENS]
            phrase = _words(tokens[k] for k in phrase_idx)
            m = db.match(phrase)
            s, e = phrase_idx[0], phrase_idx[-1] + 1
            if m.pattern == "spatial":
                if not m.relation:
                    raise ParseError(f"'{phrase}' names a spatial relation but not which side.",
                                     remedy="Say left of, right of, in front of or behind.")
                relation_spans.append((s, e, m.relation, m))
            else:
                matched.append((s, e, m, phrase))
            unplaced = []
        if unplaced and len(matched) == 1 and not relation_spans:
            matched, unplaced = _widen_pattern(matched[0], unplaced, tokens, covered, db)
        if unplaced:
            _raise_unplaced(unplaced, tokens, vocab, clause)
        if not matched and not relation_spans and pair is None:
            if not refs:
                raise ParseError(f"'{clause}' names no objects and no pattern.", remedy=db.remedy(),
                                 ) if clause else ParseError("empty clause.", remedy=db.remedy())
            raise ParseError(f"'{clause}' names objects but no pattern for them.", remedy=db.remedy())
        distinct = {(m.pattern, m.relation) for _, _, m, _ in matched}
        separated = any(a[1] <= r.start and r.end <= b[0] for a, b in zip(matched, matched[1:]) for r in refs)
        if len(distinct) > 1 or separated:
            raise ParseError(f"'{clause}' names several patterns ({', '.join(w for *_, w in matched)}) "
                             f"for the same objects.",
                             remedy="Give each pattern its own objects, e.g. 'put the bowls in a line, "
                                    "and the cups in a circle'.")
        if len(relation_spans) > 1:
            raise ParseError(f"'{clause}' has several spatial relations "
                             f"({', '.join(_words(tokens[s:e]) for s, e, *_ in relation_spans)}).",
                             remedy="Give one relation per clause, e.g. 'put A left of B, and C behind D'.")
        drafts: list[_Draft] = []
        if relation_spans or pair is not None:
            if relation_spans:
                s, e, rel, m = relation_spans[0]
            else:
                s, e = pair
                rel, m = (), None
            before = tuple(r for r in refs if r.end <= s)
            after = tuple(r for r in refs if r.start >= e)
            rel_words = _words(tokens[s:e])
            if pair is not None and all(pm.pattern == "tower" for _, _, pm, _ in matched):
                matched = []  # "stack the red block on the blue block": the pair is the tower
            if matched:
                p_start, p_end = min(m[0] for m in matched), max(m[1] for m in matched)
                if p_start > s or any(p_end <= r.start < s for r in refs) or any(r.start < p_start < r.end for r in refs):
                    raise ParseError(f"'{clause}' mixes a pattern and a relation for different objects.",
                                     remedy="Give each its own clause: 'put the blocks in a line, and put "
                                            "the cup behind the bowl'.")
            if not after:
                raise ParseError(f"'{clause}': '{rel_words}' needs an object after it ({rel_words} what?).",
                                 remedy=f"Name the reference object, e.g. '{rel_words} the bowl'.")
            if len(after) > 1:
                raise ParseError(f"'{clause}': '{rel_words}' is followed by several objects "
                                 f"({', '.join(r.words for r in after)}); a relation has one reference object.",
                                 remedy="Name one reference object, e.g. 'one bowl' or 'the red bowl'.")
            for _, _, pm, words in matched:
                drafts.append(_Draft(clause, pm.pattern, (), words, pm.describe(), "", before))
            if pair is not None:
                drafts.append(_Draft(clause, "tower", (), rel_words, "object on object", "", before,
                                     after[0], pair_tower=True))
            else:
                how = m.describe() if m is not None else "direction words"
                drafts.append(_Draft(clause, "spatial", rel, rel_words, how, rel_words, before, after[0]))
            return drafts
        s, e, pm, words = matched[0]
        return [_Draft(clause, pm.pattern, (), words, pm.describe(), "", tuple(refs))]


# -- helpers for one clause ----------------------------------------------------------------
def _split_hard(tokens: list[str]) -> list[list[str]]:
    """Split at punctuation and separator words, dropping ``and``/``,`` next to a split."""
    pieces: list[list[str]] = [[]]
    for t in tokens:
        if t in _HARD_PUNCT or t in _SPLIT_WORDS:
            while pieces[-1] and pieces[-1][-1] in (",", "and"):
                pieces[-1].pop()
            pieces.append([])
            continue
        if not pieces[-1] and t in (",", "and"):
            continue
        pieces[-1].append(t)
    return [p for p in pieces if any(not lx.is_filler(t) for t in p)]


def _is_missing_pattern(err: ParseError) -> bool:
    return "but no pattern" in err.message or "names no objects" in err.message


def _inherit(left: list[_Draft], right: list[_Draft]) -> list[_Draft]:
    """A spatial clause without moved objects moves the previous clause's objects
    ("put the cup left of the bowl and in front of the plate")."""
    out = []
    for d in right:
        if not d.moved and left and d.anchor is not None:
            d = replace(d, moved=left[-1].moved, inherited=True)
        out.append(d)
    return out


def _find_pattern_keys(tokens, vocab: SceneVocabulary, db: PriorDatabase, reserved: list[bool]):
    """Exact non-spatial keys of ``db`` in ``tokens``, longest first; marks them reserved."""
    keys = sorted(((tuple(k.phrase.split()), k) for k in db.keys
                   if k.pattern != "spatial" and not _KEY_OBJECT_WORDS & set(k.phrase.split())),
                  key=lambda kv: -len(kv[0]))
    spans: list[tuple[int, int, PriorMatch]] = []
    n = len(tokens)
    for ktoks, key in keys:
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


def _find_relations(tokens, reserved: list[bool], db: PriorDatabase):
    """Spatial relation phrases: exact spatial keys of ``db`` (longest first), then runs of
    direction words ("behind and to the right of"). Returns (start, end, relation, match)."""
    out = []
    n = len(tokens)
    keys = sorted(((tuple(k.phrase.split()), k) for k in db.keys if k.pattern == "spatial" and k.relation),
                  key=lambda kv: -len(kv[0]))
    for ktoks, key in keys:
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
        words = _words(tokens[s:e])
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
            words = _words(tokens[s0:span[1]])
            if {"left", "right"} <= set(rel) or {"front", "behind"} <= set(rel) or len(rel) > 2:
                raise ParseError(f"'{words}' names contradictory directions {list(rel)}.",
                                 remedy="Use at most one of left/right and one of front/behind.")
            merged[-1] = (s0, span[1], rel, None)
            continue
        merged.append(span)
    return merged


def _find_refs(tokens, vocab: SceneVocabulary, reserved: list[bool]) -> list[ObjectRef]:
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


def _find_on_pair(tokens, refs: list[ObjectRef], reserved: list[bool]) -> tuple[int, int] | None:
    """"A on (top of) B" between two references: the span of the "on" words, or None."""
    for a, b in zip(refs, refs[1:]):
        gap = tuple(tokens[a.end:b.start])
        if any(reserved[a.end:b.start]):
            continue
        if gap in _ON_PHRASES:
            for k in range(a.end, b.start):
                reserved[k] = True
            return a.end, b.start
    return None


def _widen_pattern(span, unplaced, tokens, covered, db: PriorDatabase):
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
    phrase = _words(tokens[lo:hi])
    try:
        wide = db.match(phrase)
    except ParseError:
        return [span], unplaced
    if (wide.pattern, wide.relation) != (m.pattern, m.relation):
        return [span], unplaced
    return [(lo, hi, wide, phrase)], []


def _raise_unplaced(unplaced, tokens, vocab: SceneVocabulary, clause: str) -> None:
    words = [t for _, t in unplaced]
    names = sorted({o.name for o in vocab.scene.objects})
    raise ParseError(f"could not place the words {words} in '{clause}': they are no object name, colour or "
                     f"pattern word the parser knows.",
                     remedy=f"Refer to objects by name, colour or id (the scene has: {', '.join(names) or 'no objects'})"
                            f" and use a pattern such as 'in a line', 'in a circle', 'in a rectangle', 'stack', "
                            f"'left of', 'behind'.")


# -- resolution ----------------------------------------------------------------------------
def _resolve(drafts: list[_Draft], scene: Scene) -> ParseResult:
    notes: list[list[str]] = [[] for _ in drafts]
    fixed: set[int] = set()  # ids named definitely by some moved reference
    for d in drafts:
        for r in d.moved:
            if r.mode != "choose":
                fixed |= set(_definite_ids(r, scene))
    moved_ids: list[tuple[int, ...]] = []
    used = set(fixed)
    for k, d in enumerate(drafts):
        if not d.moved:
            raise ParseError(f"'{d.clause}' does not say which objects to move.",
                             remedy="Name the objects, e.g. 'put the red block left of the bowl'.")
        ids: list[int] = []
        for r in d.moved:
            if r.mode == "choose":
                pick = _choose(r, prefer_not=used | set(ids))
                notes[k].append(f"'{r.words}' -> chose {_labels(scene, pick)} (any {r.count} of "
                                f"{list(r.candidates)} would do; chose deterministically: lowest ids not "
                                f"named elsewhere)")
                used |= set(pick)
            else:
                pick = _definite_ids(r, scene)
            notes[k].extend(r.notes)
            ids.extend(i for i in pick if i not in ids)
        moved_ids.append(tuple(ids))
    all_moved = {i for ids in moved_ids for i in ids}
    goals: list[Goal] = []
    evidence: list[GoalEvidence] = []
    for k, d in enumerate(drafts):
        ids = moved_ids[k]
        anchor = None
        if d.anchor is not None:
            anchor = _anchor(d.anchor, ids, all_moved, scene, notes[k])
            if anchor in ids:
                ids = tuple(i for i in ids if i != anchor)
                notes[k].append(f"the anchor {anchor} is not moved by this goal (removed from its objects)")
            if not ids:
                raise ParseError(f"'{d.clause}': nothing is left to move once the reference object {anchor} "
                                 f"is taken out.", remedy="Name other objects to move than the reference.")
        if d.inherited:
            notes[k].append(f"'{d.clause}' names no objects to move: it moves those of the clause before")
        if d.pair_tower:
            goal = Goal("tower", (anchor, *ids))
            notes[k].append(f"tower bottom to top: {anchor} (the object below), then {list(ids)}")
        elif d.pattern == "spatial":
            goal = Goal("spatial", tuple(sorted(ids)), d.relation, anchor)
        else:
            goal = Goal(d.pattern, tuple(sorted(ids)))
            if d.pattern == "tower" and len(ids) > 1:
                notes[k].append("tower bottom to top in id order (the instruction gives no order)")
        goals.append(goal)
        object_words = " + ".join(r.words for r in d.moved)
        if d.pair_tower:
            object_words = f"{object_words} on {d.anchor.words}"
        evidence.append(GoalEvidence(k, d.clause, goal.pattern, d.pattern_words, d.match, object_words,
                                     goal.objects, goal.relation, d.relation_words, goal.anchor,
                                     d.anchor.words if d.anchor is not None and not d.pair_tower else "",
                                     tuple(dict.fromkeys(notes[k]))))
    gs = GoalSet(tuple(goals))
    try:
        validate_goals(gs, scene)
    except GoalError as exc:
        raise ParseError(f"the instruction gives goals that do not fit the scene: {exc.message}",
                         remedy=exc.remedy or "Name more objects or another pattern.") from None
    return ParseResult(gs, tuple(evidence), "offline")


def _labels(scene: Scene, ids) -> str:
    return ", ".join(scene.obj(i).describe() for i in ids)


def _definite_ids(r: ObjectRef, scene: Scene) -> tuple[int, ...]:
    if not r.candidates:
        raise ParseError(f"no object in the scene is '{r.words}'.",
                         remedy=f"The scene has: {scene.describe() or 'no objects'}.")
    if r.mode == "the" and r.count is not None and len(r.candidates) != r.count:
        if len(r.candidates) < r.count:
            raise ParseError(f"'{r.words}' asks for {r.count} objects but the scene has only "
                             f"{len(r.candidates)}: {list(r.candidates)}.", remedy="Check the number.")
        raise ParseError(f"'{r.words}' is ambiguous: it could be any of {_labels(scene, r.candidates)}.",
                         remedy="Add a colour, use an id ('object 3'), say 'all ...', or say 'one ...' "
                                "to let the parser choose.")
    return r.candidates


def _choose(r: ObjectRef, *, prefer_not: set[int]) -> tuple[int, ...]:
    n = r.count or 1
    if len(r.candidates) < n:
        raise ParseError(f"'{r.words}' asks for {n} objects but the scene has only {len(r.candidates)} "
                         f"such: {list(r.candidates)}.", remedy="Ask for fewer objects.")
    order = sorted(r.candidates, key=lambda i: (i in prefer_not, i))
    return tuple(sorted(order[:n]))


def _anchor(r: ObjectRef, moved: tuple[int, ...], all_moved: set[int], scene: Scene, notes: list[str]) -> int:
    if r.mode == "choose":
        if (r.count or 1) != 1:
            raise ParseError(f"'{r.words}' names {r.count} reference objects; a relation has one.",
                             remedy="Say 'one ...' or name a single object.")
        if not r.candidates:
            raise ParseError(f"no object in the scene is '{r.words}'.",
                             remedy=f"The scene has: {scene.describe() or 'no objects'}.")
        pool = [i for i in r.candidates if i not in moved] or list(r.candidates)
        best = min(pool, key=lambda i: (i in all_moved, i))
        why = "lowest id not moved by any goal" if best not in all_moved else \
            "lowest id not moved by this goal (every candidate is moved by some goal)"
        notes.append(f"'{r.words}' -> chose {_labels(scene, [best])} (the planner may use any of "
                     f"{list(r.candidates)}; chose deterministically: {why})")
        return best
    ids = _definite_ids(r, scene)
    if len(ids) != 1:
        raise ParseError(f"the reference object '{r.words}' is {len(ids)} objects ({list(ids)}); a relation "
                         f"needs one.", remedy=f"Say 'one {r.words.split()[-1]}' or name a single object.")
    return ids[0]
