"""Words kept as data: aliases, plural-only nouns, kind words, fillers, relation paraphrases.

The built-in entries are in ``lgmcts/data/language_words.json`` (format ``lgmcts.words/1``);
users add their own with :func:`load_words` (a file of the same format; lists are merged,
aliases extend the built-in ones). Sections:

* ``aliases``: an object kind -> other words that name it ("secateurs" -> "pruners"); an
  alias names an object only through the kind it belongs to (one way: a "brush" is no
  "paintbrush" when the scene's object is called "brush").
* ``pluralia_tantum``: nouns plural in form that name one object ("secateurs", "scissors"):
  "the scissors" agrees with "it" and with "them".
* ``kind_modifiers``: words that say what kind of a thing an object is, never which one
  ("the gardening gloves", "the hand towel"); dropped right before a scene noun.
* ``look_words`` and ``selecting_words``: descriptions a scene does not record. Materials and looks
  ("the tin mugs", "the shiny fork") describe the objects the noun names and are dropped before it;
  sizes and states ("the big bowl", "the dirty plates") could single some out, so they are dropped
  only when the noun names one object, and refused otherwise (:mod:`lgmcts.language.descriptions`).
* ``measure_words``: "a ball of string", "the roll of tape": the noun after "of" is the object;
  ``count_nouns`` say how many ("pair": 2).
* ``fillers`` and ``verbs``: chatter ("um", "cheers") and verbs that only say "move" ("pop").
  These two are read when the lexicon is imported (built-in file only).
* ``colour_suffixes``: "orange-coloured", "greenish" after a colour word are the colour.
* ``position_participles``: "the banana sitting behind the plate": between an object and its
  relation (or pattern) they say the same as "put".
* ``result_openers``: "end result", "what i want", "i would like to see": at the start of a clause
  (with "should be" / "is" / ":" after them) they say that a description of the goal follows.
* ``sign_offs``: "no rush", "ok", "take your time": remarks that end a request (at its end, or before a
  sentence end) and ask for nothing; they are dropped with a note.
* ``relation_paraphrases``: fixed phrases read as a relation ("on the far side of" ->
  "behind"; the far side is the side away from the robot).
* ``restated_directions``: a relation -> phrases that say it again ("behind the cup, away from
  the robot"); after their relation they are dropped, after another relation they are refused.

>>> "pruners" in aliases("secateurs"), is_plural_only("scissors"), "um" in builtin_list("fillers")
(True, True, True)
"""

from __future__ import annotations

import json
from pathlib import Path

from lgmcts.errors import ParseError

BUILTIN_PATH = Path(__file__).resolve().parent.parent / "data" / "language_words.json"
FORMAT = "lgmcts.words/1"
_LIST_SECTIONS = ("pluralia_tantum", "kind_modifiers", "look_words", "selecting_words", "measure_words", "fillers",
                  "verbs", "colour_suffixes", "position_participles", "result_openers", "sign_offs")


def _empty() -> dict:
    return {"aliases": {}, "count_nouns": {}, **{s: [] for s in _LIST_SECTIONS}, "relation_paraphrases": [],
            "restated_directions": {}}


def _read(path: Path) -> dict:
    try:
        raw = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ParseError(f"cannot read word file {str(path)!r}: {exc}.",
                         remedy=f'Give a JSON object such as {{"format": "{FORMAT}", "aliases": '
                                '{"secateurs": ["pruners"]}}.') from None
    if not isinstance(raw, dict) or raw.get("format", FORMAT) != FORMAT:
        raise ParseError(f"word file {str(path)!r} is no {FORMAT} object.",
                         remedy=f'Write a JSON object with "format": "{FORMAT}" and the sections to add.')
    out = _empty()
    bad = [k for k in raw if k not in out and k not in ("format", "about")]
    if bad:
        raise ParseError(f"word file {str(path)!r} has unknown sections {bad}.",
                         remedy=f"Use only {sorted(out)}.")
    for kind, words in raw.get("aliases", {}).items():
        if not isinstance(words, list) or not all(isinstance(w, str) for w in words):
            raise ParseError(f"word file {str(path)!r}: the aliases of {kind!r} must be a list of words.",
                             remedy='Write e.g. "secateurs": ["pruners", "clippers"].')
        out["aliases"][kind.strip().lower()] = [w.strip().lower() for w in words]
    for word, n in raw.get("count_nouns", {}).items():
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise ParseError(f"word file {str(path)!r}: the count of {word!r} must be a whole number >= 1.",
                             remedy='Write e.g. "count_nouns": {"pair": 2}.')
        out["count_nouns"][word.strip().lower()] = n
    for s in _LIST_SECTIONS:
        items = raw.get(s, [])
        if not isinstance(items, list) or not all(isinstance(w, str) for w in items):
            raise ParseError(f"word file {str(path)!r}: section {s!r} must be a list of words.",
                             remedy=f'Write e.g. "{s}": ["word"].')
        out[s] = [w.strip().lower() for w in items]
    for phrase, rel in raw.get("relation_paraphrases", []):
        out["relation_paraphrases"].append((str(phrase).strip().lower(), str(rel).strip().lower()))
    for rel, phrases in raw.get("restated_directions", []):
        out["restated_directions"][str(rel)] = [str(p).strip().lower() for p in phrases]
    return out


_BUILTIN = _read(BUILTIN_PATH)
_USER: list[dict] = []
_VERSION = [0]
_cache: dict[str, object] = {}


def version() -> int:
    """Changes whenever a word file is loaded or forgotten (scene tables key on it)."""
    return _VERSION[0]


def load_words(path: str | Path) -> None:
    """Add the entries of a word file (format ``lgmcts.words/1``) to the built-in ones.

    Raises:
        ParseError: the file cannot be read or is malformed (the message names it).
    """
    _USER.append(_read(Path(path)))
    _cache.clear()
    _VERSION[0] += 1


def unload_user_words() -> None:
    """Forget every file added with :func:`load_words` (for tests)."""
    _USER.clear()
    _cache.clear()
    _VERSION[0] += 1


def _books() -> list[dict]:
    return [_BUILTIN, *_USER]


def builtin_list(section: str) -> tuple[str, ...]:
    """A list section of the built-in file only (read at import by the lexicon)."""
    return tuple(_BUILTIN[section])


def word_set(section: str) -> frozenset[str]:
    """Every word of a list section, built-in and user."""
    key = "set:" + section
    hit = _cache.get(key)
    if hit is None:
        hit = frozenset(w for b in _books() for w in b[section])
        _cache[key] = hit
    return hit  # type: ignore[return-value]


def aliases(kind: str) -> frozenset[str]:
    """Other words naming objects of ``kind`` (an object name or one of its head words)."""
    hit = _cache.get("aliases")
    if hit is None:
        table: dict[str, set[str]] = {}
        for b in _books():
            for k, words in b["aliases"].items():
                table.setdefault(k, set()).update(words)
        hit = {k: frozenset(v) for k, v in table.items()}
        _cache["aliases"] = hit
    return hit.get(kind, frozenset())  # type: ignore[union-attr]


def count_nouns() -> dict[str, int]:
    """Nouns that say how many ("pair" -> 2: "the pair of gloves" are two gloves)."""
    return {w: n for b in _books() for w, n in b["count_nouns"].items()}


def is_plural_only(word: str) -> bool:
    """True for a noun plural in form that names one object ("scissors")."""
    return word in word_set("pluralia_tantum")


def relation_paraphrases() -> tuple[tuple[str, str], ...]:
    """``(phrase, relation words)`` pairs, longest phrase first."""
    hit = _cache.get("paraphrases")
    if hit is None:
        pairs = {p: r for b in _books() for p, r in b["relation_paraphrases"]}
        hit = tuple(sorted(pairs.items(), key=lambda pr: -len(pr[0])))
        _cache["paraphrases"] = hit
    return hit  # type: ignore[return-value]


def restated_directions() -> dict[str, tuple[str, ...]]:
    """Relation -> phrases that restate it after the relation ("away from the robot" for behind)."""
    hit = _cache.get("restated")
    if hit is None:
        out: dict[str, list[str]] = {}
        for b in _books():
            for rel, phrases in b["restated_directions"].items():
                out.setdefault(rel, []).extend(phrases)
        hit = {k: tuple(sorted(set(v), key=lambda p: -len(p))) for k, v in out.items()}
        _cache["restated"] = hit
    return hit  # type: ignore[return-value]
