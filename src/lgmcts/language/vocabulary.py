"""A scene's words: names (with plurals, synonyms, head words), categories, colours, bare letters.

:class:`SceneVocabulary` indexes one scene for longest-match lookup over tokens: "letter l" is
also a "letter" (a head word), "cups" finds the mugs of a scene that has only mugs (a synonym),
"the utensils" the forks, spoons and knives (a category, :mod:`lgmcts.language.taxonomy`), and
in a scene with letters "A", "B" alone name the letters ("put B on A"; a bare letter that is also
a word, "a" or "i", only where an article or a pronoun cannot stand: see
:func:`lgmcts.language.grounding.match_reference`). :func:`read_colors` and :func:`read_head`
read the colour list and the head noun of a noun phrase.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("letter A", "red"), ("letter B", "blue"), ("mug", "red")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> v.match_noun(["cups"], 0), v.match_noun(["b"], 0)
((1, frozenset({2}), 'pl'), (1, frozenset({1}), 'sg'))
>>> read_colors("red and blue letters".split(), 0, v)
(3, [('red', frozenset({0, 2})), ('blue', frozenset({1}))])
"""

from __future__ import annotations

from lgmcts.language import lexicon as lx, taxonomy, wordbook
from lgmcts.language.taxonomy import category_table, unclear_table
from lgmcts.scene.model import Scene

_CONJ = (",", "and", "or")
# Names of a multi-word object that may stand for it alone must be at least this long.
_MIN_HEAD_WORD_LEN = 3
# Letters that are also words ("a" an article, "i" a pronoun): as bare names they need a context
# where the word cannot stand; "u" (you) never names a letter alone.
WORD_LETTERS = frozenset(("a", "i"))
_NEVER_BARE = frozenset(("u",))


# Words of category nouns shorter than this are no typo targets ("hart" is no "art" of "art supplies").
MIN_CATEGORY_TYPO_LEN = 4
_TABLES: dict[tuple, tuple] = {}
_TABLES_MAX = 64  # scenes (by names and colours) whose tables are kept


def _taxonomy_version() -> tuple[int, int]:
    return taxonomy.version(), wordbook.version()


def _build_tables(scene: Scene) -> tuple:
    """The lookup tables of a scene's names, synonyms, categories and colours (cached by names)."""
    exact: dict[tuple[str, ...], dict[str, set[int]]] = {}
    loose: dict[tuple[str, ...], dict[str, set[int]]] = {}

    def add(table, form: tuple[str, ...], number: str, oid: int) -> None:
        if form:
            table.setdefault(form, {}).setdefault(number, set()).add(oid)

    category_t = category_table(scene)
    for o in scene.objects:
        toks = lx.name_tokens(o.name)
        if not toks:
            continue
        add(exact, toks, "sg", o.id)
        add(exact, toks[:-1] + (lx.plural(toks[-1]),), "pl", o.id)
        if len(toks) == 2 and all(len(t) >= _MIN_HEAD_WORD_LEN for t in toks):  # "flowerpots": one word
            add(loose, ("".join(toks),), "sg", o.id)
            add(loose, (toks[0] + lx.plural(toks[1]),), "pl", o.id)
        heads = {" ".join(toks)}
        if len(toks) > 1:  # a first word that is a category of other objects here names them, not this one
            heads |= {t for t in (toks[0], toks[-1]) if len(t) >= _MIN_HEAD_WORD_LEN
                      and (t == toks[-1] or not _names_members(category_t, t, o.id))}
        for h in heads:
            for syn in lx.synonyms(h):
                form = tuple(syn.split())
                if form == toks:
                    continue
                add(loose, form, "sg", o.id)
                add(loose, form[:-1] + (lx.plural(form[-1]),), "pl", o.id)
    letters: dict[tuple[str, ...], dict[str, set[int]]] = {}
    for o in scene.objects:  # "letter A" (or an object named "A"): "A" alone names it
        toks = lx.name_tokens(o.name)
        # "letter T" and "L-block" (a letter and a noun): the letter alone names the object too
        single = [t for t in (toks[-1:] if toks[:1] and toks[0] in lx.synonyms("letter") else toks[:1])
                  if len(t) == 1 and t.isalpha()] if len(toks) <= 2 else []
        letter = single[0] if single else None
        if letter and letter not in _NEVER_BARE:
            add(letters, (letter,), "sg", o.id)
    exact_t = {k: {n: frozenset(v) for n, v in d.items()} for k, d in exact.items()}
    loose_t = {k: {n: frozenset(v) for n, v in d.items()} for k, d in loose.items()}
    letters_t = {}
    for form, d in letters.items():  # an exact name of that form (an object called "b") wins
        if form in exact_t:
            continue
        if form[0] in WORD_LETTERS:  # "a": read only by match_reference, where no article fits
            letters_t[form] = frozenset().union(*d.values())
        else:
            loose_t.setdefault(form, {n: frozenset(s) for n, s in d.items()})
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
    return exact_t, loose_t, category_t, colors_t, max_noun, max_color, letters_t, unclear_table(scene)


def _names_members(category_t: dict, word: str, oid: int) -> bool:
    """Whether the category word ``word`` (or its plural) names objects of the scene other than ``oid``: then
    "the flowers" are the rose and the tulip, not the flower pot (whose first word it is)."""
    return any(ids - {oid} for form in ((word,), (lx.plural(word),)) for ids in category_t.get(form, {}).values())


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
        (self._exact, self._loose, self._category, self._colors, self._max_noun, self._max_color,
         self._word_letters, self._unclear) = tables
        self.key = key

    def is_name(self, token: str) -> bool:
        """Whether ``token`` alone is the whole name of an object of the scene ("knife", never "plant" of
        "plant label")."""
        return (token,) in self._exact

    def is_noun_word(self, token: str) -> bool:
        return any(token in k for k in self._exact) or any(token in k for k in self._loose)

    def match_noun(self, tokens: list[str], i: int) -> tuple[int, frozenset[int], str] | None:
        """Longest scene noun at ``i``: ``(end, ids, number)``, number ``"sg"``/``"pl"``/``"both"``.

        An object's own name wins over synonyms and head words of the same length: "cups"
        means the cups only when the scene has cups, and the mugs when it has only mugs.
        Category words ("utensils", "the fruit") come last (:mod:`lgmcts.language.taxonomy`).
        """
        if i + 1 < len(tokens) and len(tokens[i]) >= _MIN_HEAD_WORD_LEN and len(tokens[i + 1]) >= 2:
            hit = self._exact.get((tokens[i] + tokens[i + 1],))  # "paint brushes": a "paintbrush"
            if hit and (tokens[i], tokens[i + 1]) not in self._exact:
                return i + 2, frozenset().union(*hit.values()), "both" if len(hit) > 1 else next(iter(hit))
        for n in range(min(self._max_noun, len(tokens) - i), 0, -1):
            form = tuple(tokens[i:i + n])
            for table in (self._exact, self._loose, self._category):
                hit = table.get(form)
                if hit:
                    ids = frozenset().union(*hit.values())
                    number = "both" if len(hit) > 1 else next(iter(hit))
                    return i + n, ids, number
        return None

    def unclear_members(self, form: tuple[str, ...]) -> frozenset[int]:
        """Ids of objects that may or may not belong to the category the noun ``form`` names ("clothes" and a
        hat); empty when ``form`` is no category word or a name of the scene (names win)."""
        if form in self._exact or form in self._loose:
            return frozenset()
        return self._unclear.get(form, frozenset())

    def word_letter(self, token: str) -> frozenset[int]:
        """Ids of the letters named by ``token`` when it is also an English word ("a"), else empty."""
        return self._word_letters.get((token,), frozenset())

    def content_words(self) -> frozenset[str]:
        """Every word of a noun or colour the vocabulary knows (for typo correction)."""
        out: set[str] = set()
        for table in (self._exact, self._loose, self._colors):
            for form in table:
                out.update(form)
        for form in self._category:  # "art supplies": no target "art"
            out.update(w for w in form if len(w) >= MIN_CATEGORY_TYPO_LEN)
        return frozenset(out)

    def match_color(self, tokens: list[str], i: int) -> tuple[int, str, frozenset[int]] | None:
        """Longest colour at ``i``: ``(end, colour, ids of objects with it)`` (ids may be empty)."""
        for n in range(min(self._max_color, len(tokens) - i), 0, -1):
            form = tuple(tokens[i:i + n])
            if form in self._colors:
                return i + n, " ".join(form), self._colors[form]
        return None



def read_colors(tokens: list[str], i: int, v: SceneVocabulary) -> tuple[int, list[tuple[str, frozenset[int]]]]:
    """Colours joined by "and"/","/"or" from ``i`` ("red and the blue"): ``(end, [(colour, ids)])``."""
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


def read_head(tokens: list[str], i: int, v: SceneVocabulary) -> tuple[int, frozenset[int], str, bool] | None:
    """Head noun at ``i``: ``(end, ids, number, generic)``; generic: "objects", "things", ... (every object)."""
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

