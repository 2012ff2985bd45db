"""Reading an instruction as a whole before its clauses: rewrites that need the context.

:func:`rewrite` takes the tokens of the whole instruction and returns new tokens and one note
per rewrite, for the evidence. It first applies :func:`lgmcts.language.rephrase.rephrase`
(chatter, kind words, "on each other", "A on B on C"), then, in order:

0. **Pattern modifiers and phrasal verbs**: "an evenly spaced row" -> "an row", "another
   orderly ring" -> "another ring" (:data:`~lgmcts.language.lexicon.PATTERN_MODIFIERS` right before
   a pattern noun; the noun decides), "lay out the cups" -> "lay the cups".
1. **Fixed paraphrases** of relations that the embedding model confuses with their
   opposites: "farther from the robot than" -> "behind", "closer to the robot than" ->
   "in front of" (with "me", "you", "the camera", "away").
1b. **"the only X"**: "the" X when the description fits exactly one object, else a ParseError.
2. **"one" standing for a noun** after a colour or "other": "the white one" -> "the white
   cup" with the most recent noun of the instruction ("put the cups in a circle, but leave
   the white one where it is").
3. **"the other X"**: X minus the objects named before it; exactly one must remain
   ("put the black phone left of the other phone" -> "object 11"); else a
   :class:`ParseError` naming the candidates.
4. **Pronouns** ("it", "them", "its", "their") where an object belongs (after a verb or a
   relation, "to its left"): the most recent noun phrase before the pronoun's clause with
   the same number (several phrases joined by "and" are plural). No such phrase, or a
   closer one of the other number, is a ParseError listing what was considered; a pronoun
   pointing at a phrase that only says "a/one/any X" is refused too (no object is chosen yet). The
   reference object of a new step ("..., then put the cake behind it": after "then", a sentence end or a
   verb of its own) is refused when the clause before names two phrases of its number (the object
   moved or its anchor?); "... and the cake behind it" is the parallel anchor.
5. **Possessive directions**: "to the bowl's left" -> "to the left of the bowl".
6. **Colour comparisons with the object in front**: "that share the green cup's colour"
   -> "with the same colour as the green cup".
7. **Elliptical colour comparisons**: "put the star behind the block with (of, in, that has)
   the same colour" ("in a matching colour", "coloured the same", "that matches" at the end of
   its clause) and "behind the matching (same-coloured) block" compare with the other object of the
   clause: "the block with the same colour as the star". Exactly one other noun phrase in the
   clause (up to ``,``/``;``/"then"/...; "and" does not end it) must be there; two or more is a
   ParseError naming them, none leaves the phrase to be refused as before.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("heart", "red"), ("bowl", "blue")]))
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> toks, notes = rewrite("pick up the red heart and put it behind the bowl".split(), SceneVocabulary(Scene(Workspace(), objs)))
>>> " ".join(toks)
'pick up the red heart and put the red heart behind the bowl'
>>> notes
["'it' -> 'the red heart'"]
"""

from __future__ import annotations

import re

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.grounding import ObjectRef, match_reference
from lgmcts.language.anaphora import colour_possessives, other_noun, possessive_nouns, support_pronouns
from lgmcts.language.mentions import agrees_with_either, is_source, noun_units
from lgmcts.language.priors_db import prior_database
from lgmcts.language.rephrase import rephrase
from lgmcts.language.spans import find_pattern_keys, find_refs
from lgmcts.language.vocabulary import SceneVocabulary

_PARAPHRASES = (
    (r"\b(?:farther|further)(?: away)? from (?:the robot|me|you|us|the camera|the viewer)(?: than)?\b", "behind"),
    (r"\b(?:farther|further)(?: away)?(?: back)? than\b", "behind"),
    (r"\b(?:closer|nearer) to (?:the robot|me|you|us|the camera|the viewer)(?: than)?\b", "in front of"),
    (r"\b(?:closer|nearer) than\b", "in front of"),
)
_PARTITIVES = frozenset(("one", "any", "either", "some", "each", "two", "three"))
_BOUNDARY = frozenset((",", ";", ".", ":", "!", "?", "and", "then", "but", "while", "also"))
_OBJECT_AFTER = frozenset(("of", "behind", "before", "beyond", "under", "beneath", "underneath", "below", "on",
                           "onto", "atop", "upon", "over", "than", "from", "to", "with"))
_VERBISH = lx.VERBS | lx.MENTION_VERBS | frozenset(("stack", "pile", "line", "arrange", "leave", "keep", "touch",
                                                   "move", "up", "disturb", "circle", "group"))
_DIRECTIONS = {"left": "left", "right": "right", "front": "front", "back": "behind", "rear": "behind"}
_COLOR_VERB = frozenset(("share", "shares", "sharing", "match", "matches", "matching", "has", "have", "having",
                         "with", "in", "of"))


def rewrite(tokens: list[str], vocab: SceneVocabulary,
            antecedents: list[str] | None = None) -> tuple[list[str], list[str]]:
    """Rewritten tokens and notes (see the module docstring).

    ``antecedents``, when given, receives the words of every phrase a pronoun was resolved to.
    """
    tokens, notes = rephrase(tokens, vocab)
    used = antecedents if antecedents is not None else []
    present = set(tokens)
    if present & (lx.PATTERN_MODIFIERS | {"out"}):
        tokens = _modifiers(tokens, notes)
    if present & {"farther", "further", "closer", "nearer"}:
        tokens = _paraphrases(tokens, notes)
    if "only" in present:
        tokens = _the_only(tokens, vocab, notes)
    if present & {"one", "ones"}:
        tokens = _one_anaphora(tokens, vocab, notes)
    if present & {"colour", "color", "colours", "colors"}:
        tokens = _colour_of(tokens, vocab, notes)
    if "other" in present:
        tokens = _the_other(tokens, vocab, notes)
    if "its" in present or "their" in present:  # "the soap and its dish" (lgmcts.language.anaphora)
        tokens = possessive_nouns(tokens, vocab, notes)
    if present & {"its", "their", "same"} and present & {"colour", "color", "colours", "colors", "shade", "hue"}:
        tokens = colour_possessives(tokens, vocab, notes)  # "the pawns of its colour", "... the same colour as it"
    if present & {"it", "them"} and present & {"on", "upon", "atop"}:
        tokens = support_pronouns(tokens, vocab, notes)  # "the tray and the cupcake on it"
    if present & (lx.PRONOUNS_SG | lx.PRONOUNS_PL):
        tokens = _pronouns(tokens, vocab, notes, used)
    if present & {"left", "right"}:
        tokens = _possessive_directions(tokens, vocab, notes)
    if present & {"same", "matching", "match", "matches"}:
        tokens = _elliptic_same_colour(tokens, vocab, notes)
    return tokens, notes


_LAY_VERBS = frozenset(("lay", "lays", "laying", "set", "sets", "setting", "line", "lines", "lining", "spread",
                        "spreads", "spreading", "space", "spacing", "put", "puts", "putting", "place", "placing"))


def _the_only(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"the only red object", "the only blue thing that isn't a jar": "the" and the description when it fits
    exactly one object of the scene; a ParseError naming what it fits when that is none or several (the
    speaker believes it is one: the parser never picks). Plural and other uses of "only" are left alone."""
    for k in range(len(tokens) - 2):
        if tokens[k] != "the" or tokens[k + 1] != "only":
            continue
        rest = tokens[:k + 1] + tokens[k + 2:]
        try:
            ref = match_reference(rest, k, vocab)
        except ParseError:
            ref = None
        if ref is None or ref.mode != "the" or ref.count != 1:
            continue  # "the only two cups", no description: refused by the clause reader as before
        said = " ".join(["the", "only", *rest[k + 1:ref.end]])
        if len(ref.candidates) != 1:
            fits = ", ".join(vocab.scene.obj(i).describe() for i in ref.candidates) or "no object of the scene"
            raise ParseError(f"'{said}' should name one object, but it fits {fits}.",
                             remedy="Add a colour or name, or use an id ('object 3').")
        notes.append(f"'{said}' is {vocab.scene.obj(ref.candidates[0]).describe()}, the one object it fits")
        return _the_only(rest, vocab, notes)
    return tokens


def _modifiers(tokens: list[str], notes: list[str]) -> list[str]:
    """Drop modifiers right before a pattern noun; "lay out X" -> "lay X"."""
    out: list[str] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        if t in lx.PATTERN_MODIFIERS:
            e = k
            while e < len(tokens) and tokens[e] in lx.PATTERN_MODIFIERS:
                e += 1
            if e < len(tokens) and tokens[e] in lx.PATTERN_NOUNS:
                notes.append(f"'{' '.join(tokens[k:e + 1])}' read as '{tokens[e]}'")
                k = e
                continue
        if t == "out" and k + 1 < len(tokens) and tokens[k + 1] == "of" and out and out[-1] in lx.PATTERN_NOUNS:
            notes.append(f"'{out[-1]} out of' read as '{out[-1]} with'")  # "make a ring out of the cups"
            out.append("with")
            k += 2
            continue
        if t == "out" and out and out[-1] in _LAY_VERBS and (k + 1 >= len(tokens) or tokens[k + 1] != "of"):
            notes.append(f"'{out[-1]} out' read as '{out[-1]}'")
            k += 1
            continue
        out.append(t)
        k += 1
    return out


def _paraphrases(tokens: list[str], notes: list[str]) -> list[str]:
    text = " ".join(tokens)
    for pattern, repl in _PARAPHRASES:
        m = re.search(pattern, text)
        while m:
            notes.append(f"'{m.group(0)}' read as '{repl}'")
            text = text[:m.start()] + repl + text[m.end():]
            m = re.search(pattern, text)
    return text.split()


def _refs(tokens: list[str], vocab: SceneVocabulary) -> list[ObjectRef]:
    """Object references left to right (pattern words are not references)."""
    reserved = [False] * len(tokens)
    try:
        find_pattern_keys(tokens, vocab, prior_database(), reserved)
        for k, t in enumerate(tokens):
            if t in lx.DIRECTION_WORDS:
                reserved[k] = True
        return find_refs(tokens, vocab, reserved)
    except ParseError:
        return []


def _last_noun(tokens: list[str], end: int, vocab: SceneVocabulary) -> str | None:
    last = None
    k = 0
    while k < end:
        m = vocab.match_noun(tokens, k)
        if m is not None and m[0] <= end:
            last = tokens[m[0] - 1]
            k = m[0]
            continue
        k += 1
    return last


def _nouns_with_color(tokens: list[str], start: int, end: int, color: str, vocab: SceneVocabulary) -> list[str]:
    """Nouns named in ``tokens[start:end]`` (singular, in order of last mention) of which the scene
    has a ``color`` one."""
    found: list[str] = []
    k = start
    while k < end:
        m = vocab.match_noun(tokens, k)
        if m is not None and m[0] <= end:
            word = lx.singular(tokens[m[0] - 1])
            colored = vocab.match_color([color], 0)
            if colored is not None and m[1] & colored[2]:
                if word in found:
                    found.remove(word)
                found.append(word)
            k = m[0]
            continue
        k += 1
    kinds: dict[frozenset, str] = {}  # "cup" and "cups" (or "mug" for cups) are one noun
    for w in found:
        ids = (vocab.match_noun([w], 0) or (0, frozenset(), ""))[1]
        kinds.pop(ids, None)
        kinds[ids] = w
    return list(kinds.values())


_EXCLUDING = frozenset(("except", "excluding", "besides", "but", "than", "from", "without"))
_GROUP_GLUE = frozenset(("the", "and", ",", "all", "both", "every", "of"))


def _excluded_from(tokens: list[str], color_at: int, color: str, vocab: SceneVocabulary) -> list[str]:
    """The nouns with a ``color`` member of the phrases joined by "and" right before an exclusion word
    ending at ``color_at`` ("the mugs and the pots except the red"); empty when no exclusion word."""
    j = next((i for i in range(color_at - 1, max(-1, color_at - 3), -1) if tokens[i] in _EXCLUDING), None)
    if j is None:
        return []
    s = j
    while s > 0 and (tokens[s - 1] in _GROUP_GLUE or vocab.is_noun_word(tokens[s - 1])
                     or vocab.match_color([tokens[s - 1]], 0) is not None):
        s -= 1
    return _nouns_with_color(tokens, s, j, color, vocab)


def _one_anaphora(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    out = list(tokens)
    for k, t in enumerate(tokens):
        if t not in ("one", "ones") or k == 0:
            continue
        prev = tokens[k - 1]
        if not (vocab.match_color([prev], 0) is not None or prev == "other"):
            continue
        nxt = tokens[k + 1] if k + 1 < len(tokens) else ""
        if vocab.match_noun(tokens, k + 1) is not None or nxt in ("of", "than"):
            continue
        noun = _last_noun(tokens, k - 1, vocab)
        if prev == "other":  # "the towel and the other one": a noun that still has another member
            noun = other_noun(tokens, k - 1, vocab) or noun
        if noun is None:
            continue
        if prev != "other":  # "the red block left of the red bowl, and the blue one": block or bowl?
            fits = _nouns_with_color(tokens, 0, k - 1, prev, vocab)
            near = _nouns_with_color(tokens, _clause_start(tokens, k, _BOUNDARY - {"but"}), k - 1, prev, vocab)
            group = _excluded_from(tokens, k - 1, prev, vocab)
            if len(group) > 1:  # "the mugs and the pots except the red ones": the red pot, or the red mug and pot?
                near = group
                raise ParseError(f"'{' '.join(tokens[k - 3:k + 1])}' after {' and '.join(f'the {lx.plural(w)}' for w in near)}: "
                                 f"it could leave out the {prev} {near[-1]} only, or the {prev} objects of every "
                                 f"group; the parser will not pick one of the readings.",
                                 remedy=f"Say the noun after each group: 'the {lx.plural(near[0])} except the {prev} "
                                        f"{near[0]} and the {lx.plural(near[-1])} except the {prev} {near[-1]}'.")
            if near:  # "all stars except the brown one": a noun of its own clause comes first
                fits = near[-1:]
            if len(fits) > 1:  # "the red spools behind the tin and the blue one": a spool, the tin has no other colour
                fits = _contrasting(fits, prev, vocab, notes) or fits
            if len(fits) > 1:
                raise ParseError(f"'{prev} {t}' could be {' or '.join(f'the {prev} {w}' for w in fits)}; the parser "
                                 f"will not pick one of the readings.", remedy=f"Say the noun: 'the {prev} {fits[-1]}'.")
            if fits:
                noun = fits[0]
        form = lx.plural(lx.singular(noun)) if t == "ones" else lx.singular(noun)
        if vocab.match_noun([form], 0) is None:
            form = noun
        out[k] = form
        notes.append(f"'{prev} {t}' read as '{prev} {form}'")
    return " ".join(out).split()  # a colour and a noun ("the other gold coin") are two tokens


def _contrasting(nouns: list[str], color: str, vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """The nouns among ``nouns`` that also have members of another colour than ``color``: "the blue one"
    picks a blue member out of several of a kind, which a noun whose members are all blue (one tin)
    cannot be. The note names the readings dropped."""
    colored = vocab.match_color([color], 0)
    keep = [w for w in nouns if (m := vocab.match_noun([w], 0)) is not None and colored is not None
            and m[1] - colored[2]]
    if keep and len(keep) < len(nouns):
        dropped = [w for w in nouns if w not in keep]
        notes.append(f"'{color} one' is not the {' or the '.join(dropped)}: every {' and every '.join(dropped)} of the "
                     f"scene is {color}, so 'one' singles out none of them")
    return keep


def _the_other(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    k = 0
    while k < len(tokens) - 1:
        if tokens[k] != "other" or (k > 0 and tokens[k - 1] not in ("the", "that", "all")) or tokens[k + 1] == "than":
            k += 1
            continue
        ref = match_reference(tokens, k + 1, vocab, allow_postmodifiers=False) if _safe(tokens, k + 1, vocab) else None
        if ref is None:
            k += 1
            continue
        named = set()
        for r in _refs(tokens[:k - 1], vocab):
            if r.mode != "choose":
                named |= set(r.candidates)
        left = [i for i in ref.candidates if i not in named]
        words = " ".join(tokens[k - 1:ref.end])
        if ref.mode == "all" and left and not set(ref.candidates) & named:
            noun = ref.words.split()[-1]
            raise ParseError(f"'{words}': no {lx.singular(noun)} is named before it, so the parser cannot tell "
                             f"which are the other ones.", remedy=f"Say 'all {noun}' or name them.")
        if ref.mode == "all" and left:  # "the other blocks": every one not named before
            notes.append(f"'{words}' -> objects {left} (those not named before)")
            new = ["objects", *" , ".join(str(i) for i in left).split()]
            tokens = tokens[:k - 1] + new + tokens[ref.end:]
            k += 1
            continue
        if len(left) != 1:
            raise ParseError(f"'{words}' could be any of {left or list(ref.candidates)} (objects named before: "
                             f"{sorted(named)}).", remedy="Name the object by colour or id instead of 'the other'.")
        notes.append(f"'{words}' -> object {left[0]} ({vocab.scene.obj(left[0]).describe()}; the one not named before)")
        tokens = tokens[:k - 1] + ["object", str(left[0])] + tokens[ref.end:]
        k += 1
    return tokens


def _safe(tokens, i, vocab) -> bool:
    try:
        return match_reference(tokens, i, vocab, allow_postmodifiers=False) is not None
    except ParseError:
        return False


def _units(tokens: list[str], refs: list[ObjectRef]) -> list[tuple[int, int, bool, ObjectRef | None]]:
    """:func:`mentions.noun_units` with the one phrase of a unit (None for joined phrases)."""
    return [(a, b, plural, u[0] if len(u) == 1 else None) for a, b, plural, u in noun_units(tokens, refs)]


def _clause_start(tokens: list[str], p: int, boundary: frozenset[str] = _BOUNDARY) -> int:
    k = p - 1
    while k >= 0 and (tokens[k] not in boundary or _in_id_list(tokens, k)):
        k -= 1
    return k + 1


def _in_id_list(tokens: list[str], k: int) -> bool:
    """Whether the ``,`` / "and" at ``k`` joins two ids of one reference ("objects 0 , 2", written by
    "the other spools"): no clause ends there."""
    return 0 < k < len(tokens) - 1 and tokens[k - 1].isdigit() and tokens[k + 1].isdigit()


def _pronouns(tokens: list[str], vocab: SceneVocabulary, notes: list[str], used: list[str]) -> list[str]:
    p = 0
    while p < len(tokens):
        t = tokens[p]
        if t not in lx.PRONOUNS_SG and t not in lx.PRONOUNS_PL:
            p += 1
            continue
        possessive = t in ("its", "their")
        prev = tokens[p - 1] if p > 0 else ""
        nxt = tokens[p + 1] if p + 1 < len(tokens) else ""
        if possessive:
            if nxt not in _DIRECTIONS:
                p += 1
                continue
        elif not (prev in _OBJECT_AFTER or prev in _VERBISH):
            p += 1
            continue
        plural = t in lx.PRONOUNS_PL
        start = _clause_start(tokens, p)
        units = _units(tokens, _refs(tokens[:start], vocab))
        # "take the soap off the dish and put it ...": the dish is where the soap comes from, no antecedent;
        # "the secateurs" (one object, a plural-only noun) agrees with "it" and "them"
        units = [u for u in units if not is_source(tokens, u[0])]
        either = {u[0] for u in units if agrees_with_either(u[3], vocab.scene)}  # "the jeans": "it" or "them"
        strict = [u for u in units if u[0] not in either and u[2] == plural]  # phrases of the pronoun's own number
        units = [(a, b, plural if a in either else pl, r) for a, b, pl, r in units]
        if not units:
            inside = [r.words for r in _refs(tokens[start:p], vocab)]  # a clause run on without punctuation
            if inside:
                raise ParseError(f"'{t}' in '{' '.join(tokens[start:p + 2])}' points back into a clause run on without "
                                 f"punctuation (the readings considered: {inside}); the parser will not guess.",
                                 remedy=f"Name the object instead of '{t}', or end the clause before it with ','.")
            raise ParseError(f"'{t}' in '{' '.join(tokens[start:p + 2])}' has nothing to refer to: no object is "
                             "named before it.", remedy=f"Name the object instead of '{t}'.")
        closest = units[-1]
        # "put the heart behind the star, then move it left of the phone": the object moved (the heart)
        # or the last one named (the star)? The object of a verb is refused when the clause before
        # names two phrases of its number; so is the reference object of a new step that moves objects of
        # its own ("put the teapot in front of the bowl, then put the cake behind it": two blind testers
        # read it as either, see _new_step)
        if (not possessive and prev not in _OBJECT_AFTER) or _new_step(tokens, start, p, vocab):
            q = start
            while q > 0 and tokens[q - 1] in _BOUNDARY:
                q -= 1
            prev_start = _clause_start(tokens, q)
            rivals = [u for u in units if u[0] >= prev_start and u[2] == plural]
            if len(rivals) > 1:
                raise ParseError(f"'{t}' in '{' '.join(tokens[start:p + 2])}' could refer to any of "
                                 f"{[' '.join(tokens[u[0]:u[1]]) for u in rivals]}; the parser will not pick one.",
                                 remedy=f"Name the object instead of '{t}'.")
        agreeing = [u for u in units if u[2] == plural]
        if closest[2] != plural and len(agreeing) == 1 and (possessive or prev in _OBJECT_AFTER):
            # "put the tin behind the spools and the buttons in front of it": the one phrase of its number (the
            # tin); a second one ("the tin ... the pincushion ... the spools ... it") is refused below
            notes.append(f"'{t}' skips '{' '.join(tokens[closest[0]:closest[1]])}' "
                         f"({'several objects' if closest[2] else 'one object'}): the only phrase of its number is "
                         f"'{' '.join(tokens[agreeing[0][0]:agreeing[0][1]])}'")
            closest = agreeing[0]
        if closest[2] != plural:
            said = " ".join(tokens[closest[0]:closest[1]])
            raise ParseError(f"'{t}' cannot refer to '{said}' ({'several objects' if closest[2] else 'one object'}), "
                             f"the closest phrase before it; the readings considered: "
                             f"{[' '.join(tokens[u[0]:u[1]]) for u in units]}.",
                             remedy=f"Name the object instead of '{t}'.")
        if closest[3] is not None and closest[3].mode == "choose":
            raise ParseError(f"'{t}' refers to '{closest[3].words}', which does not name one definite object.",
                             remedy="Name the object by colour or id, e.g. 'the red cup'.")
        if closest[0] in either and strict and not possessive:
            # "put the sweater behind the jeans and the socks in front of it": the jeans fit "it" only as a
            # plural-form name of one object; the sweater fits it plainly. Both readings are named.
            rival = strict[-1]
            raise ParseError(f"'{t}' in '{' '.join(tokens[start:p + 2])}' could refer to "
                             f"'{' '.join(tokens[closest[0]:closest[1]])}' (one object with a plural name) or "
                             f"'{' '.join(tokens[rival[0]:rival[1]])}'; the parser will not pick one.",
                             remedy=f"Name the object instead of '{t}'.")
        ante = tokens[closest[0]:closest[1]]
        used.append(" ".join(ante))
        if plural and p >= 2 and tokens[p - 1] == "of" and tokens[p - 2] in _PARTITIVES:
            # "behind one of them" with them = "all the blocks": "one of the blocks" (a partitive
            # takes the members; "one of all the blocks" is no phrase)
            if len(ante) > 1 and ante[0] in ("all", "every", "each", "both"):
                ante = ante[2:] if ante[1] == "of" and len(ante) > 2 else ante[1:]
                if ante[0] not in ("the", "these", "those"):
                    ante = ["the", *ante]
        if possessive:  # "to its left" -> "to the left of ANTE"
            d = nxt
            s = p
            if s > 0 and tokens[s - 1] in ("to", "on", "at", "in"):
                s -= 1
            e = p + 2
            while e < len(tokens) and tokens[e] in ("hand", "side"):
                e += 1
            new = ["to", "the", d, "of", *ante] if d != "front" else ["in", "front", "of", *ante]
            tokens = tokens[:s] + new + tokens[e:]
            notes.append(f"'{t} {d}' -> '{' '.join(new)}'")
            p = s + len(new)
            continue
        tokens = tokens[:p] + ante + tokens[p + 1:]
        notes.append(f"'{t}' -> '{' '.join(ante)}'")
        p += len(ante)
    return tokens


_SEQUENCE_MARKS = frozenset(("then", ".", ";", "!", "?", ":"))
_STACK_WORDS = frozenset(("on", "onto", "atop", "upon"))


def _new_step(tokens: list[str], start: int, p: int, vocab: SceneVocabulary) -> bool:
    """Whether the clause of the pronoun at ``p`` (from ``start``) is a new step that moves objects of its
    own ("..., then put the cake behind it", "... and put the plate right of it", "... . Put the banana on
    it"): after "then", a sentence end or with a verb of its own. A clause that only continues the one
    before ("put the fork left of the plate and the knife to its right": the parallel reference object, the
    plate, as every tester read it) or moves nothing new ("put A behind B and to the left of it") is none."""
    own = _refs(tokens[start:p], vocab)
    if not own:
        return False
    q = start
    while q > 0 and tokens[q - 1] in _BOUNDARY:
        q -= 1
    prev = tokens[_clause_start(tokens, q):q]
    before = _refs(prev, vocab)
    if len(before) == 2 and set(prev[before[0].end:before[1].start]) & _STACK_WORDS:
        return False  # "put A on B, then put C in front of it": A stands on B, either is the same place
    if set(tokens[q:start]) & _SEQUENCE_MARKS:
        return True
    return any(t in lx.VERBS or t in ("after", "afterwards", "next") for t in tokens[start:start + own[0].start])


def _possessive_directions(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"to the bowl's left" (tokenised "to the bowl left") -> "to the left of the bowl"."""
    for r in _refs(tokens, vocab):
        if r.start == 0 or tokens[r.start - 1] not in ("to", "on", "at") or r.end >= len(tokens):
            continue
        d = tokens[r.end]
        if d not in ("left", "right"):
            continue
        e = r.end + 1
        while e < len(tokens) and tokens[e] in ("hand", "side"):
            e += 1
        new = ["to", "the", d, "of", *tokens[r.start:r.end]]
        notes.append(f"'{' '.join(tokens[r.start - 1:e])}' read as '{' '.join(new)}'")
        return _possessive_directions(tokens[:r.start - 1] + new + tokens[e:], vocab, notes)
    return tokens


def _colour_of(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"that share the green cup's colour" -> "with the same colour as the green cup"."""
    for r in _refs(tokens, vocab):
        e = r.end
        if e >= len(tokens) or tokens[e] not in ("colour", "color", "colours", "colors"):
            continue
        s = r.start
        if s == 0 or tokens[s - 1] not in _COLOR_VERB:
            continue
        s -= 1
        if s > 0 and tokens[s - 1] in ("that", "which", "whose"):
            s -= 1
        new = ["with", "the", "same", "colour", "as", *tokens[r.start:r.end]]
        if s >= 2 and tokens[s - 2] == "other" and tokens[s - 1] in lx.GENERIC_NOUNS_PL:
            # "the other objects of the cup's colour": the objects of that colour but the cup itself,
            # which is what "with the same colour as the cup" reads (never the objects named before)
            s -= 2
            new = [tokens[s + 1], *new]
        notes.append(f"'{' '.join(tokens[s:e + 1])}' read as '{' '.join(new)}'")
        return _colour_of(tokens[:s] + new + tokens[e + 1:], vocab, notes)
    return tokens


_ELLIPTIC_RE = re.compile(
    r"^(?:(?:(?:that|which) (?:has|have|is|are|shares?) (?:of |in )?|with |of |in |having |sharing )?(?:the |a )?(?:same|matching) "
    r"(?:colou?r|shade|hue)(?! (?:as|like|of|with)\b)"
    r"|(?:(?:that|which) (?:is |are ))?colou?red the same(?! (?:as|like|colou?r)\b))")
# "the bowl that matches" with nothing after it in its clause: "the bowl with the same colour"
_MATCHES_AT_END = re.compile(r"\b(?:that|which) match(?:es)?(?= *$| [,;.!?]| (?:and|then|but)\b)")
_DETERMINERS = frozenset(("the", "a", "an", "one", "any"))
_COLOUR_WORDS = frozenset(("colour", "color", "coloured", "colored"))


def _elliptic_same_colour(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    """"the block with the same colour" -> "the block with the same colour as X", X the other
    noun phrase of the clause; "the matching block" is "the block with the same colour"."""
    for k in range(1, len(tokens) - 1):  # "the matching block" -> "the block with the same colour"
        if tokens[k - 1] not in _DETERMINERS:
            continue
        # "the matching bowl", "the same-coloured bowl", "the same colour bowl"
        w = 1 if tokens[k] == "matching" else 2 if tokens[k] == "same" and tokens[k + 1] in _COLOUR_WORDS else 0
        if w and k + w < len(tokens):
            m = vocab.match_noun(tokens, k + w)
            if m is None and vocab.match_color(tokens, k + w) is not None:
                m = vocab.match_noun(tokens, vocab.match_color(tokens, k + w)[0])
            if m is not None:
                new = [*tokens[k + w:m[0]], "with", "the", "same", "colour"]
                notes.append(f"'{' '.join(tokens[k:m[0]])}' read as '{' '.join(new)}'")
                tokens = tokens[:k] + new + tokens[m[0]:]
    if "match" in tokens or "matches" in tokens:
        text = " ".join(tokens)
        for m in _MATCHES_AT_END.finditer(text):
            notes.append(f"'{m.group(0)}' at the end of its clause read as 'with the same colour'")
        tokens = _MATCHES_AT_END.sub("with the same colour", text).split()
    clause_end = frozenset(_BOUNDARY - {"and"})
    for r in _refs(tokens, vocab):
        m = _ELLIPTIC_RE.match(" ".join(tokens[r.end:]))
        if not m:
            continue
        e = r.end + len(m.group(0).split())
        s = _clause_start(tokens, r.start, clause_end)
        stop = e
        while stop < len(tokens) and tokens[stop] not in clause_end:
            stop += 1
        others = [o for o in _refs(tokens, vocab) if s <= o.start and o.end <= stop and o.start != r.start
                  and not (r.end <= o.start < e)]
        said = " ".join(tokens[r.start:e])
        if len(others) > 1:
            raise ParseError(f"'{said}' does not say the same colour as what: it could be "
                             f"{' or '.join(repr(o.words) for o in others)}.",
                             remedy=f"Say e.g. '{' '.join(tokens[r.start:r.end])} with the same colour as "
                                    f"{others[0].words}'.")
        if not others:
            continue
        new = ["with", "the", "same", "colour", "as", *tokens[others[0].start:others[0].end]]
        notes.append(f"'{said}' compared with '{others[0].words}': read as "
                     f"'{' '.join([*tokens[r.start:r.end], *new])}'")
        return _elliptic_same_colour(tokens[:r.end] + new + tokens[e:], vocab, notes)
    return tokens
