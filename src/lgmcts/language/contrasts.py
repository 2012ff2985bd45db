"""Alternatives named and turned down: "rather than B", "instead of B", "not X but Y", "A, not B".

People say what they do not want next to what they want: "stack the pots rather than lining them
up", "put the flashlight in front of the plate instead of the stove", "line up not the mugs but the
pots", "put the flashlight in front of the stove, not behind it". The turned-down part asks for
nothing, so :func:`drop_rejected` (on the whole instruction, before pronouns are resolved) drops it
with a note, and only where that cannot change which objects a goal moves:

* **"rather than B" / "instead of B"**: B runs to the next comma, the end of its sentence, or a new
  request; it is dropped with the phrase. Opening a sentence ("Instead of stacking the blocks, line
  the blocks up") it runs to the first comma; when the request after it points back with a pronoun
  ("..., line them up") the words stay, to be refused: the pronoun's antecedent is in B.
* **"not X but Y"** (not after a verb's "do"/"should"/...: "do not stack the blocks but ..." is a
  negation): "not X but" is dropped.
* **", not B" / ", and not B" / ", but not B"**: B is a relation ("not behind it") or objects. Objects
  are dropped only when they are none of the objects named before them in the sentence ("the blue
  bowls ..., not the white one"); when they are among them ("the bowls ..., not the white one") the
  sentence could take them out of the group or leave them where they are, and it is refused naming
  both readings.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("pot", "red"), ("pot", "black"), ("mug", "blue"), ("stove", "grey")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> " ".join(drop_rejected("stack the pots rather than lining them up".split(), v, [])[0])
'stack the pots'
>>> " ".join(drop_rejected("put the mug in front of the stove , not behind it".split(), v, [])[0])
'put the mug in front of the stove'
"""

from __future__ import annotations

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.spans import find_refs
from lgmcts.language.vocabulary import SceneVocabulary

_END = frozenset((".", "!", "?", ";", ":"))
_AUX = frozenset(("do", "does", "did", "should", "must", "will", "would", "can", "could", "is", "are", "was", "were",
                  "have", "has", "had", "may", "might", "shall", "and", "or", "if", "why", "definitely", "really"))
_REQUEST = frozenset(("please", "do", "dont", "leave", "keep", "stack", "line", "pile", "make", "build", "form"))
_PRONOUNS = frozenset(("it", "them", "its", "their", "they"))
_RELATION_STARTS = frozenset(("behind", "in", "to", "on", "left", "right", "at", "infront", "front", "next", "near",
                              "beside", "under", "over", "onto", "into", "farther", "further", "closer", "nearer"))


def drop_rejected(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` without the turned-down alternatives of the module docstring."""
    present = set(tokens)
    if "than" in present or "instead" in present:
        tokens = _rather_than(tokens, notes)
    if "not" in present:
        tokens = _not_but(tokens, notes)
        tokens = _comma_not(tokens, vocab, notes)
    return tokens, notes


def _lead(tokens: list[str], k: int) -> int:
    """Length of "rather than" / "instead of" at ``k`` (0 when none)."""
    two = tuple(tokens[k:k + 2])
    return 2 if two in (("rather", "than"), ("instead", "of")) else 0


def _rather_than(tokens: list[str], notes: list[str]) -> list[str]:
    k = 0
    while k < len(tokens):
        n = _lead(tokens, k)
        if not n:
            k += 1
            continue
        opening = k == 0 or tokens[k - 1] in _END
        end = k + n
        if opening:
            while end < len(tokens) and tokens[end] != "," and tokens[end] not in _END:
                end += 1
            rest_end = next((j for j in range(end, len(tokens)) if tokens[j] in _END), len(tokens))
            if end >= len(tokens) or tokens[end] != "," or set(tokens[end:rest_end]) & _PRONOUNS:
                k += 1  # no comma, or "instead of stacking the blocks, line them up": left to be refused
                continue
            drop_to = end + 1
        else:
            while end < len(tokens) and tokens[end] not in _END and tokens[end] != "," and \
                    not (tokens[end] == "and" and end + 1 < len(tokens) and
                         (tokens[end + 1] in lx.VERBS or tokens[end + 1] in _REQUEST)):
                end += 1
            drop_to = end
        if drop_to == k + n:
            k += 1
            continue
        notes.append(f"'{' '.join(tokens[k:end])}' dropped (an alternative turned down)")
        start = k
        if start > 0 and tokens[start - 1] == "," and drop_to < len(tokens) and tokens[drop_to] == ",":
            start -= 1  # "the cups, rather than the bowl, behind the plate"
        tokens = tokens[:start] + tokens[drop_to:]
        k = start
    return tokens


def _not_but(tokens: list[str], notes: list[str]) -> list[str]:
    for k, t in enumerate(tokens):
        if t != "not" or k == 0 or tokens[k - 1] in _AUX or tokens[k - 1] in _END or tokens[k - 1] == ",":
            continue
        for j in range(k + 1, len(tokens)):
            if tokens[j] in _END or tokens[j] == "," or tokens[j] in lx.VERBS:
                break
            if tokens[j] == "but" and j > k + 1:
                notes.append(f"'{' '.join(tokens[k:j + 1])}' dropped (an alternative turned down)")
                return _not_but(tokens[:k] + tokens[j + 1:], notes)
    return tokens


def _comma_not(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    for k, t in enumerate(tokens):
        if t != "not" or k == 0:
            continue
        lead = k - 1
        if tokens[lead] in ("and", "but") and lead > 0 and tokens[lead - 1] == ",":
            lead -= 1
        if tokens[lead] != "," or k + 1 >= len(tokens):
            continue
        end = k + 1
        while end < len(tokens) and tokens[end] != "," and tokens[end] not in _END:
            end += 1
        part = tokens[k + 1:end]
        if part[0] not in _RELATION_STARTS:
            if not _objects_apart(tokens, lead, part, vocab):
                continue
        else:
            _refuse_same_as_kept(tokens, lead, k, end, vocab)
        drop_to = end + 1 if end < len(tokens) and tokens[end] == "," and end + 1 < len(tokens) \
            and tokens[end + 1] not in _END else end
        notes.append(f"'{' '.join(tokens[k:end])}' dropped (an alternative turned down)")
        return _comma_not(tokens[:lead] + tokens[drop_to:], vocab, notes)
    return tokens


# Pattern words of one arrangement: a turned-down "not in a row" after "in a line" turns down the line itself
_SAME_PATTERN = {w: fam for fam, words in (
    ("line", ("line", "lines", "lined", "row", "rows", "straight", "up")),
    ("circle", ("circle", "circles", "circular", "ring", "round")),
    ("tower", ("stack", "stacked", "stacks", "tower", "pile", "piled", "heap", "top")),
    ("rectangle", ("rectangle", "rectangular", "square", "grid", "box")),
) for w in words}


def _refuse_same_as_kept(tokens: list[str], lead: int, k: int, end: int, vocab: SceneVocabulary) -> None:
    """Refuse ", not B" when B turns down an arrangement that the sentence before it asks for ("put the cups in a
    line, not in a row"), or its direction with no other object ("put the cup behind the bowl, not behind it";
    "..., not behind the plate" turns down another reference object and is dropped)."""
    first = max([j + 1 for j in range(lead) if tokens[j] in _END], default=0)
    before, part = tokens[first:lead], tokens[k + 1:end]
    try:
        names_other = bool(find_refs(part, vocab, [False] * len(part)))
    except ParseError:
        names_other = True  # left to the clause reader
    dirs = set() if names_other else {lx.DIRECTION_WORDS[t] for t in part if t in lx.DIRECTION_WORDS} & \
        {lx.DIRECTION_WORDS[t] for t in before if t in lx.DIRECTION_WORDS}
    fams = {_SAME_PATTERN[t] for t in part if t in _SAME_PATTERN and t != "up"} & \
        {_SAME_PATTERN[t] for t in before if t in _SAME_PATTERN}
    if dirs or fams:
        said = " ".join(part)
        raise ParseError(f"'not {said}' turns down {'the ' + sorted(fams)[0] if fams else sorted(dirs)[0]} that the "
                         f"words before it ask for; the parser will not guess which is meant.",
                         remedy="Say only the arrangement or side you want.")


def _objects_apart(tokens: list[str], lead: int, part: list[str], vocab: SceneVocabulary) -> bool:
    """Whether the objects of ``part`` are none of those named before ``lead`` in its sentence;
    raises ParseError when they are among them (two readings); False when ``part`` names none."""
    first = max([j + 1 for j in range(lead) if tokens[j] in _END], default=0)
    try:
        named = find_refs(part, vocab, [False] * len(part))
        before = find_refs(tokens[first:lead], vocab, [False] * (lead - first))
    except ParseError:
        return False
    if not named:
        return False
    ids = {i for r in named for i in r.candidates}
    earlier = {i for r in before for i in r.candidates}
    if ids & earlier:
        words = " ".join(part)
        raise ParseError(f"'not {words}': it could take {words} out of the objects named before it, or say that "
                         f"{words} must not move; the parser will not guess which.",
                         remedy=f"Say 'all ... except {words}' to leave it out, or 'do not move {words}' to keep it "
                                f"in place.")
    return True
