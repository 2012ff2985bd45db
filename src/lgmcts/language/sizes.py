"""Size words between objects of one description: "the big brown parcel", "the smaller pot".

A size word before the colours and the noun of a singular definite reference picks, among the objects
the rest of the description fits, the one whose volume (footprint area x height, from the scene's
shapes) is clearly the largest ("big", "large", "bigger", "largest", ...) or the smallest ("small",
"little", "smaller", "tiny", ...): at least :data:`CLEAR_RATIO` times the volume of the runner-up.
When the sizes do not clearly differ, or the reference is plural, it is a :class:`ParseError` naming the
objects and their volumes: the parser never guesses which one is meant. One object fitting the rest
keeps it (the size word then only describes it).

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = (SceneObject(0, "parcel", "brown", Box((0.24, 0.18, 0.14)), Pose2D(0.4, 0.0, 0.0)),
...         SceneObject(1, "parcel", "brown", Box((0.14, 0.12, 0.09)), Pose2D(0.7, 0.0, 0.0)))
>>> pick_by_size("small", frozenset({0, 1}), Scene(Workspace(), objs))[0]
frozenset({1})
"""

from __future__ import annotations

from lgmcts.errors import ParseError
from lgmcts.scene.model import Scene

BIG_WORDS = frozenset(("big", "bigger", "biggest", "large", "larger", "largest", "huge", "tall", "taller",
                       "tallest"))
SMALL_WORDS = frozenset(("small", "smaller", "smallest", "little", "tiny", "tinier", "tiniest", "short",
                         "shorter", "shortest", "mini"))
SIZE_WORDS = BIG_WORDS | SMALL_WORDS
CLEAR_RATIO = 1.5  # the chosen object's volume over the runner-up's (or the runner-up's over its)
_TALL = frozenset(("tall", "taller", "tallest", "short", "shorter", "shortest"))


def _measure(word: str, scene: Scene, oid: int) -> float:
    o = scene.obj(oid)
    return o.height if word in _TALL else o.footprint.area * o.height


def pick_by_size(word: str, cands: frozenset[int], scene: Scene) -> tuple[frozenset[int], str]:
    """``(the one object, a note)`` that ``word`` picks among ``cands`` (see the module docstring).

    Raises:
        ParseError: the sizes do not clearly differ (or nothing fits the description).
    """
    if len(cands) <= 1:
        return cands, ""
    big = word in BIG_WORDS
    ranked = sorted(cands, key=lambda i: (_measure(word, scene, i), i), reverse=big)
    first, second = _measure(word, scene, ranked[0]), _measure(word, scene, ranked[1])
    lo, hi = min(first, second), max(first, second)
    what = "height" if word in _TALL else "volume"
    if lo <= 0 or hi / lo < CLEAR_RATIO:
        listed = ", ".join(f"{scene.obj(i).describe()} {_measure(word, scene, i) * (1e2 if word in _TALL else 1e6):.0f}"
                           f" {'cm' if word in _TALL else 'cm3'}" for i in sorted(cands))
        raise ParseError(f"'{word}' could single out any of {listed}: their {what}s do not clearly differ "
                         f"(the parser needs {CLEAR_RATIO:g} times), and it will not guess.",
                         remedy="Name the object by colour, position or id ('object 3').")
    return frozenset({ranked[0]}), (f"'{word}': {scene.obj(ranked[0]).describe()} has the "
                                    f"{'largest' if big else 'smallest'} {what} of {sorted(cands)}")
