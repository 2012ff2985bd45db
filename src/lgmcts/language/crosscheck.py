"""Checking another backend's goals against the instruction's own words (the LLM backend).

An answer can be valid goals for the scene and still mean something else. :func:`crosscheck`
rejects, with a :class:`ParseError` whose message goes back to the model:

* a goal that uses an object the instruction does not mention (by name, colour, category,
  id, pronoun or "everything"); an instruction saying "anything else" may keep any object;
* a spatial relation whose opposite the instruction names and that the instruction does not
  name itself ("farther from the robot" answered with ``front``);
* a keep goal for an instruction without a negation, or an instruction with "do not move X"
  answered without a keep goal.

The instruction is read with the offline parser's vocabulary (typo correction and the
relation paraphrases of :mod:`lgmcts.language.discourse` included), not parsed.

>>> from lgmcts.goals import Goal, GoalSet
>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = tuple(SceneObject(i, n, "red", Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, n in enumerate(["cup", "bowl", "phone"]))
>>> s = Scene(Workspace(), objs)
>>> crosscheck("put the cup behind the bowl", GoalSet((Goal("spatial", (2,), ("behind",), 1),)), s)
Traceback (most recent call last):
...
lgmcts.errors.ParseError: goal #1 uses red phone (id 2), which the instruction does not mention. Use only objects the instruction names.
"""

from __future__ import annotations

from lgmcts.errors import ParseError
from lgmcts.goals import GoalSet
from lgmcts.language import lexicon as lx
from lgmcts.language.discourse import _paraphrases, _refs
from lgmcts.language.prepare import _typo_words
from lgmcts.language.priors_db import DIRECTION_CUES, OPPOSITE, prior_database
from lgmcts.language.typos import correct_tokens
from lgmcts.language.vocabulary import SceneVocabulary
from lgmcts.scene.model import Scene


def mentioned_objects(instruction: str, scene: Scene) -> tuple[frozenset[int], list[str], bool]:
    """``(ids the words can refer to, tokens as read, whether "anything else" is said)``."""
    vocab = SceneVocabulary(scene)
    tokens = lx.tokenize(instruction)
    targets, known = _typo_words(vocab, prior_database())
    tokens, _ = correct_tokens(tokens, targets, known)
    tokens = _paraphrases(tokens, [])
    ids: set[int] = set()
    for r in _refs(tokens, vocab):
        ids |= set(r.candidates)
    for k, t in enumerate(tokens):  # "object 3", "block 3"
        if t.isdigit() and scene.has(int(t)) and k > 0:
            ids.add(int(t))
    rest = any(tuple(tokens[k:k + len(p)]) == p for p in lx.ELSE_PHRASES for k in range(len(tokens)))
    return frozenset(ids), tokens, rest


def crosscheck(instruction: str, goals: GoalSet, scene: Scene) -> None:
    """Raise ParseError when ``goals`` disagree with the instruction's words (see the module docstring)."""
    ids, tokens, rest = mentioned_objects(instruction, scene)
    negated = any(t in lx.NEGATION_WORDS and any(u in lx.KEEP_NEGATED_VERBS for u in tokens[k + 1:k + 3])
                  for k, t in enumerate(tokens)) or any(t in lx.KEEP_STAY_VERBS for t in tokens) or any(
        tuple(tokens[k:k + len(tail)]) == tail for tail in lx.KEEP_TAILS if len(tail) > 1 or tail[0] == "alone"
        for k in range(len(tokens)))
    cues = {DIRECTION_CUES[t] for t in tokens if t in DIRECTION_CUES}
    for k, g in enumerate(goals.goals, start=1):
        used = list(g.objects) + ([g.anchor] if g.anchor is not None else []) + list(getattr(g, "anchors", ()) or ())
        if not (g.pattern == "keep" and rest):
            stray = [o for o in used if o not in ids]
            if stray:
                o = stray[0]
                raise ParseError(f"goal #{k} uses {scene.obj(o).describe()}, which the instruction does "
                                 "not mention.", remedy="Use only objects the instruction names.")
        flipped = [r for r in g.relation if OPPOSITE.get(r) in cues and r not in cues]
        if flipped:
            raise ParseError(f"goal #{k} says {flipped[0]} but the instruction says {OPPOSITE[flipped[0]]}.",
                             remedy=f"Use the relation the instruction names ({', '.join(sorted(cues))}).")
        if g.pattern == "keep" and not negated:
            raise ParseError(f"goal #{k} keeps objects {list(g.objects)} in place, but the instruction says nothing "
                             "about leaving objects alone.", remedy="Drop the keep goal.")
    if negated and not any(g.pattern == "keep" for g in goals.goals):
        raise ParseError("the instruction says to leave objects in place (a negation), but the answer has no keep "
                         "goal.", remedy='Add {"pattern": "keep", "objects": [...]} for the objects that must not '
                                         "move, or refuse.")
