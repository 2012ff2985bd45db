"""Words that carry no instruction: reasons, purposes and chat sentences around a request.

People say why they want something and chat before they ask ("ok so we're setting up camp.
first thing, ..."; "line up the jars so I can grab them"; "stack the pots because we need the
space"). Two readers, both sound: they drop words only when nothing of the goal can depend on them.

* :func:`drop_reasons` (on the whole instruction, right after typo correction): a **purpose or
  reason clause** ("so (that) I / they / the kids ...", "because ...", "to make room ...", "in order
  to ...") up to the end of its sentence (or, opening a sentence, up to its comma) is dropped with a
  note. One that says where other objects go or that they stay ("so the red mug is in front of the
  stove", "so that the knives can go on the right", "so the lantern stays put") is refused: the
  parser will not guess whether it is a goal; one whose subject is "it"/"they" ("arrange them so
  that they form a line") describes the result and is left to the clause reader. ", so" before a request ("the stove is hot, so don't
  touch it") is read as a sentence boundary.
* :func:`chat_piece` (per sentence, after the sentence failed to parse): a **chat sentence** names
  no pattern, relation, colour, request verb, negation or keep word, and either no object at all
  ("ugh, my desk is a mess today") or only objects that a later clause names again ("The mugs are
  everywhere. Put them in a circle."). The parser skips it, with a note, only when other sentences
  give goals. A statement about an object that no clause names again ("The lantern is fragile.")
  is refused with its own message: it may mean that the object must stay.

>>> " ".join(drop_reasons("line up the jars so i can grab them easily .".split(), [])[0])
'line up the jars .'
>>> " ".join(drop_reasons("the stove is hot , so do not touch the stove".split(), [])[0])
'the stove is hot . do not touch the stove'
"""

from __future__ import annotations

import re

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx, wordbook

_SUBJECTS = frozenset(("i", "we", "you", "they", "it", "he", "she", "everything", "nothing", "everyone", "the",
                       "my", "our", "your", "there", "that", "people", "guests", "kids", "nobody"))
_REQUEST_STARTS = frozenset(("do", "dont", "please", "leave", "keep", "stack", "line", "pile", "make", "build", "form",
                             "arrange", "never"))
_NOT_PURPOSE = frozenset(("it", "sure", "make", "just", "like", "and", "or", "do"))  # "make it so the star ..."
_SENTENCE_END = frozenset((".", "!", "?", ";", ":"))
_INFINITIVE_PURPOSES = (("to", "make", "room"), ("to", "make", "space"), ("to", "make", "some", "room"),
                        ("to", "make", "some", "space"), ("to", "free", "up"), ("to", "save", "space"),
                        ("to", "save", "room"), ("to", "clear", "space"), ("to", "clear", "some"),
                        ("in", "order", "to"))
# words that make a reason say where objects go, or that they stay: never dropped with it
_PLACING = frozenset(("on", "onto", "atop", "top", "bottom", "stack", "stacked", "pile", "piled", "tower", "line",
                      "lined", "row", "circle", "ring", "put", "place", "placed", "go", "goes", "sit", "sits",
                      "stand", "stands", "end", "ends", "stay", "stays", "remain", "remains", "move", "moved",
                      "moves", "touch", "touched", "keep", "leave", "left", "right", "front", "behind", "back",
                      "next", "near", "beside", "between", "around", "under", "above", "below", "than", "from",
                      "farther", "further", "closer", "nearer", "away", "toward", "towards", "robot", "viewer"))
_PLACING = _PLACING | frozenset().union(lx.DIRECTION_WORDS, lx.PROXIMITY_CUES, lx.PATTERN_NOUNS)
_CHAT_MARKERS = frozenset(("i", "we", "you", "he", "she", "it", "they", "there", "here", "this", "that", "is", "are",
                           "am", "was", "were", "be", "been", "have", "has", "had", "will", "would", "can", "could",
                           "should", "hi", "hello", "hey", "morning", "evening", "afternoon", "night", "good",
                           "thanks", "thank", "thx", "cheers", "time", "ugh", "lol", "day", "today", "tonight",
                           "now", "soon", "later", "ahead", "my", "our", "guys", "everyone", "nice", "great", "guests",
                           "friends", "kids", "people", "family"))
# never "corrected" by the typo reader ("morning" is no "moving")
KNOWN_WORDS = _CHAT_MARKERS | frozenset(("because", "cause", "room", "space", "order", "reach", "grab", "best",
                                         "awesome", "amazing", "brilliant", "perfect", "thanks", "cool"))
_BLOCKERS = frozenset().union(lx.VERBS, lx.DIRECTION_WORDS, lx.NEGATION_WORDS, lx.KEEP_NEGATED_VERBS,
                               lx.KEEP_STAY_VERBS, lx.KEEP_LEAD_VERBS, lx.PATTERN_NOUNS, lx.EVERYTHING_WORDS,
                               lx.GENERIC_NOUNS_PL, lx.KNOWN_COLORS, lx.PROXIMITY_CUES,
                               set(lx.STRUCTURAL_WORDS) - {"that", "when", "more", "less", "some"})
_BE = frozenset(("am", "are", "is", "was", "were"))
_GENERIC_ONLY = frozenset(("the", "a", "this", "that")) | frozenset(lx.GENERIC_NOUNS_SG)


_LINKED = frozenset(("is", "are", "was", "be", "been", "seems", "sounds", "feels", "looks", "that", "if", "it", "all",
                     "not", "s"))


def drop_sign_offs(tokens: list[str], notes: list[str]) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` without sign-off remarks (the wordbook's ``sign_offs``: "no rush", "ok") at the end of a
    sentence that asks for something before them (a comma before them may stay out too).

    >>> " ".join(drop_sign_offs("line up the cups , no rush".split(), [])[0])
    'line up the cups'
    >>> " ".join(drop_sign_offs("do not touch the gloves ok".split(), [])[0])
    'do not touch the gloves'
    >>> " ".join(drop_sign_offs("no rush".split(), [])[0])
    'no rush'
    """
    phrases = sorted((tuple(p.split()) for p in wordbook.word_set("sign_offs")), key=len, reverse=True)
    if not phrases or not set(tokens) & {w for p in phrases for w in p}:
        return tokens, notes
    out = list(tokens)
    k = len(out)
    while k > 0:
        if k < len(out) and out[k] not in _SENTENCE_END:
            k -= 1
            continue
        end = k  # a sentence ends at ``end`` (exclusive)
        hit = next((p for p in phrases if end - len(p) > 0 and tuple(out[end - len(p):end]) == p), None)
        if hit is not None:
            start = end - len(hit)
            before = start - 1 if out[start - 1] == "," else start
            if out[start - 1] in _LINKED:  # "if that is ok": the remark is part of a clause (read elsewhere)
                k -= 1
                continue
            words = [w for w in out[:before][::-1]]
            sentence = []
            for w in words:
                if w in _SENTENCE_END:
                    break
                sentence.append(w)
            if any(not lx.is_filler(w) for w in sentence):
                notes.append(f"'{' '.join(hit)}' dropped (a remark that asks for nothing)")
                del out[before:end]
                k = before
                continue
        k -= 1
    return out, notes


def drop_wise_remarks(tokens: list[str], notes: list[str]) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` without a leading "<word>-wise," remark ("colour-wise, ...", "space-wise, ..."), which
    says what the request is about and asks for nothing: only at the start of a sentence and before a comma.

    >>> " ".join(drop_wise_remarks("size wise , stack the boxes".split(), [])[0])
    'stack the boxes'
    >>> " ".join(drop_wise_remarks("stack the wise , boxes".split(), [])[0])
    'stack the wise , boxes'
    """
    out = list(tokens)
    k = 0
    while k + 2 < len(out):
        if (k == 0 or out[k - 1] in _SENTENCE_END) and out[k + 1] == "wise" and out[k + 2] == "," \
                and out[k].isalpha():
            notes.append(f"'{out[k]}-wise' dropped (a remark that asks for nothing)")
            del out[k:k + 3]
            continue
        k += 1
    return out, notes


def drop_reasons(tokens: list[str], notes: list[str]) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` without purpose and reason clauses (see the module docstring)."""
    if not set(tokens) & {"so", "because", "cause", "to", "order"}:
        return tokens, notes
    out: list[str] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        opened = len(out) - next((j for j in range(len(out) - 1, -1, -1) if out[j] in _SENTENCE_END), -1) - 1
        start = all(lx.is_filler(w) or w == "," for w in out[len(out) - opened:])  # "ok so the block goes ...": no reason
        if t == "so" and out and out[-1] == "," and k + 1 < len(tokens) and \
                (tokens[k + 1] in lx.VERBS or tokens[k + 1] in _REQUEST_STARTS):
            out[-1] = "."  # "the stove is hot, so don't touch it": a request of its own
            k += 1
            continue
        end = _reason_end(tokens, k, start)
        if end is None:
            out.append(t)
            k += 1
            continue
        tail = tokens[k:end]
        placing = [w for w in tail if w in _PLACING]
        subject = [w for w in tail[1:3] if w != "that"][:1]
        if placing and (start or subject in (["it"], ["they"])):
            out.append(t)  # "arrange them so that they form a line": a result clause, read by the clauses
            k += 1
            continue
        if placing:
            raise ParseError(f"'{' '.join(tail)}' gives a reason that itself says where objects go or that they "
                             f"stay ('{placing[0]}'); the parser will not guess whether it is part of the goal.",
                             remedy="Say it as an instruction of its own (e.g. 'put the red mug in front of the "
                                    "stove'), or leave the reason out.")
        notes.append(f"'{' '.join(w for w in tail if w != ',')}' dropped (a reason or purpose, it asks for nothing)")
        while out and out[-1] in (",", "and"):
            out.pop()
        k = end + 1 if end < len(tokens) and tokens[end] == "," and start else end
    return out, notes


def _reason_end(tokens: list[str], k: int, start: bool) -> int | None:
    """Where the reason clause starting at ``k`` ends (exclusive), or None when none starts there."""
    t = tokens[k]
    nxt = tokens[k + 1] if k + 1 < len(tokens) else ""
    if t == "so" and not start and (nxt in _SUBJECTS or nxt == "that") and tokens[k - 1] not in _NOT_PURPOSE:
        pass
    elif t in ("because", "cause") and nxt not in ("of",):
        if start:  # "Because we need the space, stack the pots."
            for j in range(k + 1, len(tokens)):
                if tokens[j] == ",":
                    return j
                if tokens[j] in _SENTENCE_END:
                    return None
            return None
    elif not start and any(tuple(tokens[k:k + len(p)]) == p for p in _INFINITIVE_PURPOSES):
        pass
    else:
        return None
    j = k + 1
    while j < len(tokens) and tokens[j] not in _SENTENCE_END and tokens[j] not in ("then", "but"):
        if tokens[j] in (",", "and") and j + 1 < len(tokens) and \
                (tokens[j + 1] in lx.VERBS or tokens[j + 1] in _REQUEST_STARTS):
            break
        j += 1
    return j


_TYPO_NOTE = re.compile(r"^'[a-z]+' read as '([a-z]+)' \(\d+ edits?\)$")  # lgmcts.language.typos' notes


def typo_products(notes) -> frozenset[str]:
    """The words typo correction turned other words into ("'lake' read as 'take' (1 edit)" -> "take")."""
    return frozenset(m.group(1) for n in notes if (m := _TYPO_NOTE.match(n)))


def chat_piece(tokens: list[str], refs, keys: bool, later_words: frozenset[str],
               guessed: frozenset[str] = frozenset()) -> str | None:
    """Why the sentence ``tokens`` is chat (a note), None when it is not, or a ParseError to raise.

    Args:
        tokens: the sentence; refs: its object references (``find_refs``); keys: whether it has a
            pattern key or relation phrase; later_words: the words of every reference of the goals
            the other sentences gave.
    """
    if keys:
        return None
    taken = set()
    real = []
    for r in refs:
        if set(tokens[r.start:r.end]) <= _GENERIC_ONLY:  # "here's the thing"
            continue
        real.append(r)
        taken.update(range(r.start, r.end))
    words = [t for k, t in enumerate(tokens) if k not in taken and t not in lx.PUNCT_TOKENS]
    for k, t in enumerate(tokens):
        if k in taken or t not in _BLOCKERS:
            continue
        if t in lx.PROXIMITY_CUES and (k + 1 == len(tokens) or tokens[k + 1] in lx.PUNCT_TOKENS):
            continue  # "class is over": no object after it
        if t in lx.VERBS and t.endswith("ing") and k and tokens[k - 1] in _BE and not real:
            continue  # "we are setting up camp": narration, no request
        if t in guessed and (t in lx.VERBS or t in lx.MENTION_VERBS or t in lx.KEEP_NEGATED_VERBS) and not real:
            continue
        return None
    if not any(t in _CHAT_MARKERS for t in words):
        return None  # "the kettles too": a fragment of a request, never chat
    sentence = " ".join(w for w in tokens if w not in lx.PUNCT_TOKENS)
    missing = [r for r in real if r.words not in later_words]
    if missing:
        raise ParseError(f"'{sentence}' says something about {missing[0].words} but asks for nothing, and no other "
                         f"clause names it; the parser will not guess whether it must stay or may move.",
                         remedy=f"Say what to do with it ('leave {missing[0].words} where it is'), or leave the "
                                f"sentence out.")
    return f"'{sentence}' skipped (a sentence that asks for nothing)"
