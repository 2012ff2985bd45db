"""Rephrasing before the clauses are read: chatter, kind words, "on each other", "A on B on C".

:func:`rephrase` runs on the whole instruction's tokens, after typo correction and before the
rewrites of :mod:`lgmcts.language.discourse`; it returns new tokens and one note per change
(for the evidence). It first rewords noun compounds and set phrases
(:func:`lgmcts.language.compounds.reword`: "the plant pots", "the pots of paint", "on the far side of").
Each rule is a change of wording that keeps the meaning:

0. **Joiners**: "as well as" before a verb is "and", "after which" is "then".
1. **Chatter**: "when you are done", "once you have finished" are dropped (they ask for
   nothing; "when the cup is ..." is a condition and stays, to be refused), and so is a label
   before the request ("Task: ...", "the goal is to ...", "end state: ...").
2. **Kind words before a scene noun**: "the soda can" -> "the can", "the coffee mug" -> "the
   mug" (:data:`~lgmcts.language.lexicon.KIND_MODIFIERS`); materials, looks, sizes and states by
   :mod:`lgmcts.language.descriptions` (a size or state only where it cannot single one object out).
3. **"on top of each other"** and its variants become "into a stack", so that "stack the boxes
   on top of each other" is one tower, read like "stack the boxes into a stack".
4. **"the rest of the X"**, **"the remaining X"** -> "the other X" (read by discourse: the X not
   named before).
5. **A letter's shape**: "the L-shaped blocks" -> "the l blocks" (an object named "L-block").
6. **A free order**: "it doesn't matter which goes on top", "the order does not matter", "no
   matter which order", "in any/whatever order" are dropped up to the clause's end (they ask
   for nothing, and their "on top" is no tower order).
7. **Chains of "on"**: "C on B on A" -> "C on B and B on A" (one tower A, B, C: towers that
   chain are one tower); "stack A on B, then C on top" -> "..., then put C on A".
8. **Towers in two sentences and topics**: a sentence of order words without a verb right after a
   stack sentence ("Stack the box, the loaf and the tray. Loaf on the bottom, tray on top.") orders
   that tower; "one red pawn on the other" is "the two red pawn into a stack" (exactly two); a
   sentence opening with one noun phrase and a colon ("The silver coin: put it on the tray") names
   the antecedent of the pronoun after it.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("letter A", "red"), ("letter B", "blue"), ("can", "red")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> " ".join(rephrase("when you are done put the soda can on b on a".split(), v)[0])
'put the can on b and b on a'
"""

from __future__ import annotations

import re

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx, wordbook
from lgmcts.language.compounds import reword
from lgmcts.language.descriptions import drop_descriptions
from lgmcts.language.spans import find_refs
from lgmcts.language.vocabulary import SceneVocabulary, read_colors

_CHATTER = re.compile(r"\b(?:when|once|after|as soon as) (?:you are |you have |you re |youre |you |it is |that is )?"
                      r"(?:done|finished|through|ready)\b(?: (?:with (?:that|this|it)))?"
                      r"|\bthank you(?: (?:very|so) much)?\b|\bthanks (?:a lot|so much)\b")
_LABEL = re.compile(r"(?:^|(?<=[.;!?] ))(?:the |your |my )?(?:goal|task|instruction|instructions|job|command|request|"
                    r"objective|aim|end state|final state|target state|target|result|desired result|plan)"
                    r"(?: (?:here |now )?is(?: to)?| :)(?= )")
_EACH_OTHER = re.compile(r"\b(?:one )?(?:on top of|on|onto|upon|atop) (?:each other|one another)\b"
                         r"|\bone (?:on top of|on|onto|upon|atop) (?:the other|another)\b(?! \w+ (?:on|onto|to|in)\b)")
# "stack one red pawn on the other": the two red pawns (exactly two, as "the two" asks) in one tower
_ONE_ON_OTHER = re.compile(r"\bone ((?:(?!(?:on|onto|upon|atop|top|of|the|other|and)\b)[a-z]+ ){1,4})"
                           r"(?:on top of|on|onto|upon|atop) the other(?: one)?(?= *$| *[,;.!?]| and\b| then\b)")
_ON = ("on", "onto", "upon", "atop")
_JOINERS = re.compile(r"\bas well as(?= (?:put|place|move|stack|line|arrange|make|form|set|pile|build)\b)")
_AFTER_WHICH = re.compile(r"\b(?:after which|and after which|after this|after that)\b")
# "it doesn't matter which goes on top", "the order does not matter", "no matter which order", "in
# whatever order", "in any order", "any order is fine", "the order is up to you": a tail saying the order is free asks for nothing (a tower's order
# is only fixed by order words); it is dropped up to the clause's end, with its "on top"
# The subject may name what is free: "the colour order", "the order of the colours", "the exact spot", "the spacing"
_FREE_SUBJECT = (r"(?:it|this|that|which one|which|(?:the |which |what )?(?:exact |precise |particular |specific )?"
                 r"(?:colou?r )?(?:order|sequence|spot|position|positions|place|placement|spacing|arrangement|distance|"
                 r"gap|gaps|layout|orientation)(?: of (?:the )?[a-z]+)?)")
_ANY_ORDER = re.compile(
    r"(?:(?:,|and|but|;) )*(?:" + _FREE_SUBJECT + r" )?(?:does not|do not|did not|need not|will not|"
    r"would not|should not) matter(?: (?:which|what|who|how|where|in which|in what)\b(?: (?!(?:and|then|but|also)\b)[a-z0-9]+)*)?"
    r"|(?:(?:,|and|but|;) )*" + _FREE_SUBJECT + r" (?:is|are) (?:not important|unimportant|up to you|your choice)\b"
    r"|(?:(?:,|and|but|;) )*(?:whichever|either one|either|any one) (?:goes )?(?:on top|at the bottom)"
    r"(?: is (?:fine|ok|okay))?(?= *$| *[,;.!?])"
    r"|\bin (?:whatever|whichever|any) colou?r order\b"
    r"|(?:(?:,|and|but|;) )*(?:anywhere|wherever|any spot|any place|any position) (?:is|will be|would be|works)"
    r"(?: (?:fine|ok|okay|good|alright|all right))?(?= *$| *[,;.!?])"
    r"|(?:(?:,|and|but|;) )*no matter (?:which|what|the) ?(?:order|one|way)?(?: (?!(?:and|then|but|also)\b)[a-z0-9]+)*"
    r"|(?:(?:,|and|but|;) )*regardless of (?:the )?order\b"
    r"|\bin (?:whatever|whichever|either|any|no particular) order\b"
    r"|(?:(?:,|and|but|;) )*(?:the )?(?:any|either|whatever|whichever) order (?:is|will be|would be|works)"
    r"(?: (?:fine|ok|okay|good|alright|all right))?\b"
    r"|(?:(?:,|and|but|;) )*the order is (?:not important|unimportant|up to you)\b")
_REST = re.compile(r"\b(?:all )?the (?:rest of the|remaining)(?= \w)")


def rephrase(tokens: list[str], vocab: SceneVocabulary) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` with the rephrasings of the module docstring applied."""
    tokens, notes = reword(tokens, vocab)  # noun compounds and set phrases (lgmcts.language.compounds)
    present = set(tokens)
    if "as" in present or "which" in present:  # "stack the bowls as well as line up the cups"
        tokens = _regex(tokens, _JOINERS, "and", notes)
        tokens = [("then" if t == "__then__" else t) for t in _regex(tokens, _AFTER_WHICH, "__then__", notes)]
    if present & {"first", "firstly", "start", "begin"}:  # "First, stack the cups. Then ..." is no tower order
        tokens = _sentence_openers(tokens, notes)
    if present & {"done", "finished", "through", "ready", "thank", "thanks"}:
        tokens = _regex(tokens, _CHATTER, "", notes)
    if present & {"goal", "task", "instruction", "instructions", "job", "command", "request", "objective", "aim",
                  "state", "target", "result", "plan"}:
        tokens = _regex(tokens, _LABEL, "", notes)  # "Task: stack the bowls", "the goal is to ..."
    if present & (lx.KIND_MODIFIERS | wordbook.word_set("kind_modifiers")):
        tokens = _kind_words(tokens, vocab, notes)
    tokens = drop_descriptions(tokens, vocab, notes)  # "the tin mugs", "the little stapler"
    if "other" in present or "another" in present:
        tokens = _regex(tokens, _ONE_ON_OTHER, r"the two \1into a stack", notes)
        tokens = _regex(tokens, _EACH_OTHER, "into a stack", notes)
    if present & {"matter", "regardless", "order", "whichever", "either", "anywhere", "wherever", "important",
                  "unimportant", "choice"}:
        tokens = _regex(tokens, _ANY_ORDER, "", notes)
    if "rest" in present or "remaining" in present:  # "the rest of the blocks": those not named before
        tokens = _regex(tokens, _REST, "the other", notes)
    if "shaped" in present:  # "the L-shaped blocks" -> "the l blocks" (the name "L-block")
        tokens = _regex(tokens, re.compile(r"\b([a-z]) shaped (?=\w)"), r"\1 ", notes)
    if present & {".", ";"} and present & {"bottom", "top"} and present & {"stack", "pile", "tower", "stacked"}:
        tokens = _order_sentences(tokens, notes)
    if "then" in present and "top" in present:
        tokens = _then_on_top(tokens, vocab, notes)
    if ":" in present and present & {"it", "them"}:
        tokens = _topic_colons(tokens, vocab, notes)
    if ":" in present and present & _FLAT_PATTERN_NOUNS:
        tokens = _pattern_colons(tokens, vocab, notes)
    if present & set(_ON):
        tokens = _on_chains(tokens, vocab, notes)
    if "in" in present:
        tokens = _in_colour(tokens, vocab, notes)
    return tokens, notes


_NOT_AFTER_IN_COLOUR = frozenset(("order", "sequence", "then", "first", "last", "pattern", "colour", "color", "colours",
                                  "colors", "shade", "shades", "one", "ones"))


def _in_colour(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"the buttons in white" -> "the buttons that are white": "in" right after a scene noun and before
    colours that end the noun phrase (not before a noun, "the cups in red bowls"; a pattern noun, "in a red
    circle"; or an order, "in red, blue, green order")."""
    out = list(tokens)
    for k in range(len(tokens) - 1, 0, -1):
        if tokens[k] != "in" or not vocab.is_noun_word(tokens[k - 1]):
            continue
        end, colors = read_colors(tokens, k + 1, vocab)
        if not colors:
            continue
        nxt = tokens[end] if end < len(tokens) else ""
        if vocab.match_noun(tokens, end) is not None or nxt in lx.PATTERN_NOUNS or nxt in _NOT_AFTER_IN_COLOUR:
            continue
        out[k:k + 1] = ["that", "are"]
        notes.append(f"'{tokens[k - 1]} in {' '.join(tokens[k + 1:end])}' read as "
                     f"'{tokens[k - 1]} that are {' '.join(tokens[k + 1:end])}'")
    return out


_ORDER_WORDS = frozenset(("bottom", "top"))
_POSITION_VERBS = frozenset(("goes", "go", "sits", "sit", "stands", "stand"))  # "the bag goes at the bottom"
_STACK_WORDS = frozenset(("stack", "pile", "tower", "stacked"))


def _order_sentences(tokens: list[str], notes: list[str]) -> list[str]:
    """"Stack the box, the loaf and the tray. Loaf on the bottom, tray on top.": a sentence of order words
    without a verb (but "goes", "sits" of a position) right after a stack sentence orders that tower (read as
    "...: loaf on the bottom ..."; "; the bag goes at the bottom, ..." too)."""
    out = list(tokens)
    start = 0
    for c, t in enumerate(tokens):
        if t not in _SENTENCE_ENDS:
            continue
        end = next((k for k in range(c + 1, len(tokens)) if tokens[k] in _SENTENCE_ENDS), len(tokens))
        nxt = tokens[c + 1:end]
        if t in (".", ";") and set(tokens[start:c]) & _STACK_WORDS and set(nxt) & _ORDER_WORDS \
                and not any((w in lx.VERBS and w not in _POSITION_VERBS) or w in _PATTERN_VERBS for w in nxt):
            out[c] = ":"
            notes.append(f"'{' '.join(nxt)}' read as the order of the tower before it")
        start = c + 1
    return out


def _then_on_top(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"stack A on B, then C on top": C goes on A (read as "..., then put C on A"; one tower B, A, C)."""
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    for a, b, c in zip(refs, refs[1:], refs[2:]):
        between = tokens[b.end:c.start]
        if tokens[a.end:b.start] in (["on"], ["onto"], ["on", "top", "of"]) and between in (["then"], [",", "then"]) \
                and tokens[c.end:c.end + 2] == ["on", "top"] and (c.end + 2 == len(tokens)
                                                                    or tokens[c.end + 2] in _SENTENCE_ENDS + (",",)):
            new = tokens[:c.start] + ["put"] + tokens[c.start:c.end] + ["on"] + tokens[a.start:a.end] + tokens[c.end + 2:]
            notes.append(f"'{' '.join(tokens[c.start:c.end + 2])}' read as 'put {' '.join(tokens[c.start:c.end])} on "
                         f"{' '.join(tokens[a.start:a.end])}'")
            return new
    return tokens


_PRONOUNS = ("it", "them")
_SENTENCE_ENDS = (".", ";", "!", "?")


def _colon_parts(tokens: list[str], stops: tuple[str, ...]):
    """For each colon with words before it in its sentence and after it: the colon's index, the
    sentence part before it, and the words after it up to the next of ``stops``."""
    start = 0
    for c, t in enumerate(tokens):
        if t in _SENTENCE_ENDS:
            start = c + 1
        if t != ":" or c == start or c + 1 >= len(tokens):
            continue
        end = next((k for k in range(c + 1, len(tokens)) if tokens[k] in stops), len(tokens))
        yield c, tokens[start:c], tokens[c + 1:end]


def _topic_colons(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"The silver coin: put it on the tray": a sentence opening with one noun phrase and a colon,
    then a request with a pronoun, names the pronoun's antecedent (read as "the silver coin, put it ...")."""
    out = list(tokens)
    for c, head, tail in _colon_parts(tokens, _SENTENCE_ENDS):
        try:
            refs = find_refs(head, vocab, [False] * len(head))
        except ParseError:
            continue
        verb = tokens[c + 1] in lx.VERBS or tokens[c + 1] in _PATTERN_VERBS  # (tail is empty before a stop)
        if len(refs) == 1 and refs[0].start == 0 and refs[0].end == len(head) and verb \
                and any(w in _PRONOUNS for w in tail):
            out[c] = ","
            notes.append(f"'{' '.join(head)} :' read as the antecedent of the pronoun after it")
    return out


_FLAT_PATTERN_NOUNS = frozenset(lx.PATTERN_NOUNS) - {"pile", "stack", "tower", "column"}  # towers read colons


def _pattern_colons(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"in a row: A, B, C": a sentence part with a (flat) pattern noun and no object before a colon, and only object
    names after it, is one clause (read as "in a row, A, B, C")."""
    out = list(tokens)
    for c, head, tail in _colon_parts(tokens, _SENTENCE_ENDS + (":",)):
        if not set(head) & _FLAT_PATTERN_NOUNS or set(tail) & (set(lx.PATTERN_NOUNS) | set(lx.VERBS) | set(lx.DIRECTION_WORDS)):
            continue
        try:
            if find_refs(head, vocab, [False] * len(head)):
                continue
            refs = find_refs(tail, vocab, [False] * len(tail))
        except ParseError:
            continue
        covered = {k for r in refs for k in range(r.start, r.end)}
        if len(refs) >= 2 and all(k in covered or w in (",", "and") or lx.is_filler(w) for k, w in enumerate(tail)):
            out[c] = ","
            notes.append(f"'{' '.join(head)} :' read as the pattern of the objects listed after it")
    return out


_OPENERS = (("first", "things", "first"), ("first", "thing"), ("first", "off"), ("first", "of", "all"), ("to", "begin", "with"), ("to", "start", "with"), ("to", "start"), ("to", "begin"),
            ("firstly",), ("first",))


def _sentence_openers(tokens: list[str], notes: list[str]) -> list[str]:
    """Drop "first" / "first of all" / "to start" opening a sentence before a comma or a verb."""
    out: list[str] = []
    k = 0
    while k < len(tokens):
        if not out or out[-1] in (".", ";", "!", "?", ":"):
            for op in _OPENERS:
                n = len(op)
                nxt = tokens[k + n] if k + n < len(tokens) else ""
                if tuple(tokens[k:k + n]) == op and (nxt == "," or nxt in lx.VERBS or nxt in lx.MENTION_VERBS
                                                     or nxt in _PATTERN_VERBS):
                    notes.append(f"'{' '.join(op)}' opening a sentence dropped")
                    k += n + (nxt == ",")
                    break
        if k < len(tokens):
            out.append(tokens[k])
        k += 1
    return out


_PATTERN_VERBS = frozenset(("stack", "line", "pile", "make", "build", "form", "create", "arrange", "heap", "lay"))


def _regex(tokens: list[str], pattern: re.Pattern, repl: str, notes: list[str]) -> list[str]:
    text = " ".join(tokens)
    for m in pattern.finditer(text):
        notes.append(f"'{m.group(0)}' read as '{m.expand(repl).strip()}'" if repl else f"'{m.group(0)}' dropped (it asks for nothing)")
    return pattern.sub(repl, text).split()


def _kind_words(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    out: list[str] = []
    for k, t in enumerate(tokens):
        if (t in lx.KIND_MODIFIERS or t in wordbook.word_set("kind_modifiers")) and vocab.match_noun(tokens, k) is None and vocab.match_noun(tokens, k + 1) is not None \
                and vocab.match_color([t], 0) is None:
            notes.append(f"'{t} {tokens[k + 1]}' read as '{tokens[k + 1]}'")
            continue
        out.append(t)
    return out


def _on_chains(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"C on B on A" -> "C on B and B on A"; each link is a reference, "on", a reference."""
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:  # a reference the clause parser will refuse, with its own message
        return tokens
    for a, b, c in zip(refs, refs[1:], refs[2:]):
        if tuple(tokens[a.end:b.start]) in ((w,) for w in _ON) and tuple(tokens[b.end:c.start]) in ((w,) for w in _ON):
            middle = tokens[b.start:b.end]
            new = tokens[:b.end] + ["and", *middle] + tokens[b.end:]
            notes.append(f"'{' '.join(tokens[a.start:c.end])}' read as '{' '.join(new[a.start:c.end + len(middle) + 1])}'")
            return _on_chains(new, vocab, notes)
    return tokens
