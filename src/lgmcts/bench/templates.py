"""Instruction templates of the ``elgr-v1`` suite, as data, and their renderer.

An instruction is rendered from a list of :class:`Clause` values (one per pattern goal),
each naming its objects through an :class:`ObjectRef` (a referring expression). The
generator (:mod:`lgmcts.bench.elgr`) picks names and colours so that every reference denotes
exactly the goal's objects in the generated scene; this module only turns the structure into
words. All randomness comes through the ``rng`` argument.

The phrasings (the offline parser handles exactly these):

Shape clauses (line, circle, rectangle)::

    {verb} {objects} {in|into} {a|another} {pattern word}
    verbs: put, move, arrange, place, set, formulate        ("while" joins: putting, moving, ...)
    pattern words: line -> line, row, straight line; circle -> circle, ring;
                   rectangle -> rectangle, square
    ("ring"/"square" are not used as pattern words in scenes that have objects of that name;
     "another" only for the second of two goals of the same pattern)

Spatial clauses::

    {verb} {object} {relation phrase} {anchor}
    verbs: put, move, place, set
    the 12 relation phrases (4 single, 4 diagonals in both word orders):
      left                 to the left of          right             to the right of
      front                in front of             behind            behind
      (left, front)        left and in front of    (front, left)     in front of and to the left of
      (left, behind)       left and behind         (behind, left)    behind and to the left of
      (right, front)       right and in front of   (front, right)    in front of and to the right of
      (right, behind)      right and behind        (behind, right)   behind and to the right of

Object references (``ObjectRef.kind``)::

    color_all   all {color} objects | the {color} objects          every object of that colour
    all_name    all {plural} | the {plural}                        every object of that name
    same_color  objects whose color is the same as the {name} |
                everything that has the same color as the {name} |
                all objects with the same color as the {name}
                                                                   every *other* object sharing the
                                                                   colour of the (unique) {name};
                                                                   the reference itself is excluded
    except      all {plural} except the {color} one                every {name} but the {color} one
    unique      the {color} {name}                                 the one object of that colour+name
    any_name    one {name}                                         anchors only: any object of that
                                                                   name (the planner may pick)

Compound instructions join two clauses with one of::

    "{A}; and {B}"   "{A} while {B-gerund}"   "{A}, then {B}"   "{A}. Also {B}"   "{A}, and {B}"

optionally preceded by "Please " (then the first verb is lower case); every instruction
starts with a capital letter and ends with a full stop.

>>> import numpy as np
>>> c = Clause("line", ObjectRef("color_all", color="red"))
>>> render_instruction([c], np.random.default_rng(0)).endswith(".")
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lgmcts.errors import BenchmarkError

TEMPLATES_VERSION = "elgr-v1"

SHAPE_VERBS = ("put", "move", "arrange", "place", "set", "formulate")
SPATIAL_VERBS = ("put", "move", "place", "set")
GERUNDS = {"put": "putting", "move": "moving", "arrange": "arranging", "place": "placing",
           "set": "setting", "formulate": "formulating"}
SHAPE_PREPOSITIONS = ("in", "into")
PATTERN_WORDS = {
    "line": ("line", "row", "straight line"),
    "circle": ("circle", "ring"),
    "rectangle": ("rectangle", "square"),
}

# The 12 spatial relations: relation tuple (in word order) -> phrase before the anchor.
RELATION_PHRASES = {
    ("left",): "to the left of",
    ("right",): "to the right of",
    ("front",): "in front of",
    ("behind",): "behind",
    ("left", "front"): "left and in front of",
    ("left", "behind"): "left and behind",
    ("right", "front"): "right and in front of",
    ("right", "behind"): "right and behind",
    ("front", "left"): "in front of and to the left of",
    ("front", "right"): "in front of and to the right of",
    ("behind", "left"): "behind and to the left of",
    ("behind", "right"): "behind and to the right of",
}
RELATIONS_12 = tuple(RELATION_PHRASES)

REF_TEMPLATES = {
    "color_all": ("all {color} objects", "the {color} objects"),
    "all_name": ("all {plural}", "the {plural}"),
    "same_color": ("objects whose color is the same as the {name}",
                   "everything that has the same color as the {name}",
                   "all objects with the same color as the {name}"),
    "except": ("all {plural} except the {color} one",),
    "unique": ("the {color} {name}",),
    "any_name": ("one {name}",),
}
GROUP_REF_KINDS = ("color_all", "all_name", "same_color", "except")
ANCHOR_REF_KINDS = ("unique", "any_name")

JOINS = ("{a}; and {b}", "{a} while {b}", "{a}, then {b}", "{a}. Also {b}", "{a}, and {b}")
GERUND_JOINS = frozenset({"{a} while {b}"})
PLEASE_RATE = 0.2  # fraction of instructions that start with "Please "


@dataclass(frozen=True)
class ObjectRef:
    """A referring expression.

    Attributes:
        kind: one of the keys of ``REF_TEMPLATES``.
        name: object name (all_name, except, unique, any_name) or the reference object's
            name (same_color).
        plural: plural of ``name`` (all_name, except).
        color: colour (color_all, except: the excluded one's colour, unique).
    """

    kind: str
    name: str = ""
    plural: str = ""
    color: str = ""

    def __post_init__(self) -> None:
        if self.kind not in REF_TEMPLATES:
            raise BenchmarkError(f"unknown reference kind {self.kind!r}.", remedy=f"Use one of {sorted(REF_TEMPLATES)}.")


@dataclass(frozen=True)
class Clause:
    """One pattern goal in words.

    Attributes:
        pattern: line, circle, rectangle or spatial.
        objects: who is placed (for spatial a ``unique`` reference to one object).
        relation: spatial only, a key of ``RELATION_PHRASES`` (word order matters for words only).
        anchor: spatial only, a ``unique`` or ``any_name`` reference.
    """

    pattern: str
    objects: ObjectRef
    relation: tuple[str, ...] = ()
    anchor: ObjectRef | None = None


def _pick(options, rng: np.random.Generator):
    return options[int(rng.integers(len(options)))]


def render_ref(ref: ObjectRef, rng: np.random.Generator) -> str:
    """The words of one reference, e.g. ``"all red objects"``."""
    template = _pick(REF_TEMPLATES[ref.kind], rng)
    return template.format(color=ref.color, name=ref.name, plural=ref.plural)


def render_clause(clause: Clause, rng: np.random.Generator, *, gerund: bool = False, another: bool = False,
                  scene_names: frozenset[str] = frozenset()) -> str:
    """The words of one clause, lower case, without final punctuation.

    Args:
        gerund: use the -ing form of the verb (after "while").
        another: say "another" instead of "a" (second goal of the same pattern).
        scene_names: object names in the scene; pattern words equal to one are not used.
    """
    if clause.pattern == "spatial":
        if clause.anchor is None or clause.relation not in RELATION_PHRASES:
            raise BenchmarkError(f"a spatial clause needs an anchor and one of the 12 relations, got {clause}.",
                             remedy="Give the clause an anchor reference and a relation such as ('left',).")
        verb = _pick(SPATIAL_VERBS, rng)
        verb = GERUNDS[verb] if gerund else verb
        return (f"{verb} {render_ref(clause.objects, rng)} {RELATION_PHRASES[clause.relation]} "
                f"{render_ref(clause.anchor, rng)}")
    if clause.pattern not in PATTERN_WORDS:
        raise BenchmarkError(f"no templates for pattern {clause.pattern!r}.",
                             remedy="Use line, circle, rectangle or spatial.")
    words = tuple(w for w in PATTERN_WORDS[clause.pattern] if w not in scene_names) or PATTERN_WORDS[clause.pattern][:1]
    verb = _pick(SHAPE_VERBS, rng)
    verb = GERUNDS[verb] if gerund else verb
    article = "another" if another else "a"
    return f"{verb} {render_ref(clause.objects, rng)} {_pick(SHAPE_PREPOSITIONS, rng)} {article} {_pick(words, rng)}"


def _capitalise(text: str) -> str:
    return text[:1].upper() + text[1:]


def render_instruction(clauses: list[Clause] | tuple[Clause, ...], rng: np.random.Generator, *,
                       scene_names: frozenset[str] = frozenset()) -> str:
    """Render one instruction from one or two clauses.

    The draws from ``rng`` are a fixed function of the clauses, so the same clauses and the
    same generator state give the same words.

    >>> rng = np.random.default_rng(3)
    >>> a = Clause("circle", ObjectRef("all_name", name="star", plural="stars"))
    >>> b = Clause("spatial", ObjectRef("unique", name="heart", color="red"), ("left",),
    ...            ObjectRef("any_name", name="star"))
    >>> text = render_instruction([a, b], rng)
    >>> "stars" in text and "to the left of one star" in text
    True
    """
    if not 1 <= len(clauses) <= 2:
        raise BenchmarkError(f"render_instruction takes one or two clauses, got {len(clauses)}.",
                             remedy="Split longer instructions into separate tasks.")
    please = bool(rng.random() < PLEASE_RATE)
    first = render_clause(clauses[0], rng, scene_names=scene_names)
    if len(clauses) == 1:
        text = first
    else:
        join = _pick(JOINS, rng)
        same = clauses[0].pattern == clauses[1].pattern and clauses[0].pattern != "spatial"
        another = same and bool(rng.random() < 0.5)
        second = render_clause(clauses[1], rng, gerund=join in GERUND_JOINS, another=another,
                               scene_names=scene_names)
        text = join.format(a=first, b=second)
    text = ("please " + text) if please else text
    return _capitalise(text) + "."


def denotation(ref: ObjectRef, scene, *, exclude: tuple[int, ...] = ()) -> tuple[int, ...]:
    """The ids ``ref`` denotes in ``scene`` (scene order), the meaning the templates give it.

    ``same_color`` excludes its reference object; ``unique`` and the reference of
    ``same_color`` / the excluded object of ``except`` must each be exactly one object, else
    the reference is ill-formed and the empty tuple is returned. ``exclude`` removes ids
    (for ``any_name``: the object being placed).
    """
    objs = scene.objects
    if ref.kind == "color_all":
        out = [o.id for o in objs if o.color == ref.color]
    elif ref.kind == "all_name":
        out = [o.id for o in objs if o.name == ref.name]
    elif ref.kind == "same_color":
        refs = [o for o in objs if o.name == ref.name]
        if len(refs) != 1:
            return ()
        out = [o.id for o in objs if o.color == refs[0].color and o.id != refs[0].id]
    elif ref.kind == "except":
        excluded = [o for o in objs if o.name == ref.name and o.color == ref.color]
        if len(excluded) != 1:
            return ()
        out = [o.id for o in objs if o.name == ref.name and o.color != ref.color]
    elif ref.kind == "unique":
        out = [o.id for o in objs if o.name == ref.name and o.color == ref.color]
        if len(out) != 1:
            return ()
    else:  # any_name
        out = [o.id for o in objs if o.name == ref.name]
    return tuple(i for i in out if i not in exclude)
