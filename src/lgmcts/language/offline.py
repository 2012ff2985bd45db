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

from dataclasses import replace

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.base import ParseResult
from lgmcts.language.grounding import SceneVocabulary
from lgmcts.language.priors_db import PriorDatabase, PriorMatch, SentenceEmbedder, prior_database
from lgmcts.language.resolve import Draft, resolve
from lgmcts.language.spans import (
    find_on_pair,
    find_pattern_keys,
    find_refs,
    find_relations,
    raise_unplaced,
    widen_pattern,
    words_of,
)
from lgmcts.scene.model import Scene

MAX_INSTRUCTION_CHARS = 4000  # longer instructions are refused, not truncated
MAX_SPLIT_POINTS = 24  # commas/"and" per sentence; the clause search is quadratic in them
_SPLIT_WORDS = ("then", "while", "also", "meanwhile", "additionally", "afterwards", "simultaneously")
_HARD_PUNCT = (";", ".", "!", "?", ":")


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
        drafts: list[Draft] = []
        for piece in _split_hard(tokens):
            drafts.extend(self._parse_piece(piece, vocab, db))
        if not drafts:
            raise ParseError(f"no goal found in '{instruction.strip()}'.",
                             remedy="Say what to do, e.g. 'put all blocks in a line'.")
        return resolve(drafts, scene)

    # -- splitting -----------------------------------------------------------------------
    def _parse_piece(self, tokens: list[str], vocab: SceneVocabulary, db: PriorDatabase) -> list[Draft]:
        memo: dict[tuple[int, int], list[Draft] | ParseError] = {}
        splits = [k for k, t in enumerate(tokens) if t in (",", "and")]
        if len(splits) > MAX_SPLIT_POINTS:
            raise ParseError(f"one sentence joins {len(splits)} parts with commas or 'and' "
                             f"(limit {MAX_SPLIT_POINTS}): '{words_of(tokens)[:80]}...'.",
                             remedy="Separate the clauses with ';' or '.'.")

        def span(a: int, b: int) -> list[Draft] | ParseError:
            if (a, b) in memo:
                return memo[(a, b)]
            try:
                out: list[Draft] | ParseError = self._parse_clause(tokens[a:b], vocab, db)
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
    def _parse_clause(self, tokens: list[str], vocab: SceneVocabulary, db: PriorDatabase) -> list[Draft]:
        clause = words_of(tokens)
        reserved = [False] * len(tokens)
        pattern_spans = find_pattern_keys(tokens, vocab, db, reserved)
        relation_spans = find_relations(tokens, reserved, db)
        refs = find_refs(tokens, vocab, reserved)
        pair = find_on_pair(tokens, refs, reserved) if not relation_spans else None

        covered = list(reserved)
        for r in refs:
            for k in range(r.start, r.end):
                covered[k] = True
        left_over = [(k, t) for k, t in enumerate(tokens) if not covered[k]]
        unplaced = [(k, t) for k, t in left_over if not lx.is_filler(t) and t not in lx.VERBS]

        matched: list[tuple[int, int, PriorMatch, str]] = []  # (start, end, match, words), in order
        for s, e, m in pattern_spans:
            matched.append((s, e, m, words_of(tokens[s:e])))
        if unplaced and not pattern_spans and not relation_spans and pair is None:
            phrase_idx = [k for k, t in left_over if t not in lx.VERBS and t not in lx.PUNCT_TOKENS]
            phrase = words_of(tokens[k] for k in phrase_idx)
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
            matched, unplaced = widen_pattern(matched[0], unplaced, tokens, covered, db)
        if unplaced:
            raise_unplaced(unplaced, tokens, vocab, clause)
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
                             f"({', '.join(words_of(tokens[s:e]) for s, e, *_ in relation_spans)}).",
                             remedy="Give one relation per clause, e.g. 'put A left of B, and C behind D'.")
        drafts: list[Draft] = []
        if relation_spans or pair is not None:
            if relation_spans:
                s, e, rel, m = relation_spans[0]
            else:
                s, e = pair
                rel, m = (), None
            before = tuple(r for r in refs if r.end <= s)
            after = tuple(r for r in refs if r.start >= e)
            rel_words = words_of(tokens[s:e])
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
                drafts.append(Draft(clause, pm.pattern, (), words, pm.describe(), "", before))
            if pair is not None:
                drafts.append(Draft(clause, "tower", (), rel_words, "object on object", "", before,
                                     after[0], pair_tower=True))
            else:
                how = m.describe() if m is not None else "direction words"
                drafts.append(Draft(clause, "spatial", rel, rel_words, how, rel_words, before, after[0]))
            return drafts
        s, e, pm, words = matched[0]
        return [Draft(clause, pm.pattern, (), words, pm.describe(), "", tuple(refs))]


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


def _inherit(left: list[Draft], right: list[Draft]) -> list[Draft]:
    """A spatial clause without moved objects moves the previous clause's objects
    ("put the cup left of the bowl and in front of the plate")."""
    out = []
    for d in right:
        if not d.moved and left and d.anchor is not None:
            d = replace(d, moved=left[-1].moved, inherited=True)
        out.append(d)
    return out
