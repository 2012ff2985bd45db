"""Instruction wording of the ``elgr-v2`` suite: many phrasings, written as people type.

elgr-v1's templates (:mod:`lgmcts.bench.templates`) are the phrasings the offline parser was
written to read. elgr-v2 says the same goals in many more ways, so that its goal-match figure
means something: several sentence forms per pattern (imperative, polite questions, wishes,
descriptions of the result), pattern words that no exact key of the prior database covers (the
Sentence-BERT step decides those), several phrasings of every relation, referring expressions
of every kind with quantifiers and ids, the "same colour as" family in many wordings, joins of
two goals in many ways, "keep" clauses ("don't move the X"), and a few typos in object names.

The structure comes from :class:`lgmcts.bench.templates.Clause` values; this module only
chooses words. Every draw comes from the ``rng`` argument, so the same clauses and the same
generator state give the same words.

>>> import numpy as np
>>> from lgmcts.bench.templates import Clause, ObjectRef
>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> s = Scene(Workspace(), (SceneObject(0, "star", "red", Box((0.04, 0.04, 0.01)), Pose2D(0.4, 0.1)),
...                         SceneObject(1, "star", "red", Box((0.04, 0.04, 0.01)), Pose2D(0.5, 0.1)),
...                         SceneObject(2, "star", "red", Box((0.04, 0.04, 0.01)), Pose2D(0.6, 0.1))))
>>> words = render_instruction_v2([Clause("line", ObjectRef("all_name", name="star", plural="stars"))],
...                               np.random.default_rng(0), scene=s)
>>> words.text[-1] in ".?"
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgmcts.bench.objects import KITTING
from lgmcts.bench.templates import Clause, ObjectRef, denotation
from lgmcts.errors import BenchmarkError

TEMPLATES_VERSION = "elgr-v2"

# ---- shape clauses (line, circle, rectangle) ----------------------------------------------------
# {verb} takes the objects directly; a form with {verb} also has a gerund (for "while ...").
SHAPE_VERBS = ("put", "move", "arrange", "place", "set", "lay out", "organize", "position", "get")
GERUNDS = {"put": "putting", "move": "moving", "arrange": "arranging", "place": "placing", "set": "setting",
           "lay out": "laying out", "organize": "organizing", "position": "positioning", "get": "getting",
           "form": "forming", "make": "making", "line up": "lining up"}
SHAPE_FORMS = (
    "{verb} {objs} {prep} {a} {word}",
    "{verb} {objs} {prep} {a} {word}",
    "{verb} {objs} so that they form {a} {word}",
    "form {a} {word} with {objs}",
    "make {a} {word} out of {objs}",
    "{objs} should form {a} {word}",
    "I want {objs} in {a} {word}",
    "I'd like {objs} arranged in {a} {word}",
)
LINE_ONLY_FORMS = ("line up {objs}",)
PREPOSITIONS = ("in", "into")
# Pattern words. Several are phrasings that no exact key of the prior database covers
# ("orderly row", "evenly spaced circle", "rectangle outline"): the Sentence-BERT match decides those.
PATTERN_WORDS = {
    "line": ("line", "row", "straight line", "neat row", "orderly row", "evenly spaced row"),
    "circle": ("circle", "ring", "circular arrangement", "orderly ring", "evenly spaced circle", "circular loop"),
    "rectangle": ("rectangle", "square", "rectangular arrangement", "orderly rectangle", "rectangle outline",
                  "rectangular border"),
}

# ---- spatial clauses -----------------------------------------------------------------------------
SPATIAL_VERBS = ("put", "move", "place", "set", "position", "slide")
SPATIAL_FORMS = (
    "{verb} {obj} {rel} {anchor}",
    "{verb} {obj} {rel} {anchor}",
    "{verb} {obj} so that it is {rel} {anchor}",
    "{obj} should go {rel} {anchor}",
    "I want {obj} {rel} {anchor}",
)
RELATION_WORDS = {
    frozenset({"left"}): ("to the left of", "left of", "on the left side of", "on the left of"),
    frozenset({"right"}): ("to the right of", "right of", "on the right side of", "on the right of"),
    frozenset({"front"}): ("in front of", "just in front of", "directly in front of", "closer to the robot than"),
    frozenset({"behind"}): ("behind", "in back of", "at the back of", "just behind", "farther from the robot than"),
    frozenset({"left", "front"}): ("left and in front of", "in front of and to the left of", "to the front left of",
                                   "in front of and left of"),
    frozenset({"left", "behind"}): ("left and behind", "behind and to the left of", "to the back left of",
                                    "behind and left of"),
    frozenset({"right", "front"}): ("right and in front of", "in front of and to the right of",
                                    "to the front right of", "in front of and right of"),
    frozenset({"right", "behind"}): ("right and behind", "behind and to the right of", "to the back right of",
                                     "behind and right of"),
}

# ---- referring expressions ------------------------------------------------------------------------
# {n} is the number word of the group's size (quantifiers); {id} an object id.
REF_WORDS = {
    "color_all": ("all {color} objects", "the {color} objects", "every {color} object", "all the {color} pieces",
                  "the {color} pieces", "everything that is {color}", "all {n} {color} objects",
                  "the {n} {color} pieces"),
    "all_name": ("all {plural}", "the {plural}", "every {name}", "all the {plural}", "all {n} {plural}",
                 "the {n} {plural}"),
    "same_color": ("objects whose color is the same as the {name}", "everything that has the same colour as the {name}",
                   "all objects with the same color as the {name}", "the objects that match the {name}'s colour",
                   "everything coloured like the {name}", "the pieces that share the {name}'s color",
                   "all objects in the same colour as the {name}", "the other objects of the {name}'s color"),
    "except": ("all {plural} except the {color} one", "all {plural} but the {color} one",
               "every {name} other than the {color} one", "the {plural} apart from the {color} one",
               "all {plural} that are not {color}", "all {plural} except for the {color} one"),
    "unique": ("the {color} {name}", "the {color} {name}", "the {name} that is {color}", "object {id}"),
    "any_name": ("one {name}", "one of the {plural}", "any {name}", "any one of the {plural}"),
}
NUMBER_WORDS = {2: "two", 3: "three", 4: "four", 5: "five", 6: "six"}

# ---- joins, keep clauses, politeness, typos ---------------------------------------------------------
JOINS = ("{a}; and {b}", "{a}, then {b}", "{a}. Also {b}", "{a}, and {b}", "first {a}, then {b}",
         "{a}. After that, {b}", "{a}. Next, {b}", "{a}, and also {b}")
GERUND_JOIN = "{a} while {b}"
KEEP_FORMS = ("{ab}, but don't move {k}", "{ab}, but do not touch {k}", "{ab}. Leave {k} where it is",
              "{ab}. Keep {k} in place", "{ab} without moving {k}", "{ab}, and leave {k} alone")
POLITE = (("please {x}", "."), ("could you {x}", "?"), ("can you please {x}", "?"), ("kindly {x}", "."),
          ("{x}, please", "."))
POLITE_RATE = 0.35
TYPO_RATE = 0.06  # instructions with one transposed pair of letters in an object name
TYPO_MIN_LETTERS = 6


@dataclass(frozen=True)
class Wording:
    """An instruction and what was chosen to say it (recorded in the task's meta)."""

    text: str
    forms: tuple[str, ...]
    typo: tuple[str, str] | None = None


def _pick(options, rng: np.random.Generator):
    return options[int(rng.integers(len(options)))]


def plural_of(name: str) -> str | None:
    """The plural of a kitting name (None for names that have none, such as "letter E")."""
    return KITTING.get(name, name + "s")


def render_ref_v2(ref: ObjectRef, rng: np.random.Generator, scene) -> str:
    """The words of one reference; quantifiers and ids are taken from ``scene``."""
    ids = denotation(ref, scene)
    plural = ref.plural or plural_of(ref.name)
    options = tuple(o for o in REF_WORDS[ref.kind] if (len(ids) in NUMBER_WORDS or "{n}" not in o)
                    and (plural or "{plural}" not in o))
    template = _pick(options, rng)
    return template.format(color=ref.color, name=ref.name, plural=plural,
                           n=NUMBER_WORDS.get(len(ids), ""), id=ids[0] if ids else "")


def _shape_clause(clause: Clause, rng, scene, *, another: bool, scene_names) -> tuple[str, str | None]:
    words = tuple(w for w in PATTERN_WORDS[clause.pattern] if w not in scene_names)
    forms = SHAPE_FORMS + (LINE_ONLY_FORMS if clause.pattern == "line" else ())
    form = _pick(forms, rng)
    verb = _pick(SHAPE_VERBS, rng)
    objs = render_ref_v2(clause.objects, rng, scene)
    word = _pick(words, rng)
    article = "another" if another else ("an" if word[0] in "aeiou" else "a")
    fields = dict(objs=objs, prep=_pick(PREPOSITIONS, rng), a=article, word=word)
    text = form.format(verb=verb, **fields)
    if form.startswith("{verb}"):
        return text, form.format(verb=GERUNDS[verb], **fields)
    head = form.split(" ", 1)[0]
    if head in ("form", "make"):
        return text, GERUNDS[head] + text[len(head):]
    if form.startswith("line up"):
        return text, "lining up" + text[len("line up"):]
    return text, None


def _spatial_clause(clause: Clause, rng, scene) -> tuple[str, str | None]:
    form = _pick(SPATIAL_FORMS, rng)
    verb = _pick(SPATIAL_VERBS, rng)
    rel = _pick(RELATION_WORDS[frozenset(clause.relation)], rng)
    fields = dict(obj=render_ref_v2(clause.objects, rng, scene), rel=rel,
                  anchor=render_ref_v2(clause.anchor, rng, scene))
    text = form.format(verb=verb, **fields)
    gerund = form.format(verb=("sliding" if verb == "slide" else GERUNDS[verb]), **fields) \
        if form.startswith("{verb}") else None
    return text, gerund


def render_clause_v2(clause: Clause, rng: np.random.Generator, scene, *, another: bool = False,
                     scene_names: frozenset[str] = frozenset()) -> tuple[str, str | None]:
    """(words, words with a gerund or None) of one clause, lower case, without punctuation."""
    if clause.pattern == "spatial":
        return _spatial_clause(clause, rng, scene)
    if clause.pattern not in PATTERN_WORDS:
        raise BenchmarkError(f"no elgr-v2 wording for pattern {clause.pattern!r}.",
                             remedy=f"Use one of {sorted(PATTERN_WORDS)} or 'spatial', or add its words to PATTERN_WORDS.")
    return _shape_clause(clause, rng, scene, another=another, scene_names=scene_names)


def _typo(text: str, rng: np.random.Generator, scene_names) -> tuple[str, tuple[str, str] | None]:
    words = sorted({w for name in scene_names for w in name.split() if len(w) >= TYPO_MIN_LETTERS and w in text})
    if not words:
        return text, None
    word = _pick(words, rng)
    k = 1 + int(rng.integers(len(word) - 3))  # an interior pair: first and last letters stay
    wrong = word[:k] + word[k + 1] + word[k] + word[k + 2:]
    if wrong == word:
        return text, None
    at = text.index(word)
    return text[:at] + wrong + text[at + len(word):], (word, wrong)


def _sentence_case(text: str) -> str:
    parts = text.split(". ")
    return ". ".join(p[:1].upper() + p[1:] for p in parts)


def render_instruction_v2(clauses, rng: np.random.Generator, *, scene, keep: ObjectRef | None = None,
                          scene_names: frozenset[str] | None = None) -> Wording:
    """One instruction from one or two pattern clauses and an optional keep reference."""
    if not 1 <= len(clauses) <= 2:
        raise BenchmarkError(f"render_instruction_v2 takes one or two clauses, got {len(clauses)}.",
                             remedy="Pass the clauses of one elgr-v2 task (one or two pattern goals).")
    names = scene_names if scene_names is not None else frozenset(o.name for o in scene.objects)
    first, first_gerund = render_clause_v2(clauses[0], rng, scene, scene_names=names)
    imperative = first_gerund is not None  # descriptions ("X should form a line") take no "please"
    forms = [clauses[0].pattern]
    if len(clauses) == 1:
        text = first
    else:
        same = clauses[0].pattern == clauses[1].pattern and clauses[0].pattern != "spatial"
        another = same and bool(rng.random() < 0.5)
        second, gerund = render_clause_v2(clauses[1], rng, scene, another=another, scene_names=names)
        joins = JOINS + ((GERUND_JOIN,) if gerund else ())
        join = _pick(joins, rng)
        text = join.format(a=first, b=gerund if join == GERUND_JOIN else second)
        forms.append(join)
    if keep is not None:
        kept = render_ref_v2(keep, rng, scene)
        form = _pick(KEEP_FORMS, rng)
        text = form.format(ab=text, k=kept)
        forms.append(form)
    end = "."
    if rng.random() < POLITE_RATE and imperative:
        polite, end = _pick(POLITE if ". " not in text else tuple(p for p in POLITE if p[1] == "."), rng)
        text = polite.format(x=text)
        forms.append(polite)
    typo = None
    if rng.random() < TYPO_RATE:
        text, typo = _typo(text, rng, names)
    return Wording(_sentence_case(text[:1].upper() + text[1:]) + end, tuple(forms), typo)
