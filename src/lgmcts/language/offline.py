"""The offline parser: rule-based, deterministic, no network (the default backend).

How an instruction becomes goals:

0. **Prepare** the whole instruction (:func:`lgmcts.language.prepare.prepare`: typos, colloquial
   wording, "the same X", pronouns and the other rewrites that need context), and read off the
   sentences with tower order words (:mod:`lgmcts.language.towers`).
1. **Split** at sentence punctuation, ``;``, ``:`` and the words *then*, *while*, *also*,
   *meanwhile*, *additionally* (with any ``and``/``,`` around them). A piece that does not
   parse as one clause is split again at ``,``/``and`` where both sides parse
   ("put the bowls in a line and the cups in a circle"), or where a clause runs on without
   punctuation (a verb or "the" after an object or "a row": "put the pens in a row put the card on
   the scale"), kept only when both sides are whole clauses.
2. **Mark pattern words** in a clause: keys of the prior database ("in a row", "stack",
   "on top of each other", any key of a user-registered pattern), spatial relation phrases
   (runs of direction words such as "behind and to the right of"), and "on (top of)" between
   two objects (a two-object tower, the first object at the bottom).
3. **Ground object references** in the remaining words (:mod:`lgmcts.language.grounding`).
4. Words still left are verbs and fillers, or else: with a pattern already found they are an
   error naming them; without one they are the pattern phrase and go to the prior database's
   Sentence-BERT matching (:meth:`PriorDatabase.match`).
5. **Resolve** quantifiers deterministically and record every choice in the evidence:
   ``one X`` as an anchor lists every candidate this goal does not move (``anchors``: the
   planner chooses); ``two of the X`` moved takes the lowest ids not used elsewhere. An
   anchor that is also among the moved objects of its goal through a group word is removed
   from them; one named on its own among them is refused ("it cannot be placed relative to itself").

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("block", "red"), ("block", "blue"), ("bowl", "red")]))
>>> r = OfflineParser().parse("put the blocks in a row, then the bowl behind one block", Scene(Workspace(), objs))
>>> [g.to_dict() for g in r.goals]
[{'pattern': 'line', 'objects': [0, 1]}, {'pattern': 'spatial', 'objects': [2], 'relation': ['behind'], 'anchors': [0, 1]}]
"""

from __future__ import annotations

from dataclasses import replace

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.asides import chat_piece, typo_products
from lgmcts.language.base import ParseResult
from lgmcts.language.prepare import prepare
from lgmcts.language.grounding import ObjectRef
from lgmcts.language.mentions import is_mention_clause
from lgmcts.language.relational import on_between
from lgmcts.language.vocabulary import SceneVocabulary
from lgmcts.language.negation import negation_words, read_keep
from lgmcts.language.towers import split_ordered_towers
from lgmcts.language.priors_db import PriorDatabase, PriorMatch, SentenceEmbedder, prior_database
from lgmcts.language.resolve import Draft, resolve
from lgmcts.language.spans import (
    find_on_pair,
    late_exclusion,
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
_COMPLEMENT_STARTS = frozenset(("in", "into", "as", "to", "onto"))
# "but not" before these starts a noun phrase taken out of the group before it ("but not the red one")
_EXCLUDED_STARTS = frozenset(("the", "this", "that", "these", "those", "any", "either", "both", "object", "objects"))
_ON_WORDS = frozenset(("on", "onto", "atop", "upon", "under", "beneath", "underneath", "below"))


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
        antecedents: list[str] = []
        tokens, notes = prepare(tokens, vocab, db, antecedents)
        tokens, towers = split_ordered_towers(tokens, vocab, db)
        drafts: list[Draft] = []
        failed: list[tuple[list[str], ParseError]] = []
        for piece in _split_hard(tokens):
            try:
                drafts.extend(self._parse_piece(piece, vocab, db, frozenset(antecedents)))
            except ParseError as err:
                lead = self._chat_lead(piece, vocab, db, frozenset(antecedents))
                if lead is None:
                    failed.append((piece, err))
                else:  # "cooking tonight, need the jars in a circle"
                    notes = list(notes) + [lead[0]]
                    drafts.extend(lead[1])
        if failed:  # chat sentences are skipped only when other sentences give goals
            guessed = typo_products(notes)
            notes = list(notes) + [self._chat(p, e, vocab, db, drafts, guessed) for p, e in failed]
        for t in towers:
            refs = tuple(ObjectRef(0, 0, t.words, (i,), "the", 1, t.notes if k == 0 else ())
                         for k, i in enumerate(t.ids))
            drafts.append(Draft(t.words, "tower", (), t.words, "tower order words", "", refs, ordered=True))
        if not drafts:
            raise ParseError(f"no goal found in '{instruction.strip()}'.",
                             remedy="Say what to do, e.g. 'put all blocks in a line'.")
        result = resolve(drafts, scene)
        return replace(result, notes=tuple(notes) + result.notes) if notes else result

    @staticmethod
    def _chat(piece: list[str], err: ParseError, vocab: SceneVocabulary, db: PriorDatabase,
              drafts: list[Draft], guessed: frozenset[str] = frozenset()) -> str:
        """The note for skipping the sentence ``piece`` as chat, or raise ``err`` (its own error)."""
        if not drafts:
            raise err
        reserved = [False] * len(piece)
        try:
            keys = bool(find_pattern_keys(piece, vocab, db, reserved) or find_relations(piece, reserved, db))
            refs = find_refs(piece, vocab, reserved)
        except ParseError:
            raise err from None
        later = frozenset(r.words for d in drafts for r in (*d.moved, *((d.anchor,) if d.anchor else ())))
        note = chat_piece(piece, refs, keys, later, guessed)
        if note is None:
            raise err
        return note

    def _chat_lead(self, piece: list[str], vocab: SceneVocabulary, db: PriorDatabase,
                   antecedents: frozenset[str]) -> tuple[str, list[Draft]] | None:
        """A sentence opening with chat up to a comma, and a request after it: ``(note, drafts)``."""
        for k, t in enumerate(piece):
            if t != "," or k == 0:
                continue
            head = piece[:k]
            reserved = [False] * len(head)
            try:
                keys = bool(find_pattern_keys(head, vocab, db, reserved) or find_relations(head, reserved, db))
                if keys or find_refs(head, vocab, reserved) or chat_piece(head, [], keys, frozenset()) is None:
                    continue
                return chat_piece(head, [], keys, frozenset()), self._parse_piece(piece[k + 1:], vocab, db,
                                                                                  antecedents)
            except ParseError:
                continue
        return None

    # -- splitting -----------------------------------------------------------------------
    def _parse_piece(self, tokens: list[str], vocab: SceneVocabulary, db: PriorDatabase,
                     antecedents: frozenset[str] = frozenset()) -> list[Draft]:
        memo: dict[tuple[int, int], list[Draft] | ParseError] = {}
        splits = [k for k, t in enumerate(tokens) if t in (",", "and")]
        if len(splits) > MAX_SPLIT_POINTS:
            raise ParseError(f"one sentence joins {len(splits)} parts with commas or 'and' "
                             f"(limit {MAX_SPLIT_POINTS}): '{words_of(tokens)[:80]}...'.",
                             remedy="Separate the clauses with ';' or '.'.")
        # (position, width): "," / "and" are dropped at a split; a run-on clause start is kept
        cuts = sorted([(k, 1) for k in splits] + [(k, 0) for k in _run_on_starts(tokens, vocab)])

        def span(a: int, b: int) -> list[Draft] | ParseError:
            if (a, b) in memo:
                return memo[(a, b)]
            try:
                out: list[Draft] | ParseError = self._parse_clause(tokens[a:b], vocab, db, antecedents)
            except ParseError as direct:
                out = direct
                for k, width in cuts:
                    if not a < k < b - width:
                        continue
                    left = span(a, k)
                    if isinstance(left, ParseError) or (not width and not _complete(left)):
                        continue
                    right = span(k + width, b)
                    if not width and not isinstance(right, ParseError) and not _complete(right):
                        continue  # a run-on start needs whole clauses on both sides ("stack" | "the cups ...")
                    if isinstance(right, ParseError) and "needs an object after it" in right.message \
                            and left[-1].pattern == "spatial" and left[-1].anchor is not None \
                            and left[-1].anchor.mode != "choose":  # "one block ... and B in front": the same block?
                        # "the fork left of the plate and the knife on the right": right of the plate too
                        try:
                            right = self._parse_clause(tokens[k + width:b] + left[-1].anchor.words.split(), vocab,
                                                       db, antecedents)
                        except ParseError as again:
                            right = again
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
    def _parse_clause(self, tokens: list[str], vocab: SceneVocabulary, db: PriorDatabase,
                      antecedents: frozenset[str] = frozenset()) -> list[Draft]:
        clause = words_of(tokens)
        kept = read_keep(tokens, vocab)
        if kept is not None:
            return [Draft(clause, "keep", (), kept.words, f"negation '{kept.words}'", "", kept.refs, rest=kept.rest)]
        tail = _keep_tail(tokens)
        if tail:  # a keep phrase inside a longer clause: only a split can read it
            raise ParseError(f"'{clause}': '{tail}' says to leave objects in place, but the clause is no keep "
                             f"goal the parser can read.", remedy="Say it in a clause of its own: 'leave the cup "
                                                                  "where it is' or 'do not move the cup'.")
        reserved = [False] * len(tokens)
        pattern_spans = find_pattern_keys(tokens, vocab, db, reserved)
        relation_spans = find_relations(tokens, reserved, db)
        refs = find_refs(tokens, vocab, reserved)
        pair = find_on_pair(tokens, refs, reserved) if not relation_spans else None
        if relation_spans and on_between(tokens, refs):  # "A on B and C behind D": "on" is never a filler
            raise ParseError(f"'{clause}' has 'on' between two objects and a relation; the parser reads them "
                             f"only in clauses of their own.", remedy="Split it: 'put A on B, then put C behind D'.")
        if not relation_spans and pair is None:
            refs = late_exclusion(tokens, refs, reserved, vocab)

        covered = list(reserved)
        for r in refs:
            for k in range(r.start, r.end):
                covered[k] = True
        left_over = [(k, t) for k, t in enumerate(tokens) if not covered[k]]
        near = [k for k in range(len(tokens) - 1) if tokens[k] == "next" and tokens[k + 1] == "to" and not covered[k]]
        if near:  # both words are fillers elsewhere ("next, stack the cups"): never silently dropped here
            raise ParseError(f"'{clause}': 'next to' names no side, and the parser knows no pattern for it.",
                             remedy="Say which side: left of, right of, in front of or behind.")
        negated = negation_words(tokens, covered)
        if negated:
            raise ParseError(f"'{clause}' is negated ('{negated[0]}'), and the parser reads a negation only as "
                             f"'do not move X' (a keep goal); it will not act on this clause without its "
                             f"'{negated[0]}'.", remedy="Say what to do instead, or 'do not move X' / 'leave X "
                                                        "where it is' for objects that must stay.")
        unplaced = [(k, t) for k, t in left_over if not lx.is_filler(t) and t not in lx.VERBS]
        rest = [t for _, t in left_over if not lx.is_filler(t)]
        if not pattern_spans and not relation_spans and pair is None and is_mention_clause(tokens, refs, rest,
                                                                                            antecedents):
            return []  # "pick up the cup (and put it ...)": the objects come up again through a pronoun

        structural = [t for _, t in unplaced if t in lx.STRUCTURAL_WORDS or t in lx.PROXIMITY_CUES
                      or t in lx.KEEP_LEAD_VERBS  # "stack the bowls and leave the cups": never stacked
                      or (lx.parse_number(t) or 0) >= 2]  # "in two rows", "in a circle around the star"
        if structural:  # never matched by embedding, never swallowed into a pattern phrase
            what = ("names a relation no pattern of the parser has" if structural[0] in lx.PROXIMITY_CUES
                    else "without 'where it is', 'alone' or 'in place' could mean to move them or to keep them"
                    if structural[0] in lx.KEEP_LEAD_VERBS
                    else "changes which objects are meant, and the parser cannot tell what it applies to here")
            raise ParseError(f"could not place the words {structural} in '{clause}': '{structural[0]}' {what}.",
                             remedy="Put it right after the objects, e.g. 'all cups except the white one', or name "
                                    "the objects one by one.")
        matched: list[tuple[int, int, PriorMatch, str]] = []  # (start, end, match, words), in order
        for s, e, m in pattern_spans:
            matched.append((s, e, m, words_of(tokens[s:e])))
        if unplaced and not pattern_spans and not relation_spans and pair is None:
            phrase_idx = [k for k, t in left_over if t not in lx.VERBS and t not in lx.PUNCT_TOKENS]
            phrase = words_of(tokens[k] for k in phrase_idx)
            _refuse_containment(phrase)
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
        if unplaced and _line_up_with(unplaced, matched, refs, tokens) and not relation_spans and pair is None:
            unplaced = []  # "line the forks up with the spoon": the spoon joins the line
        if unplaced:
            raise_unplaced(unplaced, tokens, vocab, clause)
        if not matched and not relation_spans and pair is None:
            if not refs:
                raise ParseError(f"'{clause}' names no objects and no pattern.", remedy=db.remedy(),
                                 ) if clause else ParseError("empty clause.", remedy=db.remedy())
            raise ParseError(f"'{clause}' names objects but no pattern for them.", remedy=db.remedy())
        distinct = {(m.pattern, m.relation) for _, _, m, _ in matched}
        separated = any(a[1] <= r.start and r.end <= b[0] for a, b in zip(matched, matched[1:]) for r in refs)
        # "X should form a rectangle, and form a rectangle with Y": objects before the first and after
        # the last of two pattern phrases are two goals, never one goal of X and Y
        separated = separated or (len(matched) > 1 and any(r.end <= matched[0][0] for r in refs)
                                  and any(r.start >= matched[-1][1] for r in refs))
        one_goal = len(distinct) == 1 and any(w in ("one", "single") for *_, words in matched for w in words.split())
        # "stack the boxes into a tower", "line the cups up in a row": a pattern verb before the objects and
        # the same pattern as a complement after them is one goal (a second verb, "and stack ...", is not)
        one_goal = one_goal or (len(distinct) == 1 and len(matched) == 2 and bool(refs)
                                and matched[0][0] <= refs[0].start and refs[-1].end <= matched[1][0]
                                and tokens[matched[1][0]] in _COMPLEMENT_STARTS
                                and not _second_verb(tokens[matched[0][1]:matched[1][1]]))
        if len(distinct) > 1 or (separated and not one_goal):  # "stack A and B into one tower": one goal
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
                s, e, under = pair
                rel, m = (), None
            before = tuple(r for r in refs if r.end <= s)
            after = tuple(r for r in refs if r.start >= e)
            if relation_spans and any(set(tokens[a.end:b.start]) & _ON_WORDS for a, b in zip(before, before[1:])):
                # "put A on B and put C behind it": a tower and a relation, never C and A behind B
                raise ParseError(f"'{clause}' puts objects on others and names a relation in one clause.",
                                 remedy="Give each its own clause: 'put A on B, then put C behind B'.")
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
                drafts.append(Draft(clause, "tower", (), rel_words,
                                    "object under object" if under else "object on object", "", before,
                                    after[0], pair_tower=True, pair_under=under))
            else:
                how = m.describe() if m is not None else "direction words"
                drafts.append(Draft(clause, "spatial", rel, rel_words, how, rel_words, before, after[0]))
            return drafts
        s, e, pm, words = matched[0]
        before = [r.words for r in refs if r.end <= matched[0][0]]
        after = [r.words for r in refs if r.start >= matched[-1][1]]
        if before and after and _joins_line(pm.pattern, words):
            # "put the forks in a line with the spoon", "the jars lined up with the loaf": the spoon joins
            # the line (three testers read it so); "in a circle with X" stays refused (X may be the centre)
            return [Draft(clause, pm.pattern, (), words, pm.describe(), "", tuple(refs))]
        if before and after:  # "put the cups in a line on the red bowl": is the bowl in the line?
            raise ParseError(f"'{clause}' names objects before and after '{words}' ({', '.join(before)}; "
                             f"{', '.join(after)}); the parser cannot tell whether the later ones join the "
                             f"{pm.pattern} or say where it goes.",
                             remedy=f"Name all objects of the {pm.pattern} together, e.g. 'put the cups and the bowl "
                                    f"in a line', and say where with left of / behind / ... in a clause of its own.")
        return [Draft(clause, pm.pattern, (), words, pm.describe(), "", tuple(refs))]


MAX_RUN_ON_STARTS = 8  # clause starts without punctuation tried per sentence (the search is quadratic)
_TAIL_LAST = frozenset(tail[-1] for tail in lx.KEEP_TAILS) - {"put", "be", "still"}  # "... where it is", "... alone"
_NOUN_LEADS = frozenset(("a", "an", "one", "the", "single"))


def _run_on_starts(tokens: list[str], vocab: SceneVocabulary) -> list[int]:
    """Where a clause may begin without punctuation ("put the pens in a row put the card on the scale", "the
    bear goes in front of the plate the jug goes left of the bowl"): an imperative verb or "the" right after
    the end of an object reference or a pattern noun. Only tried when the whole piece does not parse, and only
    kept when both sides parse."""
    try:
        ends = {r.end for r in find_refs(tokens, vocab, [False] * len(tokens))}
    except ParseError:
        return []
    out = [k for k in range(1, len(tokens))
           if (tokens[k] in lx.VERBS or tokens[k] in _PATTERN_VERBS or tokens[k] == "the"
               or tokens[k:k + 2] == ["do", "not"])  # "... on the box dont move the cup"
           and (k in ends or tokens[k - 1] in _TAIL_LAST
                or (tokens[k - 1] in lx.PATTERN_NOUNS and k >= 2 and tokens[k - 2] in _NOUN_LEADS)  # "in a row"
                or (tokens[k - 1] == "put" and k >= 2 and tokens[k - 2] in lx.KEEP_STAY_VERBS))]  # "stays put"
    return out[:MAX_RUN_ON_STARTS]


def _complete(drafts: list[Draft]) -> bool:
    """Whether every draft names the objects it moves (or is a keep goal of "the rest")."""
    return bool(drafts) and all(d.moved or d.rest for d in drafts)


def _joins_line(pattern: str, words: str) -> bool:
    """A line phrase ending in "with" ("in a line with", "in a row with", "lined up with") after the
    line's objects: the objects after it join the line."""
    return pattern == "line" and words.split()[-1:] == ["with"]


def _line_up_with(unplaced, matched, refs, tokens: list[str]) -> bool:
    """Only "with" left over, right after "line X up" (objects before and after it, one line verb
    before them all): the objects after "with" join the line."""
    if [t for _, t in unplaced] != ["with"] or len(matched) != 1 or matched[0][2].pattern != "line" or not refs:
        return False
    k = unplaced[0][0]
    before = [r for r in refs if r.end <= k]
    return bool(before) and any(r.start > k for r in refs) and matched[0][1] <= refs[0].start \
        and all(t == "up" for t in tokens[before[-1].end:k]) and "up" in tokens[before[-1].end:k]


# "..., and I'd like the cups in a row", "and please ...", "and could you ...": a new request begins
_REQUEST_LEADS = frozenset(("i", "we", "please", "could", "can", "would", "let", "lets"))
_PATTERN_VERBS = frozenset(("stack", "pile", "line", "make", "build", "form", "create", "heap", "leave", "keep"))


def _second_verb(gap: list[str]) -> bool:
    """A second request between two pattern phrases: "another", or ","/"and" before a verb or a request
    lead ("stack the cups and stack the bowls", "..., and I'd like the bowls in a stack"); "stack A and B
    into a tower" has none."""
    return "another" in gap or any(t in (",", "and") and (nxt in (lx.VERBS | _PATTERN_VERBS) or nxt in _REQUEST_LEADS)
                                   for t, nxt in zip(gap, gap[1:]))


def _keep_tail(tokens: list[str]) -> str:
    for k in range(len(tokens)):
        for tail in lx.KEEP_TAILS:
            if (len(tail) >= 2 or tail[0] in ("alone", "untouched", "unmoved")) and tuple(tokens[k:k + len(tail)]) == tail:
                return " ".join(tail)
    return ""


def _split_hard(tokens: list[str]) -> list[list[str]]:
    """Split at punctuation and separator words, dropping ``and``/``,`` next to a split.

    "but" splits before a verb or a negation ("line up the blocks but don't move the cup"), except "but not"
    before a noun phrase: an exclusion from the group before it ("line up the cups but not the red one",
    read by :func:`lgmcts.language.spans.late_exclusion`, or refused with the clause);
    "without" splits before a verb of a keep goal ("stack them without touching the cup").
    """
    pieces: list[list[str]] = [[]]
    for k, t in enumerate(tokens):
        nxt = tokens[k + 1] if k + 1 < len(tokens) else ""
        after = tokens[k + 2] if k + 2 < len(tokens) else ""
        excluding = nxt == "not" and after in _EXCLUDED_STARTS
        if (t == "but" and not excluding
                and (nxt in lx.VERBS or nxt in lx.NEGATION_WORDS or nxt in ("do", "please", "leave", "keep"))) \
                or (t == "without" and nxt in lx.KEEP_NEGATED_VERBS and pieces[-1]):
            while pieces[-1] and pieces[-1][-1] in (",", "and"):
                pieces[-1].pop()
            pieces.append([] if t == "but" else [t])
            continue
        if t in _HARD_PUNCT or t in _SPLIT_WORDS:
            while pieces[-1] and pieces[-1][-1] in (",", "and"):
                pieces[-1].pop()
            pieces.append([])
            continue
        if not pieces[-1] and t in (",", "and"):
            continue
        pieces[-1].append(t)
    return [p for p in pieces if any(not lx.is_filler(t) for t in p)]


# "put the toys in the box" with no box in the scene: a place inside a container, which no pattern is (the
# embedding would match "in a box" to the rectangle's "in a box shape")
_CONTAINERS = frozenset(("box", "boxes", "bag", "bags", "basket", "baskets", "bin", "bins", "drawer", "drawers", "jar",
                         "jars", "bucket", "buckets", "crate", "crates", "container", "containers", "case", "tray",
                         "pocket", "cupboard", "cabinet", "shelf", "fridge", "sink", "dishwasher", "bowl", "cup", "pot"))
_INSIDE = frozenset(("in", "into", "inside", "within"))


def _refuse_containment(phrase: str) -> None:
    words = phrase.split()
    if set(words) & _INSIDE and set(words) & _CONTAINERS and not set(words) & {"shape", "shaped", "form", "formation", "outline", "pattern", "layout", "arrangement"}:
        noun = next(w for w in words if w in _CONTAINERS)
        raise ParseError(f"'{phrase}' asks to put objects inside a {lx.singular(noun)}, which is no pattern of the "
                         "parser (and no such object is in the scene).",
                         remedy="Say an arrangement ('in a line', 'stack') or a side of an object of the scene.")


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
