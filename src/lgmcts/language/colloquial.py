"""Colloquial wording read as the plain wording it means, before the clauses are read.

:func:`smooth` runs on the whole instruction's tokens right after typo correction (before
:mod:`lgmcts.language.discourse`); it returns new tokens and one note per change, for the
evidence. Every rule is data (the tables below) plus the context that licenses it:

1. **Hedges** before a relation say how far, not where: "a bit / a little (bit) / slightly /
   roughly / a tad / somewhat / about / approximately / over" right before a relation ("to the
   left of", "in front of", "behind", "on its right side") are dropped ("a bit to the left of it"
   is "to the left of it"). Not before anything else: "a little cup" keeps its words, to be refused.
2. **Requests said with a modal**: "needs to be", "has to be", "ought to be", "would you be so kind
   as to" ask for the same as the plain verb (:data:`MODAL_PHRASES`).
3. **"neither A nor B"** between colours after "that is/are" (or right after the noun) is "not A or
   B" (:mod:`lgmcts.language.postmodifiers` reads "that are not red or yellow"). Between objects
   ("neither the cup nor the bowl") it stays, to be refused.
4. **"off" for "of"** right after a direction word ("to the left off the bowl").
5. **Members joined by "with"**: in a clause with a line, circle or rectangle phrase and no
   relation, "(together / along) with X (as well / too)" after the objects adds X to them ("line up
   the cups together with the bottle" is "line up the cups and the bottle"); "together with" and
   "along with" do so in a tower clause too. A relation in the clause ("with the bottle behind
   them") or no object after "with" leaves the words alone (refused as before); the pattern's own
   noun ("form an orderly ring with X" in a scene with a ring) is never a member. The joined
   members move next to the members named before them ("the phones should end up in a row
   together with the bottle" is "the phones and the bottle should end up in a row").
6. **Objects added with "too"** after a relation's reference object move as well: "put the star
   behind the bottle and the heart too" is "put the star and the heart behind the bottle".
7. **Small forms**: a polite "if you can" / "if possible" is dropped, any other "if" is a condition
   (a ParseError); an opinion opener ("i think", "i reckon") is dropped and "would look nice in a
   circle" is "would be in a circle"; "diagonally" before two directions ("diagonally behind and to the
   left of") is dropped; "further left than X" is "left of X"; "infornt" is "in front"; an exclusion
   between commas ("the mugs, except the blue one, behind ...") belongs to the phrase before it;
   "both" after two objects ("the star and the heart both go behind ...") is dropped; "closer to the
   star" / "further from the bowl" without "than" (and not the robot or the viewer) is a distance, not
   a side: a ParseError (never read as front / behind).
8. **Result descriptions**: an opener at the start of a clause (``result_openers`` in the word book:
   "the end result should be", "result:", "i would like to see", "what i want at the end is") says
   that a description of the goal follows and is dropped; a participle of position
   (``position_participles``: "sitting", "lying", "positioned") between an object and its relation or
   pattern says the same as "put" and is dropped ("the banana sitting behind the plate", "the melon
   should end up lying to the right of the scale"), and before "on" when the clause is only "X lying on Y"
   (a tower). Anywhere else they stay, to be read or refused.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> from lgmcts.language.priors_db import prior_database
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("cup", "red"), ("cup", "blue"), ("bottle", "white")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> " ".join(smooth("line up the cups together with the bottle".split(), v, prior_database())[0])
'line up the cups and the bottle'
>>> " ".join(smooth("put the red cup a bit to the left of the bottle".split(), v, prior_database())[0])
'put the red cup to the left of the bottle'
"""

from __future__ import annotations

import re

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx, wordbook
from lgmcts.language.grounding import match_reference
from lgmcts.language.spans import find_pattern_keys, find_refs, find_relations
from lgmcts.language.vocabulary import SceneVocabulary

# Hedges: how far, never which side. Dropped only right before a relation (see _RELATION_AHEAD).
HEDGES = ("a little bit", "a little", "a bit", "a tiny bit", "a touch", "a tad", "just a bit", "just a little",
          "slightly", "roughly", "somewhat", "approximately", "about", "more or less", "kind of", "sort of",
          "over", "a few centimetres", "a few centimeters",
          "a few cm", "a couple of centimetres", "a couple of centimeters")
_RELATION_AHEAD = (r"(?:(?:to|on|at|towards?|over to|over on|in) (?:the|its|their) (?:left|right|front|back|rear)\b"
                   r"|(?:to|on|at) (?:the|its|their) (?:far )?(?:left|right)\b"
                   r"|in front of\b|behind\b|(?:left|right) of\b|to (?:the )?(?:left|right)\b)")
_HEDGE_RE = re.compile(r"\b(?:" + "|".join(sorted((re.escape(h) for h in HEDGES), key=len, reverse=True))
                       + r")(?: (?:" + "|".join(re.escape(h) for h in HEDGES) + r"))*(?= " + _RELATION_AHEAD + ")")
# "over" alone is a hedge only before to/on ("over to its right"), never before "behind" ("over behind")
_NOT_ALONE = {"over": re.compile(r"^ (?:to|on) ")}
# Requests said with a modal: the same as the plain verb.
MODAL_PHRASES = ((r"\b(?:would|could|will) you be so (?:kind|good) as to\b", ""),
                 (r"\bbe so (?:kind|good) as to\b", ""),
                 # "would you mind not touching the stove": a keep request, as "without touching the stove"
                 (r"\b(?:would|do|will) (?:you|u) mind not (?=(?:" + "|".join(sorted(w for w in lx.KEEP_NEGATED_VERBS
                                                                              if w.endswith("ing"))) + r")\b)",
                  "without "),
                 (r"\b(?:needs|need|has|have|ought|got) to be\b", "be"),
                 (r"\b(?:needs|need|has|have|ought|got) to (?=(?:put|place|move|stack|line|arrange|go|sit|end))", ""),
                 # "can you stack ...": the modal, never the object called "can" (a tin)
                 (r"\bcan (?=(?:you|u|ya|we|i)\b)", ""))
_MODAL_RES = tuple((re.compile(p), r) for p, r in MODAL_PHRASES)
# "if you can", "if possible": politeness; any other "if" is a condition the parser cannot check
_POLITE_IF = re.compile(r"(?:,? )?\bif (?:you (?:can|could|would|will|like|want|wish|please|do not mind|are able|"
                        r"have time)|possible|at all possible|needed|necessary|that is (?:ok|okay|fine|alright)|"
                        r"that works|you can manage|"
                        r"it is (?:not (?:too much |much |a |any )?|no (?:big )?)(?:trouble|bother|problem)(?: for you)?|"
                        r"it is (?:ok|okay|fine|alright) with you)\b(?: ,)?")
# "i would love it if the cups ended up in a ring", "it would be great if ...": a wish for the end state, no
# condition; at the start of a sentence the opener is dropped and the rest is read as a description of the result
_WISH_IF = re.compile(r"(?:^|(?<=[.;!?:] ))(?:(?:so|and|oh|ok|okay|hey|hi) (?:, )?)?(?:(?:i|we) (?:would|do|really) "
                      r"(?:really |so |just )?(?:love|like|prefer|appreciate|enjoy) it|it would (?:really |just )?be "
                      r"(?:really |so |very |super )?(?:great|nice|lovely|good|awesome|perfect|ideal|cool|brilliant|"
                      r"amazing|fantastic|wonderful|helpful)) if\b(?: ,)?")
_WISH_VERB = re.compile(r"\b(?:ended up|end up|ends up|were|was|would be|could be|would end up|could end up|got|"
                        r"went|would go|could go|sat|stood)\b")


def _wishes(text: str, notes: list[str]) -> str:
    """"i would love it if the cups ended up in a ring": the wish opener is dropped, and the first verb of the result
    after it ("ended up", "were") too; the rest is read as any clause."""
    out = text
    for m in reversed(list(_WISH_IF.finditer(text))):
        rest = out[m.end():]
        end = re.search(r"[.;!?]", rest)
        clause, tail = (rest[:end.start()], rest[end.start():]) if end else (rest, "")
        verb = _WISH_VERB.search(clause)
        if verb is not None:
            clause = clause[:verb.start()] + clause[verb.end():]
        notes.append(f"'{m.group(0).strip(' ,')}' dropped (a wish for the result, no condition)")
        out = out[:m.start()] + clause + tail
    return re.sub(r"  +", " ", out).strip()


# "i think the plates would look nice in a circle": an opinion opener asks for nothing, and a result
# said as how it looks is the result itself ("would be in a circle")
_OPINION = re.compile(r"\b(?:i think|i guess|i reckon|i suppose|i feel like|i believe)(?: that)?\b(?: ,)?")
_LOOKS = re.compile(r"\b(would|will|might|could) look (?:nice|good|great|lovely|better|neat|tidy|best)\b")
# "diagonally behind and to the left of X": two directions already say the diagonal; the word is dropped
_SIDE = r"(?:behind|in front(?: of)?|to the (?:left|right)(?: of)?|(?:left|right)(?: of)?)"
_DIAGONALLY = re.compile(r"\bdiagonally (?=" + _SIDE + r" (?:and|,) " + _SIDE + r"\b)")
# Comparatives of a side: "further left than X" is "left of X"
_FURTHER = re.compile(r"\b(?:further|farther|more) (?:to the )?(left|right) (?:than|of)\b")
# "closer to the star", "further from the bowl", "far away from the scissors" (no "than", not the robot):
# a distance, never a side
_VIEWER = r"(?:the robot|the camera|the viewer|me|you|us|yourself|the robot arm)\b"
_NEARER_TO_OBJECT = re.compile(r"\b(?:(?:closer|nearer|further|farther)(?: away)? (?:to|from)|(?:far )?away from|far from) (?!" + _VIEWER +
                               r")(?:(?!\bthan\b)[^,;.!?])*(?=[,;.!?]|$)")
# "infornt", "infrnt": "infront" (lexicon) with one slip
_IN_FRONT_SLIPS = re.compile(r"\bin(?:fornt|frnot|frnt|fron|fromt|frotn|ftont|frunt|froont|fronnt)\b")
# An exclusion between commas belongs to the noun phrase before it: "the mugs, except the blue one, behind"
_EXCEPT_COMMAS = re.compile(r", ((?:except for|except|apart from|other than|but not|excluding|save for) [a-z0-9 ]+?) ,")
_NEITHER = re.compile(r"\b(?P<lead>(?:that|which|who) (?:is|are) |(?P<noun>[a-z]+) )neither (?P<a>[a-z]+) "
                      r"nor (?P<b>[a-z]+)\b")
# "put the toys back in a line": "back" (again, as before) right before a pattern phrase is no side ("at the back in a
# line", "in back of" keep it)
_BACK_AGAIN = re.compile(r"(?<!\bthe )(?<!\bat )(?<!\bto )(?<!\bin )\bback (?=(?:in|into|to) (?:a|an|one) (?:(?:nice|neat|"
                         r"straight|single|tidy|big|small) )?(?:" + "|".join(sorted(lx.PATTERN_NOUNS)) + r")\b)")
_OFF = re.compile(r"\b(left|right|front|side) off (?=the|a|an|one|object|its|their)\b")
_WITH_PATTERNS = frozenset(("line", "circle", "rectangle"))
_JOIN_LEADS = (("together", "with"), ("along", "with"), ("with",))
_JOIN_TAILS = (("as", "well"), ("too",), ("also",))
_CLAUSE_END = frozenset((",", ";", ".", "!", "?", ":", "then", "but"))


def smooth(tokens: list[str], vocab: SceneVocabulary, db) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` with the rules of the module docstring applied (``db``: the prior
    database, whose keys say which clauses have a pattern)."""
    notes: list[str] = []
    text = " ".join(tokens)
    text = _hedges(text, notes)
    if "if" in tokens:
        text = _wishes(text, notes)
    for pattern, repl in _MODAL_RES:
        for m in pattern.finditer(text):
            notes.append(f"'{m.group(0)}' read as '{repl}'" if repl else f"'{m.group(0)}' dropped (a polite request)")
        text = re.sub(r"  +", " ", pattern.sub(repl, text)).strip()
    for rx, repl, what in ((_DIAGONALLY, "", "'diagonally' before two directions"), (_OPINION, "", "an opinion opener"), (_LOOKS, r"\1 be", "a result said as a look"),
                           (_POLITE_IF, "", "a polite 'if'"), (_BACK_AGAIN, "", "'back' (again) before a pattern"), (_FURTHER, r"\1 of", "a comparative of a side"),
                           (_IN_FRONT_SLIPS, "in front", "a slip of 'infront'"), (_EXCEPT_COMMAS, r" \1 ",
                                                                              "an exclusion between commas")):
        for m in rx.finditer(text):
            notes.append(f"'{m.group(0).strip(' ,')}' read as '{m.expand(repl).strip()}' ({what})")
        text = re.sub(r"  +", " ", rx.sub(repl, text)).strip()
    near = _NEARER_TO_OBJECT.search(text)
    if near:
        raise ParseError(f"'{near.group(0).strip()}' says how near, not on which side; the parser reads "
                         f"'closer to me than X' / 'farther from the robot than X' (front / behind) but no distance "
                         f"to an object.", remedy="Say the side: left of, right of, in front of or behind.")
    if re.search(r"\bif\b", text):
        raise ParseError(f"'{text}' has a condition ('if ...'); the parser does not check conditions.",
                         remedy="Say what to do without the condition, or check it yourself first.")
    if "neither" in text:
        text = _neither(text, vocab, notes)
    for m in _OFF.finditer(text):
        notes.append(f"'{m.group(1)} off' read as '{m.group(1)} of'")
    text = _OFF.sub(r"\1 of ", text)
    text = _result_openers(text, notes)
    tokens = text.split()
    if set(tokens) & wordbook.word_set("position_participles"):
        tokens = _position_participles(tokens, vocab, notes)
    if "with" in tokens:
        tokens = _with_relation(tokens, vocab, db, notes)
    if "with" in tokens:
        tokens = _joined_members(tokens, vocab, db, notes)
    if {"too", "also", "well"} & set(tokens):
        tokens = _also_moved(tokens, vocab, notes)
    if "both" in tokens:
        tokens = _floating_both(tokens, vocab, notes)
    return tokens, notes


_COPULA = (r"(?: (?:should|will|would|must|needs to|has to|ought to) (?:be|have)| is| are| has| looks like"
           r"| should look like)?")
_AT_THE_END = r"(?: (?:at|by|in) the end(?: of it| of this)?)"  # "what i would like to see at the end:"
_PATTERN_AHEAD = r"(?:in|into|as) (?:a|an|one) \w+"
_ON_AHEAD = r"(?:on top of|on|onto|atop|upon) (?:the|object)\b"  # "the postcard lying on the white parcel"
_OPENER_CACHE: dict[frozenset[str], re.Pattern] = {}


def _opener_re() -> re.Pattern:
    words = wordbook.word_set("result_openers")
    rx = _OPENER_CACHE.get(words)
    if rx is None:
        alts = "|".join(re.escape(w) for w in sorted(words, key=len, reverse=True))
        rx = re.compile(r"(?:^|(?<=[.;!?:] ))(?:(?:at|by|in) the end(?: ,)? )?(?:(?:the|my|your|our) )?(?:" + alts
                        + r")" + _AT_THE_END + "?" + _COPULA + r"(?: [:,])?(?= )")
        _OPENER_CACHE.clear()
        _OPENER_CACHE[words] = rx
    return rx


def _result_openers(text: str, notes: list[str]) -> str:
    """"The end result should be the banana behind the plate", "result: ...": the opener is dropped."""
    rx = _opener_re()
    for m in rx.finditer(text):
        notes.append(f"'{m.group(0).strip()}' dropped (a description of the result follows)")
    return re.sub(r"  +", " ", rx.sub("", text)).strip()


def _position_participles(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"the banana sitting behind the plate": a participle of position right before a relation or a
    pattern phrase, after an object (and words that only say "be", "end up"), is dropped."""
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    ends = sorted(r.end for r in refs)
    participles = wordbook.word_set("position_participles")
    for k, t in enumerate(tokens):
        if t not in participles:
            continue
        ahead = " ".join(tokens[k + 1:k + 6])
        if re.match(_ON_AHEAD, ahead) and _described_on(tokens, k, vocab):
            notes.append(f"'{t} on' after an object, the whole clause a description of the result: read as 'on' "
                         f"(a tower)")
            return _position_participles(tokens[:k] + tokens[k + 1:], vocab, notes)
        if not (re.match(_RELATION_AHEAD, ahead) or re.match(_PATTERN_AHEAD, ahead)):
            continue
        before = [e for e in ends if e <= k]
        if not before or not all(lx.is_filler(w) or w in lx.VERBS for w in tokens[before[-1]:k]):
            continue
        notes.append(f"'{t}' between an object and its relation read as 'put' (dropped)")
        return _position_participles(tokens[:k] + tokens[k + 1:], vocab, notes)
    return tokens


_CLAUSE_ENDS = frozenset((".", ";", "!", "?", ":", ",", "and", "then"))


def _described_on(tokens: list[str], k: int, vocab: SceneVocabulary) -> bool:
    """"(what I'd like to see:) the postcard lying on the white parcel": the participle at ``k`` follows the
    clause's one object (only fillers before it) and the object after "on" ends the clause, so the clause
    describes the result (a tower) rather than which postcard ("put the postcard lying on the parcel behind
    the scale" keeps its description)."""
    s = k
    while s > 0 and tokens[s - 1] not in _CLAUSE_ENDS:
        s -= 1
    try:
        subject = find_refs(tokens[s:k], vocab, [False] * (k - s))
    except ParseError:
        return False
    if len(subject) != 1 or subject[0].end != k - s or not all(lx.is_filler(w) for w in tokens[s:s + subject[0].start]):
        return False
    m = k + 1
    while m < len(tokens) and tokens[m] in ("on", "top", "of", "onto", "atop", "upon"):
        m += 1
    try:
        under = match_reference(tokens, m, vocab, allow_postmodifiers=False)
    except ParseError:
        return False
    return under is not None and (under.end == len(tokens) or tokens[under.end] in _CLAUSE_ENDS)


def _floating_both(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"the star and the heart both go behind the plate": a "both" after two objects joined by
    "and" (or after a phrase naming exactly two) says nothing more; before a noun it stays."""
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    ends = {r.end: (j, r) for j, r in enumerate(refs)}
    for k, t in enumerate(tokens):
        if t != "both" or k not in ends or k + 1 in {r.start for r in refs}:
            continue
        j, r = ends[k]
        def gap(a: int) -> list[str]:  # the words between refs[a - 1] and refs[a]
            return tokens[refs[a - 1].end:refs[a].start] if a > 0 else []
        pair = gap(j) == ["and"] and gap(j - 1) not in (["and"], [","])  # two objects, not a list of three
        if pair or (r.mode == "all" and len(r.candidates) == 2):
            notes.append(f"'both' after '{' '.join(tokens[(refs[j - 1].start if pair else r.start):k])}' dropped")
            return _floating_both(tokens[:k] + tokens[k + 1:], vocab, notes)
    return tokens


def _also_moved(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"put the star behind the bottle and the heart too" -> "put the star and the heart behind the
    bottle": an object added after the reference object with "too"/"as well" moves as well."""
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    for b, c in zip(refs, refs[1:]):
        tail = next((t for t in _JOIN_TAILS if tuple(tokens[c.end:c.end + len(t)]) == t), ())
        if not tail or tokens[b.end:c.start] not in (["and"], [","], [",", "and"]):
            continue
        e = c.end + len(tail)
        if e < len(tokens) and tokens[e] not in _CLAUSE_END:
            continue
        s, _ = _clause(tokens, b.start)
        while s > 0 and tokens[s - 1] == ",":  # the clause runs back over commas: "behind the bottle, the heart"
            s, _ = _clause(tokens, s - 1)
        sides = [k for k in range(s, b.start) if tokens[k] in lx.DIRECTION_WORDS]
        movers = [r for r in refs if s <= r.start and sides and r.end <= sides[0]]
        if not sides or not movers:
            continue
        a = movers[-1]
        new = tokens[:a.end] + ["and", *tokens[c.start:c.end]] + tokens[a.end:b.end] + tokens[e:]
        notes.append(f"'{' '.join(tokens[b.end:e])}' after the reference object read as 'and {c.words}' "
                     f"moved too")
        return _also_moved(new, vocab, notes)
    return tokens


def _hedges(text: str, notes: list[str]) -> str:
    def drop(m: re.Match) -> str:
        said = m.group(0).strip(" ,")
        rule = _NOT_ALONE.get(said)
        if rule is not None and not rule.match(text[m.end():]):
            return m.group(0)
        notes.append(f"'{said}' before a relation dropped (it says how far, not where)")
        return ""
    return re.sub(r"  +", " ", _HEDGE_RE.sub(drop, text)).strip()


def _neither(text: str, vocab: SceneVocabulary, notes: list[str]) -> str:
    def fix(m: re.Match) -> str:
        a, b = m.group("a"), m.group("b")
        if vocab.match_color([a], 0) is None or vocab.match_color([b], 0) is None:
            return m.group(0)  # "neither the cup nor the bowl": refused as before
        if m.group("noun") and vocab.match_noun([m.group("noun")], 0) is None:
            return m.group(0)
        lead = m.group("lead") if not m.group("noun") else f"{m.group('noun')} that are "
        notes.append(f"'neither {a} nor {b}' read as 'not {a} or {b}'")
        return f"{lead}not {a} or {b}"
    return _NEITHER.sub(fix, text)


def _with_relation(tokens: list[str], vocab: SceneVocabulary, db, notes: list[str]) -> list[str]:
    """"the mugs in a circle with the jug behind the bucket": "with" right after a line, circle or rectangle phrase,
    before an object, a relation phrase and another named object (no pronoun), joins a second clause: read as
    ", and". "with the bottle behind them" (a pronoun) and "in a line with the bowl" are left to the other readers."""
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    starts = {r.start: r for r in refs}
    for k, t in enumerate(tokens):
        if t != "with" or k == 0 or k + 1 not in starts:
            continue
        clause = _clause(tokens, k)
        head = tokens[clause[0]:k]
        try:
            keys = find_pattern_keys(head, vocab, db, [False] * len(head))
        except ParseError:
            continue
        if not keys or max(b for _, b, _ in keys) != len(head) or \
                not {m.pattern for _, _, m in keys} & _WITH_PATTERNS or "spatial" in {m.pattern for _, _, m in keys}:
            continue  # the pattern phrase must end right before "with"
        if not any(r.end <= clause[0] + min(a for a, _, _ in keys) and r.start >= clause[0] for r in refs):
            continue  # its members are named before it
        member = starts[k + 1]
        tail = tokens[member.end:clause[1]]
        try:
            rels = find_relations(tail, [False] * len(tail), db)
        except ParseError:
            continue
        if len(rels) != 1 or rels[0][0] != 0:
            continue
        anchor = starts.get(member.end + rels[0][1])
        if anchor is None or anchor.end != clause[1] or tokens[anchor.start] in _POINTING:
            continue
        notes.append(f"'with' after '{' '.join(head)}' read as ', and' (a relation of its own follows)")
        return _with_relation(tokens[:k] + [",", "and"] + tokens[k + 1:], vocab, db, notes)
    return tokens


_POINTING = frozenset(("it", "them", "its", "their", "this", "that", "these", "those", "each", "one"))


def _joined_members(tokens: list[str], vocab: SceneVocabulary, db, notes: list[str]) -> list[str]:
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    starts = {r.start: r for r in refs}
    for k, t in enumerate(tokens):
        if t != "with":
            continue
        lead = next(ld for ld in _JOIN_LEADS if k + 1 >= len(ld) and tuple(tokens[k - len(ld) + 1:k + 1]) == ld)
        s = k - len(lead) + 1
        if s > 0 and tokens[s - 1] == ",":
            s -= 1
        after = starts.get(k + 1)
        if after is None or not any(r.end <= s for r in refs):
            continue
        clause = _clause(tokens, k)
        words = set(tokens[clause[0]:clause[1]])
        if words & set(lx.DIRECTION_WORDS) or words & {"same", "colour", "color", "matching"}:
            continue  # "with the bottle behind them", "the cups with the same colour as ...": not members
        # read without "orderly", "neat" (dropped later): "form an orderly ring" is the pattern even in a
        # scene with a ring, and its noun is then no member before "with"
        kept = [j for j in range(clause[0], clause[1]) if tokens[j] not in lx.PATTERN_MODIFIERS]
        try:
            keys = find_pattern_keys([tokens[j] for j in kept], vocab, db, [False] * len(kept))
        except ParseError:
            continue
        patterns = {m.pattern for _, _, m in keys}
        if not (patterns & _WITH_PATTERNS or ("tower" in patterns and len(lead) == 2)) or "spatial" in patterns:
            continue
        said = {kept[j] for a, b, _ in keys for j in range(a, b)}
        if not any(r.end <= s and not said & set(range(r.start, r.end)) for r in refs):
            continue
        while after.end + 1 < len(tokens) and tokens[after.end] in ("and", ",") and after.end + 1 in starts:
            after = starts[after.end + 1]  # "together with the heart and the star"
        last = max((r for r in refs if r.end <= s and not said & set(range(r.start, r.end))),
                   key=lambda r: r.end)  # the members named before "with"
        tail = next((t for t in _JOIN_TAILS if tuple(tokens[after.end:after.end + len(t)]) == t), ())
        e = after.end + len(tail)
        loose = tokens[s] == "," and bool(tail)  # "in a line, with the banana as well"
        if (len(lead) == 1 and last.end != s and not loose) or {",", "and", "another"} & set(tokens[last.end:s]):
            continue  # "make another line with the phones": 'with' names that pattern's members
        new = ["and", *tokens[k + 1:after.end]]
        notes.append(f"'{' '.join(tokens[s:e])}' read as '{' '.join(new)}' after '{last.words}' "
                     f"(more members of the pattern)")
        out = tokens[:last.end] + new + tokens[last.end:s] + tokens[e:]
        return _joined_members(out, vocab, db, notes)
    return tokens


def _clause(tokens: list[str], k: int) -> tuple[int, int]:
    s = k  # "arrange the mugs in a line, with the banana": a comma does not end it before "with"
    while s > 0 and tokens[s - 1] not in _CLAUSE_END - {","}:
        s -= 1
    e = k
    while e < len(tokens) and tokens[e] not in _CLAUSE_END - {","}:
        e += 1
    return s, e
