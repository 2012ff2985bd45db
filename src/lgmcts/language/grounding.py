"""Object references grounded in a scene: "the red blocks", "object 3", "one bowl", ...

:class:`~lgmcts.language.vocabulary.SceneVocabulary` indexes a scene's names, categories,
colours and bare letters; :func:`match_reference` reads one noun phrase
starting at a token position and returns an :class:`ObjectRef`: the objects the phrase
describes (``candidates``) and how many of them it asks for (``mode``/``count``). Which of
several candidates are taken for a quantifier ("one block") is decided by the caller, who
knows the goal (see :mod:`lgmcts.language.offline`).

Supported forms (``REF``):

* ids: ``object 3``, ``objects 1, 2 and 4``, ``id 7``;
* determiner + colours + head: ``all red objects``, ``the blue block``, ``every letter``,
  ``the red and green blocks``, ``the white and the blue bottle`` (one object of each colour),
  ``two of the cups``, ``any bowl``, ``both bowls``, ``one cube``;
* bare letters of a scene with letters: ``B``, ``the E``; ``a`` is the letter A only where no
  article fits (``put a heart left of a`` is the heart left of A; ``a block`` stays an article);
* post-modifiers (:mod:`lgmcts.language.postmodifiers`): ``that are (not) X``;
* comparison: ``HEAD whose color is the same as REF``, ``everything that has the same color
  as REF`` (the compared object itself is not included);
* exclusion: ``HEAD except REF`` / ``but`` / ``other than`` / ``apart from`` / ``excluding``;
  only members of HEAD are removed, so ``the red one(s)`` refers back to the head.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("block", "red"), ("block", "blue"), ("cube", "green")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> ref = match_reference("all blocks except the blue one".split(), 0, v)
>>> ref.candidates, ref.mode
((0,), 'all')
>>> match_reference("the cubes".split(), 0, v).candidates  # own name first
(2,)
"""

from __future__ import annotations

from dataclasses import dataclass

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.postmodifiers import definite_ids, read_postmodifiers
from lgmcts.language.sizes import SIZE_WORDS, pick_by_size
from lgmcts.language.vocabulary import SceneVocabulary, read_colors, read_head

__all__ = ["ObjectRef", "SceneVocabulary", "definite_ids", "match_reference"]

_AFTER_COLOUR = frozenset(("under", "beneath", "below", "underneath", "over", "onto", "atop", "upon"))
_ID_WORDS = ("object", "objects", "obj", "id", "ids", "item", "items", "number")
_CONJ = (",", "and", "or")


@dataclass(frozen=True)
class ObjectRef:
    """A noun phrase grounded in the scene.

    Attributes:
        start, end: token span ``[start, end)`` of the phrase.
        words: the phrase as written (normalised tokens).
        candidates: ids of the objects the phrase describes, ascending.
        mode: ``"all"`` (every candidate), ``"the"`` (exactly ``count`` candidates must
            exist: definite reference) or ``"choose"`` (pick ``count`` of the candidates).
        count: number asked for (``"the"``/``"choose"``), None for ``"all"``.
        notes: remarks for the evidence (e.g. what a comparison resolved to).
    """

    start: int
    end: int
    words: str
    candidates: tuple[int, ...]
    mode: str
    count: int | None = None
    notes: tuple[str, ...] = ()


def _id_list(tokens: list[str], i: int) -> tuple[int, list[int]]:
    """Numbers joined by commas/and/or from ``i``: ``(end, numbers)``."""
    out: list[int] = []
    j = i
    while j < len(tokens):
        t = tokens[j]
        if t.isdigit():
            out.append(int(t))
            j += 1
            k = j
            while k < len(tokens) and tokens[k] in _CONJ:
                k += 1
            if k < len(tokens) and tokens[k].isdigit() and k > j:
                j = k
                continue
            break
        break
    return j, out


def _match_ids(tokens: list[str], i: int, v: SceneVocabulary) -> ObjectRef | None:
    j = i
    if j < len(tokens) and tokens[j] == "the":
        j += 1
    if j >= len(tokens) or tokens[j] not in _ID_WORDS:
        return None
    j += 1
    while j < len(tokens) and tokens[j] in ("with", "id", "ids", "number", "numbers", "no"):
        j += 1
    end, ids = _id_list(tokens, j)
    if not ids:
        return None
    missing = [k for k in ids if not v.scene.has(k)]
    if missing:
        raise ParseError(f"'{' '.join(tokens[i:end])}' names object id(s) {missing}, which the scene does not have.",
                         remedy=f"Use one of the scene's ids: {list(v.scene.ids)}.")
    uniq = tuple(sorted(set(ids)))
    return ObjectRef(i, end, " ".join(tokens[i:end]), uniq, "the", len(uniq))


def _determiner(tokens: list[str], i: int) -> tuple[int, str | None, int | None]:
    """Read a determiner/quantifier: ``(end, mode or None, count)``; mode None: none seen."""
    t = tokens[i] if i < len(tokens) else ""
    nxt = tokens[i + 1:i + 3]
    if t == "all":
        j = i + 1
        if j < len(tokens) and tokens[j] == "of":
            j += 1
        if j < len(tokens) and tokens[j] in ("the", "these", "those"):
            j += 1
        return j, "all", None
    if t in ("every", "each"):  # "each of the cups", "every single block", "every one of the cups"
        j = i + 1
        for lead in (["single"], ["one", "of", "the"], ["of", "the"], ["of", "these"], ["of", "those"]):
            if tokens[j:j + len(lead)] == lead:
                j += len(lead)
                break
        return j, "all", None
    if t == "both":
        j = i + 1
        if tokens[j:j + 2] == ["of", "the"]:
            j += 2
        elif j < len(tokens) and tokens[j] == "the":
            j += 1
        return j, "the", 2
    if t == "either":
        j = i + 1
        if tokens[j:j + 2] == ["of", "the"]:
            j += 2
        return j, "choose", 1
    if t == "any":
        j = i + 1
        n = lx.parse_number(tokens[j]) if j < len(tokens) else None
        if n is not None and j + 1 < len(tokens):
            j += 1
        else:
            n = 1
        if tokens[j:j + 2] == ["of", "the"]:
            j += 2
        return j, "choose", n
    if t in ("a", "an"):
        return i + 1, "choose", 1
    n = lx.parse_number(t)
    if n is not None:
        if nxt == ["of", "the"]:
            return i + 3, "choose", n
        return i + 1, "choose", n
    if t in ("the", "these", "those", "this", "that"):
        j = i + 1
        n = lx.parse_number(tokens[j]) if j < len(tokens) else None
        if n is not None and tokens[j] != "one":
            return j + 1, "the", n
        return j, "the", None
    return i, None, None


def _name_list(tokens: list[str], end: int, v: SceneVocabulary, cands: frozenset[int],
               notes: list[str]) -> tuple[int, frozenset[int]]:
    """"the letters a, b and c": a plural head followed by the words that complete its members' names."""
    head = lx.singular(tokens[end - 1])
    ids: set[int] = set()
    j = end
    while j < len(tokens):
        m = v.match_noun([head, tokens[j]], 0)
        if m is None or m[0] != 2 or not (m[1] & cands):
            break
        ids |= set(m[1] & cands)
        k = j + 1
        while k < len(tokens) and tokens[k] in _CONJ:
            k += 1
        if k > j + 1 and k < len(tokens):
            nxt = v.match_noun([head, tokens[k]], 0)
            if nxt is not None and nxt[0] == 2:
                j = k
                continue
        j += 1
        break
    if not ids:
        return end, cands
    notes.append(f"'{' '.join(tokens[end - 1:j])}' names {sorted(ids)}")
    return j, frozenset(ids)


def _one_of_each_colour(tokens: list[str], i: int, end: int, head_at: int,
                        colors: list[tuple[str, frozenset[int]]], head_ids: frozenset[int]) -> int:
    """"the white and the blue bottle": colours joined by "and" over one singular noun name one object
    each; the count of objects (one a colour), or a ParseError when a colour names none or several."""
    noun = " ".join(tokens[head_at:end])
    for name, ids in colors:
        hit = sorted(ids & head_ids)
        if len(hit) != 1:
            said = " ".join(tokens[i:end])
            what = f"no {name} {noun}" if not hit else f"{len(hit)} {name} {lx.plural(noun)} (ids {hit})"
            raise ParseError(f"'{said}' names one {noun} of each colour, but the scene has {what}.",
                             remedy=f"Name the objects one by one, e.g. 'the {name} {noun} and ...', or use ids.")
    return len(colors)


def match_reference(tokens: list[str], i: int, v: SceneVocabulary, *,
                    allow_postmodifiers: bool = True) -> ObjectRef | None:
    """Read one object reference starting at ``tokens[i]``; None when there is none there.

    Raises:
        ParseError: the phrase is a reference but names nothing in the scene (an unknown id,
            a comparison with an ambiguous object, ...).
    """
    if i >= len(tokens):
        return None
    by_id = _match_ids(tokens, i, v)
    if by_id is not None:
        return by_id
    all_ids = frozenset(v.scene.ids)
    j, mode, count = _determiner(tokens, i)
    notes: list[str] = []
    size = None  # "the big brown parcel": picks by volume once the rest is read (lgmcts.language.sizes)
    if j + 1 < len(tokens) and tokens[j] in SIZE_WORDS and tokens[j + 1] not in SIZE_WORDS \
            and v.match_noun(tokens, j) is None:  # "the mini fridge": a name of the scene, no size word
        size, j = tokens[j], j + 1
    if j < len(tokens) and tokens[j] in lx.EVERYTHING_WORDS:
        end, colors = read_colors(tokens, j + 1, v)  # "everything red": every red object
        cands, number, generic = all_ids, "pl", True
        if colors:
            cands = cands & frozenset().union(*(ids for _, ids in colors))
        mode = mode or "all"
    else:
        j2, colors = read_colors(tokens, j, v)
        head = read_head(tokens, j2, v)
        if head is None and j2 < len(tokens) and v.word_letter(tokens[j2]) and (colors or tokens[i] == "the"):
            head = (j2 + 1, v.word_letter(tokens[j2]), "sg", False)  # "the a", "the red a": the letter A
        if head is not None and j > i and tokens[i] == "a" and v.word_letter("a") and not colors \
                and head[0] == j + 1 and len(tokens[j]) == 1:
            listed = (j + 1 < len(tokens) and tokens[j + 1] in _CONJ) or (i > 0 and tokens[i - 1] in _CONJ)
            if not listed:
                raise ParseError(f"'a {tokens[j]}' could be the letters A and {tokens[j].upper()}, or one letter "
                                 f"{tokens[j].upper()}; the parser will not pick one of the readings.",
                                 remedy=f"Say 'A and {tokens[j].upper()}' or 'the letter {tokens[j].upper()}'.")
            head = None  # "put a b and c in a line": the letters A, B and C, not "a (letter) B"
        if head is None and colors and tokens[i] == "the" and j == i + 1 and len(colors) == 1 \
                and len(colors[0][1]) == 1 and (j2 == len(tokens) or lx.is_filler(tokens[j2])
                                                or tokens[j2] in lx.DIRECTION_WORDS or tokens[j2] in _AFTER_COLOUR):
            # "put the black behind the star": the one black object; never "the purple elephants"
            head = (j2, frozenset(v.scene.ids), "sg", True)  # (several: no reference, the colour is refused)
        if head is None and colors:  # "an orange", "the red orange": the last colour word is the noun
            j2, colors, head = _colour_as_noun(tokens, j, j2, v, colors)
        if head is None and j > i and tokens[i] == "a" and v.word_letter("a"):
            # "put A left of C": no noun phrase follows "a", so it is no article but the letter A
            j, mode, count, colors = i, "the", None, []
            head = (i + 1, v.word_letter("a"), "sg", False)
        if head is None:
            return None
        end, cands, number, generic = head
        if size is not None and (number != "sg" or mode not in (None, "the") or count not in (None, 1)):
            raise ParseError(f"'{' '.join(tokens[i:end])}': the parser reads '{size}' only for one object "
                             f"('the {size} parcel').", remedy="Name the objects by colour or id.")
        if len(colors) > 1 and number == "sg" and mode == "the" and count is None and "or" not in tokens[j:j2]:
            count = _one_of_each_colour(tokens, i, end, j2, colors, cands)  # "the white and the blue bottle"
        if colors:
            cands = cands & frozenset().union(*(ids for _, ids in colors))
        _refuse_unclear_category(tokens, j2, end, v, cands,
                                 frozenset().union(*(ids for _, ids in colors)) if colors else None)
        if generic and j2 < len(tokens) and tokens[j2] in _PIECE_WORDS:
            _refuse_pieces_among_game_pieces(tokens[j2], v, cands)
        if mode is None:
            mode = "all" if number == "pl" else "the"
    if mode == "the" and count is None:
        count = 1 if number == "sg" else None
        if count is None:
            mode = "all"
    if not generic and number == "sg" and end < len(tokens) and tokens[end].isdigit():
        oid = int(tokens[end])  # "block 3": the block with id 3
        if oid not in cands:
            raise ParseError(f"'{' '.join(tokens[i:end + 1])}': object {oid} is not "
                             f"{'in the scene' if not v.scene.has(oid) else 'one of ' + str(sorted(cands))}.",
                             remedy=f"Use an id of such an object: {sorted(cands)}.")
        cands, mode, count, end = frozenset({oid}), "the", 1, end + 1
    if number == "pl" and not generic:
        end, cands = _name_list(tokens, end, v, cands, notes)
    end, cands = read_postmodifiers(tokens, i, end, v, cands, notes, match_reference,
                                    comparisons=allow_postmodifiers)
    if size is not None:  # after "that is brown" / "except ...": the size picks among what is left
        cands, note = pick_by_size(size, cands, v.scene)
        if note:
            notes.append(note)
    words = " ".join(tokens[i:end])
    return ObjectRef(i, end, words, tuple(sorted(cands)), mode, count, tuple(notes))


_PIECE_WORDS = frozenset(("piece", "pieces"))


def _refuse_pieces_among_game_pieces(word: str, v: SceneVocabulary, cands: frozenset[int]) -> None:
    """"the pieces" is any object ("the red pieces" of a kit), but in a scene with game pieces (pawns, dice) it
    could mean those only: refused naming both readings when the two differ."""
    hit = v.match_noun(["game", lx.plural("piece")], 0)
    game = (hit[1] if hit is not None and hit[0] == 2 else frozenset()) & cands
    if game and game != cands:
        raise ParseError(f"'{word}' could mean every object named ({len(cands)}) or only the game pieces "
                         f"({', '.join(v.scene.obj(k).describe() for k in sorted(game))}); the parser will not "
                         "pick one.", remedy="Say 'the game pieces', 'the pawns' or 'all the objects'.")


def _refuse_unclear_category(tokens: list[str], start: int, end: int, v: SceneVocabulary, cands: frozenset[int],
                             coloured: frozenset[int] | None) -> None:
    """Refuse a category word (``tokens[start:end]``) when the scene holds objects that may or may not count as
    members ("the clothes" with a shirt and a hat; of the colours said, ``coloured`` ids, if any): the parser
    does not decide for the user."""
    unclear = v.unclear_members(tuple(tokens[start:end]))
    if coloured is not None:
        unclear = unclear & coloured
    if not unclear:
        return
    word = " ".join(tokens[start:end])
    desc = ", ".join(v.scene.obj(k).describe() for k in sorted(unclear))
    clear = ", ".join(v.scene.obj(k).describe() for k in sorted(cands)) or "none"
    raise ParseError(f"'{word}': it is unclear whether {desc} count{'s' if len(unclear) == 1 else ''} as {word} "
                     f"(the readings considered: with {'it' if len(unclear) == 1 else 'them'}, or only {clear}); "
                     "the parser will not pick one.",
                     remedy=f"Name the objects meant, e.g. 'the {v.scene.obj(min(cands or unclear)).name} and the "
                            f"{v.scene.obj(min(unclear)).name}', or use ids.")


def _colour_as_noun(tokens: list[str], j: int, j2: int, v: SceneVocabulary, colors: list) -> tuple:
    """``(end of colours, colours, head)`` with the last colour word read as the scene noun it also is
    ("an orange": a fruit named orange), or the input and no head.

    Raises:
        ParseError: objects of that colour that are not such a noun exist too ("the blue block left of the
            orange", an orange block and an orange fruit): the colour could stand for "the orange block".
    """
    for cut in range(j2 - 1, j - 1, -1):
        end, before = read_colors(tokens[:cut], j, v)
        if end != cut:
            continue
        head = read_head(tokens, cut, v)
        if head is not None and not head[3] and head[0] >= j2:
            as_colour = v.match_color(tokens, cut)
            others = sorted(as_colour[2] - head[1]) if as_colour is not None else []
            if others:
                word = " ".join(tokens[cut:head[0]])
                raise ParseError(f"'{word}' could be the {word} ({', '.join(v.scene.obj(k).describe() for k in sorted(head[1]))}) "
                                 f"or a {as_colour[1]} object ({', '.join(v.scene.obj(k).describe() for k in others)}); "
                                 "the parser will not pick one of the readings.",
                                 remedy=f"Say the noun after the colour, e.g. 'the {as_colour[1]} "
                                        f"{(lx.name_tokens(v.scene.obj(others[0]).name) or ['object'])[-1]}', or use an id.")
            return cut, before, head
    return j2, colors, None
