"""Object references grounded in a scene: "the red blocks", "object 3", "one bowl", ...

:class:`SceneVocabulary` indexes a scene's names (with plurals, synonyms and head words:
"letter l" is also a "letter") and colours. :func:`match_reference` reads one noun phrase
starting at a token position and returns an :class:`ObjectRef`: the objects the phrase
describes (``candidates``) and how many of them it asks for (``mode``/``count``). Which of
several candidates are taken for a quantifier ("one block") is decided by the caller, who
knows the goal (see :mod:`lgmcts.language.offline`).

Supported forms (``REF``):

* ids: ``object 3``, ``objects 1, 2 and 4``, ``id 7``;
* determiner + colours + head: ``all red objects``, ``the blue block``, ``every letter``,
  ``the red and green blocks``, ``two of the cups``, ``any bowl``, ``both bowls``, ``one cube``;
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

import re
from dataclasses import dataclass

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx, taxonomy
from lgmcts.language.taxonomy import category_table
from lgmcts.scene.model import Scene

# "whose colour is the same as", "that has the same color as", "of the same colour as", ...
_SAME_COLOR_RE = re.compile(
    r"^(?:(?:whose|with|having|with a) colou?rs? (?:is |are )?(?:the same as|same as|identical to|equal to|"
    r"matches|match|matching|like)(?: that of| the colou?r of| the one of)?"
    r"|(?:(?:that|which) )?(?:has |have |is |are |with |having |of |in |share |shares |sharing )?"
    r"(?:the )?same colou?r (?:as|like)(?: that of)?"
    r"|(?:that |which )?(?:share|shares|sharing|match|matches|matching) (?:the |a )?colou?r (?:of|with)"
    r"|(?:that |which )?(?:are |is )?(?:colou?red )?like)(?= )"
)
_EXCEPT_RE = re.compile(r"^(?:except for|except|but not|but|other than|apart from|excluding|besides|save for)(?= )")
_THAT_ARE_RE = re.compile(r"^(?:that|which|who) (?:are|is)(?P<neg> not)?(?: colou?red| in| of colou?r)?(?= )")
_ID_WORDS = ("object", "objects", "obj", "id", "ids", "item", "items", "number")
_CONJ = (",", "and", "or")
# Names of a multi-word object that may stand for it alone must be at least this long.
_MIN_HEAD_WORD_LEN = 3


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


_TABLES: dict[tuple, tuple] = {}
_TABLES_MAX = 64  # scenes (by names and colours) whose tables are kept


def _taxonomy_version() -> int:
    return taxonomy.version()


def _build_tables(scene: Scene) -> tuple:
    """The lookup tables of a scene's names, synonyms, categories and colours (cached by names)."""
    exact: dict[tuple[str, ...], dict[str, set[int]]] = {}
    loose: dict[tuple[str, ...], dict[str, set[int]]] = {}

    def add(table, form: tuple[str, ...], number: str, oid: int) -> None:
        if form:
            table.setdefault(form, {}).setdefault(number, set()).add(oid)

    for o in scene.objects:
        toks = lx.name_tokens(o.name)
        if not toks:
            continue
        add(exact, toks, "sg", o.id)
        add(exact, toks[:-1] + (lx.plural(toks[-1]),), "pl", o.id)
        heads = {" ".join(toks)}
        if len(toks) > 1:
            heads |= {t for t in (toks[0], toks[-1]) if len(t) >= _MIN_HEAD_WORD_LEN}
        for h in heads:
            for syn in lx.synonyms(h):
                form = tuple(syn.split())
                if form == toks:
                    continue
                add(loose, form, "sg", o.id)
                add(loose, form[:-1] + (lx.plural(form[-1]),), "pl", o.id)
    exact_t = {k: {n: frozenset(v) for n, v in d.items()} for k, d in exact.items()}
    loose_t = {k: {n: frozenset(v) for n, v in d.items()} for k, d in loose.items()}

    category_t = category_table(scene)
    colors: dict[tuple[str, ...], set[int]] = {}
    for o in scene.objects:
        ct = lx.name_tokens(o.color)
        if ct:
            colors.setdefault(ct, set()).add(o.id)
    for c in lx.KNOWN_COLORS:
        colors.setdefault((c,), set())
    if ("gray",) in colors and ("grey",) in colors:  # one colour, two spellings
        both = colors[("gray",)] | colors[("grey",)]
        colors[("gray",)], colors[("grey",)] = set(both), set(both)
    colors_t = {k: frozenset(v) for k, v in colors.items()}
    max_noun = max((len(k) for k in [*exact_t, *loose_t, *category_t]), default=1)
    max_color = max(len(k) for k in colors_t)
    return exact_t, loose_t, category_t, colors_t, max_noun, max_color


class SceneVocabulary:
    """The nouns and colours of one scene, for longest-match lookup over tokens."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        key = (tuple((o.id, o.name, o.color) for o in scene.objects), _taxonomy_version())
        tables = _TABLES.get(key)
        if tables is None:
            tables = _build_tables(scene)
            if len(_TABLES) >= _TABLES_MAX:
                _TABLES.pop(next(iter(_TABLES)))
            _TABLES[key] = tables
        self._exact, self._loose, self._category, self._colors, self._max_noun, self._max_color = tables
        self.key = key

    def is_noun_word(self, token: str) -> bool:
        return any(token in k for k in self._exact) or any(token in k for k in self._loose)

    def match_noun(self, tokens: list[str], i: int) -> tuple[int, frozenset[int], str] | None:
        """Longest scene noun at ``i``: ``(end, ids, number)``, number ``"sg"``/``"pl"``/``"both"``.

        An object's own name wins over synonyms and head words of the same length: "cups"
        means the cups only when the scene has cups, and the mugs when it has only mugs.
        Category words ("utensils", "the fruit") come last (:mod:`lgmcts.language.taxonomy`).
        """
        for n in range(min(self._max_noun, len(tokens) - i), 0, -1):
            form = tuple(tokens[i:i + n])
            for table in (self._exact, self._loose, self._category):
                hit = table.get(form)
                if hit:
                    ids = frozenset().union(*hit.values())
                    number = "both" if len(hit) > 1 else next(iter(hit))
                    return i + n, ids, number
        return None

    def content_words(self) -> frozenset[str]:
        """Every word of a noun or colour the vocabulary knows (for typo correction)."""
        out: set[str] = set()
        for table in (self._exact, self._loose, self._category, self._colors):
            for form in table:
                out.update(form)
        return frozenset(out)

    def match_color(self, tokens: list[str], i: int) -> tuple[int, str, frozenset[int]] | None:
        """Longest colour at ``i``: ``(end, colour, ids of objects with it)`` (ids may be empty)."""
        for n in range(min(self._max_color, len(tokens) - i), 0, -1):
            form = tuple(tokens[i:i + n])
            if form in self._colors:
                return i + n, " ".join(form), self._colors[form]
        return None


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
    if t in ("every", "each"):
        return i + 1, "all", None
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


def _color_list(tokens: list[str], i: int, v: SceneVocabulary) -> tuple[int, list[tuple[str, frozenset[int]]]]:
    out: list[tuple[str, frozenset[int]]] = []
    j = i
    while True:
        m = v.match_color(tokens, j)
        if m is None:
            break
        j, name, ids = m
        out.append((name, ids))
        k = j
        while k < len(tokens) and tokens[k] in _CONJ:
            k += 1
        if k > j and k < len(tokens) and tokens[k] == "the" and v.match_color(tokens, k + 1) is not None:
            k += 1  # "the red and the blue blocks"
        if k > j and v.match_color(tokens, k) is not None:
            j = k
            continue
        break
    return j, out


def _head(tokens: list[str], i: int, v: SceneVocabulary) -> tuple[int, frozenset[int], str, bool] | None:
    """Head noun at ``i``: ``(end, ids, number, generic)``."""
    all_ids = frozenset(v.scene.ids)
    m = v.match_noun(tokens, i)
    if m is not None:
        return m[0], m[1], m[2], False
    t = tokens[i] if i < len(tokens) else ""
    if t in lx.GENERIC_NOUNS_SG:
        return i + 1, all_ids, "sg", True
    if t in lx.GENERIC_NOUNS_PL:
        return i + 1, all_ids, "pl", True
    return None


def _same_color(tokens: list[str], i: int, v: SceneVocabulary,
                candidates: frozenset[int]) -> tuple[int, frozenset[int], str] | None:
    rest = " ".join(tokens[i:]) + " "
    m = _SAME_COLOR_RE.match(rest)
    if not m or not m.group(0).strip():
        return None
    j = i + len(m.group(0).split())
    ref = match_reference(tokens, j, v, allow_postmodifiers=False)
    if ref is None:
        raise ParseError(f"'{' '.join(tokens[i:j])}' must be followed by the object to compare with.",
                         remedy="Say e.g. 'objects whose color is the same as the heart'.")
    ref_ids = _definite(ref, v.scene)
    colors = {v.scene.obj(k).color.strip().lower() for k in ref_ids}
    same = frozenset(o.id for o in v.scene.objects if o.color.strip().lower() in colors) - frozenset(ref_ids)
    note = (f"'{ref.words}' is {', '.join(v.scene.obj(k).describe() for k in ref_ids)}; same colour "
            f"({', '.join(sorted(colors))}) excluding it: {sorted(candidates & same)}")
    return ref.end, candidates & same, note


def _definite(ref: ObjectRef, scene: Scene) -> tuple[int, ...]:
    """Ids of a reference that must name specific objects (comparisons, exclusions)."""
    if not ref.candidates:
        raise ParseError(f"no object in the scene is '{ref.words}'.",
                         remedy=f"Name objects the scene has: {scene.describe()}.")
    if ref.mode == "the" and ref.count is not None and len(ref.candidates) != ref.count:
        raise ParseError(f"'{ref.words}' is ambiguous: it matches objects {list(ref.candidates)}.",
                         remedy="Add a colour or use the id, e.g. 'object 3'.")
    return ref.candidates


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
    if j < len(tokens) and tokens[j] in lx.EVERYTHING_WORDS:
        end, cands, number, generic, colors = j + 1, all_ids, "pl", True, []
        mode = mode or "all"
    else:
        j2, colors = _color_list(tokens, j, v)
        head = _head(tokens, j2, v)
        if head is None:
            return None
        end, cands, number, generic = head
        if colors:
            cands = cands & frozenset().union(*(ids for _, ids in colors))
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
    m = _THAT_ARE_RE.match(" ".join(tokens[end:]) + " ")
    if m:  # "the cups that are white", "the blocks that are not red"
        k = end + len(m.group(0).split())
        col = _color_list(tokens, k, v)
        noun = _head(tokens, k, v) if not col[1] else None
        if col[1] or (noun is not None and not noun[3]):
            ids = frozenset().union(*(ids for _, ids in col[1])) if col[1] else noun[1]
            cands = cands - ids if m.group("neg") else cands & ids
            end = col[0] if col[1] else noun[0]
            if end < len(tokens) and tokens[end] in ("ones", "one", "colored", "coloured"):
                end += 1
            if m.group("neg"):
                notes.append(f"'{' '.join(tokens[i:end])}': the negation removed {sorted(ids)}")
    if allow_postmodifiers:
        while True:
            sc = _same_color(tokens, end, v, cands)
            if sc is not None:
                end, cands, note = sc
                notes.append(note)
                continue
            mx = _EXCEPT_RE.match(" ".join(tokens[end:]) + " ")
            if mx:
                k = end + len(mx.group(0).split())
                ex = match_reference(tokens, k, v, allow_postmodifiers=False)
                if ex is None:
                    raise ParseError(f"cannot tell what '{' '.join(tokens[end:k + 3])}' excludes.",
                                     remedy="Say e.g. 'all blocks except the red one' or 'except object 3'.")
                removed = frozenset(ex.candidates) & cands
                while True:  # "except the blocks and the bowls": more exclusions of members
                    k2 = ex.end
                    while k2 < len(tokens) and tokens[k2] in _CONJ:
                        k2 += 1
                    more = match_reference(tokens, k2, v, allow_postmodifiers=False) if k2 > ex.end else None
                    if more is None or not frozenset(more.candidates) or not frozenset(more.candidates) <= cands:
                        break
                    removed |= frozenset(more.candidates)
                    ex = more
                if not removed:
                    raise ParseError(f"'{' '.join(tokens[end:ex.end])}' excludes nothing: no such object among "
                                     f"{sorted(cands)}.", remedy="Check the colour or name after 'except'.")
                notes.append(f"'{' '.join(tokens[end:ex.end])}' removed {sorted(removed)}")
                cands = cands - removed
                end = ex.end
                continue
            break
    words = " ".join(tokens[i:end])
    return ObjectRef(i, end, words, tuple(sorted(cands)), mode, count, tuple(notes))

