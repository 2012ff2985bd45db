"""Categories of objects as data: "the utensils", "the fruit", "the containers", ...

A :class:`Category` names a group of object kinds (``members``, matched against an object's
name, its head words and their synonyms) and the words that refer to the group
(``words``; plural forms are derived, ``mass`` words such as "cutlery" or "fruit" are
plural in meaning although singular in form). Kinds whose membership people disagree on are
``unclear`` ("the clothes" and a hat, "the flowers" and a potted cactus): a category word in a
scene that holds such an object is refused, naming it (:func:`unclear_table`). The built-in taxonomy is
:data:`BUILTIN_CATEGORIES`; users add their own with :func:`register_category` or from a
JSON file with :func:`load_categories`::

    [{"name": "tool", "words": ["tool", "tools"], "mass": [], "members": ["hammer", "wrench"],
      "unclear": ["flashlight"]}]

An object's own name always wins over a category word (a scene with an object called
"fruit" means that object by "the fruit").

>>> [c.name for c in categories_of("fork")]
['utensil']
>>> category_for_word("cutlery").name, is_mass_word("cutlery")
('utensil', True)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx


@dataclass(frozen=True)
class Category:
    """One category.

    Attributes:
        name: identifier (lower case).
        words: singular nouns naming the category ("utensil", "kitchen utensil"); plurals derived.
        mass: words naming the whole group in the singular ("cutlery", "fruit").
        members: object kinds in the category ("fork", "spoon"); an object belongs when its
            name, the first or last word of its name, or a synonym of these is a member.
        unclear: kinds some people count in the category and others do not ("hat" for clothing);
            an object of such a kind (and of no member kind) makes the category word a refusal.
        modifiers: first words that make any longer name a member ("toy": a "toy mouse" is a toy),
            unlike a first word in general ("flower pot" is no flower).
        not_modified: last words that keep a name with a modifier out ("box": a "toy box" holds toys).
    """

    name: str
    words: tuple[str, ...]
    members: tuple[str, ...]
    mass: tuple[str, ...] = ()
    unclear: tuple[str, ...] = ()
    modifiers: tuple[str, ...] = ()
    not_modified: tuple[str, ...] = ()


BUILTIN_PATH = Path(__file__).resolve().parent.parent / "data" / "language_categories.json"


def _entries(raw, where: str) -> list[Category]:
    """Categories of a parsed JSON document: a list of entries, or ``{"categories": [...]}``."""
    if isinstance(raw, dict) and isinstance(raw.get("categories"), list):
        raw = raw["categories"]
    if not isinstance(raw, list):
        raise ParseError(f"category file {where!r} must hold a JSON list.", remedy="Wrap the objects in [...].")
    out = []
    for item in raw:
        if not isinstance(item, dict):
            raise ParseError(f"category file {where!r}: {item!r} is not an object.",
                             remedy="Each entry needs name, words and members.")
        out.append(Category(str(item.get("name", "")), tuple(item.get("words", ())),
                            tuple(item.get("members", ())), tuple(item.get("mass", ())),
                            tuple(item.get("unclear", ())), tuple(item.get("modifiers", ())),
                            tuple(item.get("not_modified", ()))))
    return out


# The built-in taxonomy is data: lgmcts/data/language_categories.json (utensils, dishes, containers,
# fruit, tools, kitting pieces, shapes, toiletries, stationery, ...).
BUILTIN_CATEGORIES: tuple[Category, ...] = tuple(
    _entries(json.loads(BUILTIN_PATH.read_text(encoding="utf-8")), str(BUILTIN_PATH)))
_USER: list[Category] = []
_VERSION = [0]


def version() -> int:
    """Changes whenever a category is registered or forgotten (caches key on it)."""
    return _VERSION[0]


def register_category(category: Category) -> None:
    """Add a category (or extend one: members and words of the same ``name`` are merged).

    Raises:
        ParseError: the category has no name, no words or no members.
    """
    if not isinstance(category, Category) or not category.name or not (category.words or category.mass) \
            or not category.members:
        raise ParseError(f"cannot register category {category!r}: it needs a name, words and members.",
                         remedy='Use Category("tool", ("tool",), ("hammer", "wrench")).')
    norm = Category(category.name.strip().lower(), tuple(w.strip().lower() for w in category.words),
                    tuple(m.strip().lower() for m in category.members),
                    tuple(w.strip().lower() for w in category.mass),
                    tuple(u.strip().lower() for u in category.unclear),
                    tuple(m.strip().lower() for m in category.modifiers),
                    tuple(m.strip().lower() for m in category.not_modified))
    _USER.append(norm)
    _cache.clear()
    _VERSION[0] += 1


def unregister_user_categories() -> None:
    """Forget every category added with :func:`register_category` (for tests)."""
    _USER.clear()
    _cache.clear()
    _VERSION[0] += 1


def load_categories(path: str | Path) -> int:
    """Register the categories of a JSON file (a list of objects with name, words, members, mass,
    or an object whose ``categories`` is such a list, as the built-in file).

    Returns the number registered. Raises ParseError naming the file on malformed input.
    """
    p = Path(path)
    try:
        raw = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ParseError(f"cannot read category file {str(p)!r}: {exc}.",
                         remedy="Give a JSON list such as [{\"name\": \"tool\", \"words\": [\"tool\"], "
                                "\"members\": [\"hammer\"]}].") from None
    entries = _entries(raw, str(p))
    for c in entries:
        register_category(c)
    return len(entries)


_cache: dict[str, object] = {}


def all_categories() -> tuple[Category, ...]:
    """Built-in and user categories, user ones last (they extend built-ins of the same name)."""
    return BUILTIN_CATEGORIES + tuple(_USER)


def _index() -> tuple[dict[str, Category], set[str], dict[str, list[Category]]]:
    hit = _cache.get("index")
    if hit is None:
        words: dict[str, Category] = {}
        mass: set[str] = set()
        members: dict[str, list[Category]] = {}
        for c in all_categories():
            for w in (*c.words, *c.mass):
                words.setdefault(w, c)
            mass.update(c.mass)
            for m in c.members:
                members.setdefault(m, [])
                if all(x.name != c.name for x in members[m]):
                    members[m].append(c)
        hit = (words, mass, members)
        _cache["index"] = hit
    return hit  # type: ignore[return-value]


def category_for_word(word: str) -> Category | None:
    """The category a (singular or mass) word names, or None."""
    return _index()[0].get(word)


def category_words() -> tuple[str, ...]:
    """Every singular and mass word of every category."""
    return tuple(_index()[0])


def is_mass_word(word: str) -> bool:
    return word in _index()[1]


def categories_of(kind: str) -> tuple[Category, ...]:
    """Categories that list ``kind`` (an object name or head word) as a member."""
    return tuple(_index()[2].get(kind, ()))


def members_named(category: Category) -> frozenset[str]:
    """Every member kind of every registered category called ``category.name``."""
    return frozenset(m for c in all_categories() if c.name == category.name for m in c.members)


def modifiers_named(category: Category) -> frozenset[str]:
    """Every modifier word of every registered category called ``category.name``."""
    return frozenset(m for c in all_categories() if c.name == category.name for m in c.modifiers)


def is_member(name: str, category: Category) -> bool:
    """Whether an object called ``name`` belongs to ``category``: one of its kinds is a member, or its name
    is longer than one word and its first word is a modifier of the category ("toy mouse": a toy).

    >>> toy = category_for_word("toy")
    >>> is_member("toy mouse", toy), is_member("ball", toy), is_member("toy", toy), is_member("toy box", toy)
    (True, True, False, False)
    """
    return bool(object_kinds(name) & members_named(category)) or _modified(name, category)


def _modified(name: str, category: Category) -> bool:
    toks = lx.name_tokens(name)
    if len(toks) < 2:
        return False
    if lx.singular(toks[-1]) in {w for c in all_categories() if c.name == category.name for w in c.not_modified}:
        return False  # "toy box": a box for toys
    return any(toks[:len(m.split())] == tuple(m.split()) and len(toks) > len(m.split())
               for m in modifiers_named(category))


def unclear_named(category: Category) -> frozenset[str]:
    """Every unclear kind of every registered category called ``category.name`` (members excluded)."""
    return frozenset(u for c in all_categories() if c.name == category.name for u in c.unclear) \
        - members_named(category)


def object_kinds(name: str) -> set[str]:
    toks = lx.name_tokens(name)
    kinds = {" ".join(toks)}
    if len(toks) > 1:  # a compound is a kind of its last word ("soap dish": a dish, not soap), except
        kinds.add(toks[-1] if len(toks[-1]) > 1 else toks[0])  # after a letter ("letter A": a letter)
    out: set[str] = set()
    for k in kinds:
        out |= set(lx.synonyms(k))
    return out


def category_table(scene) -> dict[tuple[str, ...], dict[str, frozenset[int]]]:
    """Category words (token tuples) -> {"sg"/"pl": ids of ``scene``'s objects in that category}; ids may be empty."""
    kinds = {o.id: object_kinds(o.name) for o in scene.objects}
    table: dict[tuple[str, ...], dict[str, frozenset[int]]] = {}
    for word in category_words():
        cat = category_for_word(word)
        members = members_named(cat)
        modified = {o.id for o in scene.objects if _modified(o.name, cat)}
        ids = frozenset(i for i, ks in kinds.items() if ks & members or i in modified)
        form = tuple(word.split())
        if is_mass_word(word):
            table.setdefault(form, {})["pl"] = ids
            table.setdefault(form[:-1] + (lx.plural(form[-1]),), {})["pl"] = ids  # "fruits"
            continue
        table.setdefault(form, {})["sg"] = ids
        table.setdefault(form[:-1] + (lx.plural(form[-1]),), {})["pl"] = ids
    return table


def unclear_table(scene) -> dict[tuple[str, ...], frozenset[int]]:
    """Category words (token tuples, singular and plural) -> ids of ``scene``'s objects whose membership is
    unclear (of an ``unclear`` kind and of no member kind); only words with such objects are listed.

    >>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
    >>> objs = tuple(SceneObject(i, n, "red", Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
    ...              for i, n in enumerate(["shirt", "hat"]))
    >>> unclear_table(Scene(Workspace(), objs))[("clothes",)]
    frozenset({1})
    """
    kinds = {o.id: object_kinds(o.name) for o in scene.objects}
    out: dict[tuple[str, ...], frozenset[int]] = {}
    for word in category_words():
        cat = category_for_word(word)
        unclear = unclear_named(cat)
        if not unclear:
            continue
        members = members_named(cat)
        ids = frozenset(o.id for o in scene.objects if kinds[o.id] & unclear and not kinds[o.id] & members
                        and not _modified(o.name, cat))
        if ids:
            form = tuple(word.split())
            out[form] = ids
            out[form[:-1] + (lx.plural(form[-1]),)] = ids
    return out
