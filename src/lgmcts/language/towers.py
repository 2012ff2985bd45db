"""Towers with an order: "A at the bottom, then B, C on top", "B in the middle", "from top to bottom".

:func:`split_ordered_towers` looks at each sentence (up to ``.``, ``;``, ``!``, ``?``) for
tower order words: a bottom or middle word, "on top"/"at the top" not followed by "of", or
"from bottom to top" / "from top to bottom". Such a sentence, from the clause of its tower
word ("stack", "tower", ... a tower key of the prior database) to its end, is one tower;
without a tower word, the whole sentence is. Everything before that clause is returned for
the ordinary clause parser.

Inside the tower part, the items are the pieces between ",", ":", "then", "and", "next",
"with", ... . Each item is an object reference, a bare colour or the end of a name ("A" for
"letter A") of the group the tower word names ("stack the blocks with red at the bottom"),
with an optional position: bottom, middle (towers of odd height), top. Positioned items
take their slots; the others fill the remaining slots bottom to top in the order written
(reversed by "from top to bottom"); members of the group the words do not place come last,
in id order (recorded). When the order words run over objects listed before them a second time
("stack the red box, the plate and the apple: box at the bottom, then the plate, and the apple on
top"), an item naming a listed object again is that object, at the later mention's place. An item
that is not exactly one object (or fits two listed ones), two items for one slot, or words left
over are a :class:`ParseError`, never a guess.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> from lgmcts.language.priors_db import prior_database
>>> objs = tuple(SceneObject(i, "block", c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, c in enumerate(["red", "blue", "green"]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> rest, towers = split_ordered_towers("stack the blocks with green at the bottom and red on top".split(), v, prior_database())
>>> rest, [t.ids for t in towers]
([], [(2, 1, 0)])
"""

from __future__ import annotations

from dataclasses import dataclass

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.grounding import ObjectRef, match_reference
from lgmcts.language.spans import find_pattern_keys, find_refs, find_relations
from lgmcts.language.vocabulary import SceneVocabulary

_SENTENCE_END = (".", ";", "!", "?")
_DELIMS = frozenset((",", ":", "then", "and", "next", "finally", "with", "followed", "by", "after", "that", "last",
                     "lastly", "first", "firstly", "second", "third", "fourth", "afterwards"))
_DETERMINERS = frozenset(("the", "a", "an", "this", "that"))
_LABEL_GLUE = frozenset(("at", "on", "in", "the", "as", "of", "to", "goes", "go", "is", "be", "sits", "very",
                         "position", "level", "layer", "its", "place", "put", "placed"))
_DIRECTION_PHRASES = {("from", "bottom", "to", "top"): "up", ("bottom", "to", "top"): "up",
                      ("from", "top", "to", "bottom"): "down", ("top", "to", "bottom"): "down",
                      ("from", "the", "bottom", "up"): "up", ("from", "the", "top", "down"): "down",
                      ("bottom", "up"): "up", ("top", "down"): "down",
                      ("from", "the", "bottom"): "up", ("from", "the", "top"): "down"}  # not before "of"


@dataclass(frozen=True)
class OrderedTower:
    """One tower read from order words: ids bottom to top, the words and notes."""

    ids: tuple[int, ...]
    words: str
    notes: tuple[str, ...]


def _is_order_sentence(toks: list[str], has_tower_word: bool = False) -> bool:
    if has_tower_word and ("first" in toks or "last" in toks or "lastly" in toks):
        return True  # "make a stack: blue block first, then ..."
    for k, t in enumerate(toks):
        if t in lx.TOWER_BOTTOM_WORDS or t in lx.TOWER_MIDDLE_WORDS:
            return True
        if t in lx.TOWER_TOP_WORDS and (k + 1 >= len(toks) or toks[k + 1] != "of"):
            if k > 0 and toks[k - 1] in ("on", "at", "the"):
                return True
    return False


_EACH_OTHER = (("one", "on", "top", "of", "the", "other"), ("one", "on", "top", "of", "another"),
               ("on", "top", "of", "each", "other"), ("on", "top", "of", "one", "another"))


def _tower_spans(toks: list[str], vocab: SceneVocabulary, db, reserved: list[bool]) -> list[tuple[int, int]]:
    """Spans of tower words: tower keys of the prior database and "on top of each other"; marks them reserved."""
    out = []
    for k in range(len(toks)):
        for phrase in _EACH_OTHER:
            if tuple(toks[k:k + len(phrase)]) == phrase and not any(reserved[k:k + len(phrase)]):
                out.append((k, k + len(phrase)))
                for j in range(k, k + len(phrase)):
                    reserved[j] = True
    spans = find_pattern_keys(toks, vocab, db, reserved)
    out += [(s, e) for s, e, m in spans if m.pattern == "tower"]
    return sorted(out)


def _tower_key_start(toks: list[str], vocab: SceneVocabulary, db) -> int | None:
    spans = _tower_spans(toks, vocab, db, [False] * len(toks))
    return spans[0][0] if spans else None


def split_ordered_towers(tokens: list[str], vocab: SceneVocabulary, db) -> tuple[list[str], list[OrderedTower]]:
    """``(tokens left for the clause parser, ordered towers)`` (see the module docstring)."""
    rest: list[str] = []
    towers: list[OrderedTower] = []
    sentence: list[str] = []
    for t in [*tokens, "."]:
        if t not in _SENTENCE_END:
            sentence.append(t)
            continue
        key = _tower_key_start(sentence, vocab, db) if sentence else None
        if sentence and key is None:
            _refuse_unordered(sentence, vocab, db)
        if sentence and _is_order_sentence(sentence, key is not None):
            start = 0
            if key is not None:
                start = key
                while start > 0 and sentence[start - 1] not in (",", "and", "then", ":", "while", "also"):
                    start -= 1
                start = _listed_before(sentence, start, vocab, db)
            stop = _tower_end(sentence, start)  # "..., and put the scissors behind the book": a clause of its own
            towers.append(_read_tower(sentence[start:stop], key - start if key is not None else None, vocab, db))
            rest.extend(sentence[:start])
            if stop < len(sentence):
                rest.extend([";", *sentence[stop:]])
        else:
            rest.extend(sentence)
        rest.append(t)
        sentence = []
    while rest and rest[-1] in _SENTENCE_END:
        rest.pop()
    if rest and not any(t not in lx.PUNCT_TOKENS and not lx.is_filler(t) for t in rest):
        rest = []
    return rest, towers


def _listed_before(sentence: list[str], start: int, vocab: SceneVocabulary, db) -> int:
    """Where the tower's objects begin when a list of names ("the black pen, the red pen and the pencil on top of
    each other") runs back from ``start`` over commas and "and": each earlier part only names objects (and a verb or
    fillers), with no pattern or relation of its own. Otherwise ``start``."""
    out = start
    while out > 0 and sentence[out - 1] in (",", "and"):
        j = out - 1
        lo = j
        while lo > 0 and sentence[lo - 1] not in (",", "and", "then", ":", ";", "while", "also"):
            lo -= 1
        part = sentence[lo:j]
        if not part or not _only_names(part, vocab, db):
            break
        out = lo
    return out


def _only_names(part: list[str], vocab: SceneVocabulary, db) -> bool:
    reserved = [False] * len(part)
    try:
        if find_pattern_keys(part, vocab, db, reserved) or find_relations(part, reserved, db):
            return False
        refs = find_refs(part, vocab, reserved)
    except ParseError:
        return False
    if not refs:
        return False
    covered = {k for r in refs for k in range(r.start, r.end)}
    return all(k in covered or lx.is_filler(t) or t in lx.VERBS for k, t in enumerate(part))


_ORDER_ADVERBS = frozenset(("alternately", "alternating", "alternate", "ascending", "descending", "increasing",
                            "decreasing", "sorted", "ordered", "reversed", "alphabetically", "alphabetical",
                            "respectively"))


def _refuse_unordered(sentence: list[str], vocab: SceneVocabulary, db) -> None:
    """A sentence of a line, circle or rectangle (no tower word) with order words for its members
    ("put the mugs in a line, the red one in the middle"; "..., red first"; "alternately", "in a
    descending line"): those patterns keep no
    order, so the order words would be lost. A ParseError, never a tower and never a silent drop."""
    spans = find_pattern_keys(sentence, vocab, db, [False] * len(sentence))
    kinds = {m.pattern for _, _, m in spans if m.pattern not in ("tower", "spatial")}
    if not kinds:
        return
    middle = [t for t in sentence if t in lx.TOWER_MIDDLE_WORDS or t in lx.TOWER_BOTTOM_WORDS]
    ends = [t for k, t in enumerate(sentence) if t in ("first", "last", "lastly") and k > 0
            and (vocab.match_color([sentence[k - 1]], 0) is not None or vocab.is_noun_word(sentence[k - 1])
                 or sentence[k - 1] in ("one", "ones"))]
    sorting = [t for t in sentence if t in _ORDER_ADVERBS]  # never absorbed into the pattern phrase
    said = (middle or ends or sorting)[:1]
    if said:
        pattern = sorted(kinds)[0]
        raise ParseError(f"'{' '.join(t for t in sentence if t not in lx.PUNCT_TOKENS)}': '{said[0]}' gives the "
                         f"{pattern} an order, and a {pattern} goal keeps no order of its members; the parser will "
                         f"not drop the order words.",
                         remedy=f"Leave the order out ('put the mugs in a {pattern}'), or place the objects one by "
                                f"one with left of / behind / ... .")


_ORDER_WORDS = lx.TOWER_BOTTOM_WORDS | lx.TOWER_TOP_WORDS | lx.TOWER_MIDDLE_WORDS
_CLAUSE_VERBS = lx.VERBS | lx.KEEP_LEAD_VERBS | frozenset(("line", "stack", "pile", "make", "build", "form"))


def _tower_end(sentence: list[str], start: int) -> int:
    """Where the tower part of a sentence ends: at ",", "and" or "then" before a verb, when no order
    word follows ("stack the pots with red at the bottom then blue, and put the scissors behind the book")."""
    for k in range(start + 1, len(sentence) - 1):
        if sentence[k] not in (",", "and", "then"):
            continue
        j = k
        while j < len(sentence) and sentence[j] in (",", "and", "then", "please"):
            j += 1
        if j < len(sentence) and sentence[j] in _CLAUSE_VERBS and any(t in _ORDER_WORDS for t in sentence[start:k]) \
                and not any(t in _ORDER_WORDS for t in sentence[j:]):
            return k
    return len(sentence)


def _ends_in_name(seg: list[str], vocab: SceneVocabulary) -> bool:
    """Whether the last word of ``seg`` ends a name of the scene after a colour or determiner ("the yellow can",
    where "can" is also a filler): then it is the object, not a modal."""
    for j in range(len(seg)):
        m = vocab.match_noun(seg, j)
        if m is not None and m[0] == len(seg):
            return j == 0 or seg[j - 1] in _DETERMINERS or any(
                (vocab.match_color(seg, i) or (None,))[0] == j for i in range(j))
    return False


def _read_tower(toks: list[str], key: int | None, vocab: SceneVocabulary, db) -> OrderedTower:
    words = " ".join(t for t in toks if t not in lx.PUNCT_TOKENS)
    reserved = [False] * len(toks)
    _tower_spans(toks, vocab, db, reserved)
    direction = "up"
    k = 0
    while k < len(toks):
        for phrase, d in _DIRECTION_PHRASES.items():
            if tuple(toks[k:k + len(phrase)]) == phrase and toks[k + len(phrase):k + len(phrase) + 1] != ["of"]:
                direction = d
                for j in range(k, k + len(phrase)):
                    reserved[j] = True
                break
        k += 1
    group: ObjectRef | None = None
    items: list[tuple[ObjectRef, str | None]] = []
    notes: list[str] = []
    segment: list[int] = []

    def flush() -> None:
        nonlocal group
        if not segment:
            return
        seg = [toks[i] for i in segment]
        label, seg = _label(seg)
        head = lx.singular(_head_word(group, vocab)) if group is not None else ""
        def droppable(t: str) -> bool:  # "a" alone may be the letter A ("B at the bottom, A on top")
            if t == "a" and vocab.word_letter("a") and len(seg) == 1:
                return False
            return (lx.is_filler(t) or t in lx.VERBS) and t != "one" and not (
                head and (vocab.match_noun([head, t], 0) or (0,))[0] == 2)

        while seg and droppable(seg[0]):  # fillers and verbs around the item, not inside it
            seg = seg[1:]
        while seg and droppable(seg[-1]) and not _ends_in_name(seg, vocab):  # "the yellow can": the object
            seg = seg[:-1]
        seg = [t for t in seg if t not in ("one", "ones")] if seg and seg[-1] in ("one", "ones") and len(seg) > 1 else seg
        if seg in (["these"], ["those"], ["them"]) and ":" in toks[segment[-1] + 1:] and not items and label is None:
            return  # "stack these in order: A, B, C": the pronoun stands for the list after the colon
        if not seg:
            if label is not None:
                raise ParseError(f"'{words}': the position '{label}' names no object.",
                                 remedy="Say which object goes there, e.g. 'the red block at the bottom'.")
            return
        ref = _item(seg, vocab, group)
        if ref is None and label is None:
            ref = _on_previous(seg, vocab, group, items)
        if ref is None:
            raise ParseError(f"'{words}': could not read '{' '.join(seg)}' as one object of the tower.",
                             remedy="Name each object of the tower, e.g. 'red block at the bottom, then the "
                                    "blue block, then the green block on top'.")
        if group is None and label is None and ref.mode == "all" and not items:
            group = ref
            return
        items.append((ref, label))

    inside = [False] * len(toks)  # "the red and green blocks" is one phrase: its "and" splits nothing
    try:
        for r in find_refs(toks, vocab, list(reserved)):
            # "red , and the yellow block": two items (a second determiner), never one phrase
            if any(toks[k] in _DELIMS for k in range(r.start, r.end)) and not any(
                    toks[k] in _DETERMINERS and toks[k - 1] in (",", "and") for k in range(r.start + 1, r.end)):
                for k in range(r.start, r.end):
                    inside[k] = True
    except ParseError:
        pass
    for i, t in enumerate(toks):
        if reserved[i] or (t in _DELIMS and not inside[i]):
            flush()
            segment = []
            continue
        segment.append(i)
    flush()
    if not items:
        raise ParseError(f"'{words}' gives tower positions but names no objects for them.",
                         remedy="Say e.g. 'stack the blocks: red at the bottom, then blue, then green'.")
    items = _merge_repeated(items, group, words)
    ids: list[tuple[int, str | None]] = []
    kinds = {_noun_ids(ref, vocab) for ref, _ in items} - {None}
    for ref, label in items:
        cands = ref.candidates
        if group is not None:
            cands = tuple(c for c in cands if c in group.candidates) or cands
        elif len(kinds) == 1 and _noun_ids(ref, vocab) is None:  # "purple packet at the bottom, white on top"
            cands = tuple(c for c in cands if c in next(iter(kinds))) or cands
        if len(cands) != 1:
            raise ParseError(f"'{ref.words}' in '{words}' is not one object: it matches {list(cands)}.",
                             remedy="Add a colour or use an id, e.g. 'object 3'.")
        ids.append((cands[0], label))
    members = list(group.candidates) if group is not None else []
    n = max(len(members), len({i for i, _ in ids}))
    if len({i for i, _ in ids}) != len(ids):
        raise ParseError(f"'{words}' names an object twice in the tower.", remedy="Name each object once.")
    if group is not None and any(i not in members for i, _ in ids):
        extra = [i for i, _ in ids if i not in members]
        members = members + extra
        n = len(members)
    slots: list[int | None] = [None] * n
    for i, label in ids:
        if label is None:
            continue
        at = {"bottom": 0, "top": n - 1, "middle": n // 2}[label]
        if label == "middle" and n % 2 == 0:
            raise ParseError(f"'{words}': a tower of {n} has no single middle.", remedy="Say which level instead.")
        if slots[at] is not None:
            raise ParseError(f"'{words}' puts two objects at the {label}.", remedy="Give each position one object.")
        slots[at] = i
    free = [i for i, label in ids if label is None]
    if direction == "down":
        free.reverse()
    unplaced = [m for m in sorted(members) if m not in {i for i, _ in ids}]
    if unplaced:
        notes.append(f"the order words do not place {unplaced}: they go on the free levels in id order")
    for i in free + unplaced:
        slots[slots.index(None)] = i
    if direction == "down" and not any(label for _, label in ids):
        notes.append("listed from top to bottom")
    if len(slots) < 2:
        raise ParseError(f"'{words}' makes a tower of one object.", remedy="Name at least two objects to stack.")
    notes.append(f"tower bottom to top as the order words say: {slots}")
    return OrderedTower(tuple(int(s) for s in slots), words, tuple(notes))


def _on_previous(seg: list[str], vocab: SceneVocabulary, group: ObjectRef | None,
                 items: list[tuple[ObjectRef, str | None]]) -> ObjectRef | None:
    """"the blue cup on the timer" right after the timer's item: the object, on the level above the item before it
    (its free slot comes next, bottom to top). Only when what it rests on is exactly the item just before, and that
    item is not the top (the words would contradict the order)."""
    if not items or items[-1][1] == "top":
        return None
    below = items[-1][0]
    for p, t in enumerate(seg):
        if t not in ("on", "onto", "atop") or p == 0:
            continue
        rest = seg[p + 1:]
        rest = rest[2:] if rest[:2] == ["top", "of"] else rest
        under = _item(rest, vocab, group) if rest else None
        if under is not None and set(under.candidates) == set(below.candidates) and len(under.candidates) == 1:
            return _item(seg[:p], vocab, group)
    return None


def _label(seg: list[str]) -> tuple[str | None, list[str]]:
    """The position named in an item (bottom/middle/top) and the item without its position words."""
    label = None
    out: list[str] = []
    k = 0
    while k < len(seg):
        t = seg[k]
        if t in lx.TOWER_BOTTOM_WORDS or t in lx.TOWER_MIDDLE_WORDS or t in lx.TOWER_TOP_WORDS:
            label = "bottom" if t in lx.TOWER_BOTTOM_WORDS else "middle" if t in lx.TOWER_MIDDLE_WORDS else "top"
            while out and out[-1] in _LABEL_GLUE:
                out.pop()
            k += 1
            if label == "top" and k < len(seg) and seg[k] == "of":
                k = len(seg)  # "on top of it / of the blue block": what it rests on is the item below
            continue
        out.append(t)
        k += 1
    return label, out


def _item(seg: list[str], vocab: SceneVocabulary, group: ObjectRef | None) -> ObjectRef | None:
    try:
        ref = match_reference(seg, 0, vocab)
    except ParseError:
        ref = None
    if ref is not None and ref.end == len(seg):
        return ref
    if group is not None:
        head = _head_word(group, vocab)
        for form in ([lx.singular(head), *seg], [*seg, lx.singular(head)]):
            try:
                ref = match_reference(form, 0, vocab)
            except ParseError:
                ref = None
            if ref is not None and ref.end == len(form):
                return ref
    m = vocab.match_color(seg, 0)
    if m is not None and m[0] == len(seg):
        return ObjectRef(0, len(seg), " ".join(seg), tuple(sorted(m[2])), "the", 1)
    return None


def _merge_repeated(items: list[tuple[ObjectRef, str | None]], group: ObjectRef | None,
                    words: str) -> list[tuple[ObjectRef, str | None]]:
    """A position item that names again an object listed before it is that object's position:
    "the red block and the blue block, blue at the bottom" (the blue block at the bottom, not any blue
    object), "..., the red one at the bottom". It must fit exactly one of the listed objects."""
    def ids_of(ref: ObjectRef) -> tuple[int, ...]:
        if group is not None:
            return tuple(c for c in ref.candidates if c in group.candidates) or ref.candidates
        return ref.candidates

    out = list(items)
    second_run = _second_run(items, ids_of)
    k = 0
    while k < len(out):
        ref, label = out[k]
        listed = [j for j, (r, lab) in enumerate(out[:k]) if lab is None and len(ids_of(r)) == 1]
        fits = [j for j in listed if ids_of(out[j][0])[0] in ids_of(ref)]
        if label is None and fits and second_run:
            if len(fits) > 1:
                raise ParseError(f"'{ref.words}' in '{words}' could be any of "
                                 f"{[out[j][0].words for j in fits]}; the parser will not pick one.",
                                 remedy="Name the object with its colour and noun, e.g. 'then the blue block'.")
            out[k] = out[fits[0]]  # "A, B and C: A at the bottom, then B, C on top": the later mention's place
            del out[fits[0]]
            continue
        if label is None or not fits or (len(ids_of(ref)) == 1 and len(fits) == 1 and not _bare(ref)):
            if label is not None and len(fits) == 1 and len(ids_of(ref)) == 1:
                out[fits[0]] = (out[fits[0]][0], label)  # "A and B, the B block at the bottom"
                del out[k]
                continue
            k += 1
            continue
        if len(fits) > 1:
            raise ParseError(f"'{ref.words}' in '{words}' could be any of "
                             f"{[out[j][0].words for j in fits]}; the parser will not pick one.",
                             remedy="Name the object with its colour and noun, e.g. 'the blue block at the bottom'.")
        out[fits[0]] = (out[fits[0]][0], label)
        del out[k]
    return out


def _second_run(items: list[tuple[ObjectRef, str | None]], ids_of) -> bool:
    """The order words run over the objects listed before them a second time ("stack the red box, the
    plate and the apple: box at the bottom, then the plate, and the apple on top"): a position word
    names again an object listed, without one, before it. Then an item without a position that names a
    listed object again is that object at the later place (never a second object)."""
    firsts = [j for j, (r, lab) in enumerate(items) if lab is None and len(ids_of(r)) == 1]
    return any(lab is not None and any(ids_of(items[j][0])[0] in ids_of(r) for j in firsts if j < q)
               for q, (r, lab) in enumerate(items))


def _bare(ref: ObjectRef) -> bool:
    return len(ref.words.split()) == 1


def _head_word(group: ObjectRef, vocab: SceneVocabulary) -> str:
    """The last word of the group's noun ("the packets that are not on the tray": "packets")."""
    toks = group.words.split()
    for k in range(len(toks)):
        m = vocab.match_noun(toks, k)
        if m is not None:
            return toks[m[0] - 1]
    return toks[-1]


def _noun_ids(ref: ObjectRef, vocab: SceneVocabulary) -> frozenset[int] | None:
    """Ids of the kind an item names ("the yellow packet": every packet), None for a bare colour."""
    toks = ref.words.split()
    for k in range(len(toks)):
        m = vocab.match_noun(toks, k)
        if m is not None:
            return m[1]
    return None
