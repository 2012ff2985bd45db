"""Post-modifiers of a noun phrase: "that are (not) X", "the same colour as Y", "except Z".

:func:`read_postmodifiers` continues a noun phrase whose candidates are known ("the blocks")
and narrows them: ``that are white`` (``that is the colour white``, ``that are white in colour``)
keeps the white ones, ``that are not red`` removes the red ones, ``whose colour is the same as the heart`` (and the family of such comparisons:
"coloured like", "matching the colour of", "that share the colour of", "that has the colour of",
"that matches the heart (in colour)", "matching the heart", "which goes with the heart": in a
scene of names and colours a match is one of colour) keeps those of the compared object's
colour but the object itself, ``except the red one`` / ``other than`` /
``apart from`` / ``but`` removes members. The phrase after a comparison or an exclusion is
read by the ``match`` callable the caller passes in (the reference reader itself, without
post-modifiers), so this module needs nothing above the vocabulary.

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.grounding import match_reference
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("block", "red"), ("block", "blue"), ("heart", "red")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> notes = []
>>> read_postmodifiers("objects coloured like the heart".split(), 0, 1, v, frozenset({0, 1, 2}), notes, match_reference)
(5, frozenset({0}))
"""

from __future__ import annotations

import re
from collections.abc import Callable

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx
from lgmcts.language.relational import read_support
from lgmcts.language.vocabulary import SceneVocabulary, read_colors, read_head
from lgmcts.scene.model import Scene

_CONJ = (",", "and", "or")
# "whose colour is the same as", "that has the same color as", "of the same colour as", ...
_SAME_COLOR_RE = re.compile(
    r"^(?:(?:whose|with|having|with a) colou?rs? (?:is |are )?(?:the same as|same as|identical to|equal to|"
    r"matches|match|matching|like)(?: that of| the colou?r of| the one of)?"
    r"|(?:(?:that|which) )?(?:has |have |is |are |with |having |of |in |share |shares |sharing )?"
    r"(?:the )?same (?:colou?r|shade|hue) (?:as|like)(?: that of)?"
    r"|(?:that |which )?(?:share|shares|sharing|match|matches|matching) (?:the |a )?colou?r (?:of|with)"
    r"|(?:that |which )?(?:are |is )?(?:colou?red )?like"
    r"|(?:that |which )?(?:are |is )?colou?red (?:the )?same(?: colou?r)? as"
    r"|(?:that |which )?(?:are |is |has |have |with |having |share |shares |sharing )?(?:of |in )?the (?:same )?"
    r"colou?r of"
    # "that matches the heart", "matching the cup": in a scene of names and colours a match is one of colour
    r"|(?:that |which )?(?:matches|match|matching)|(?:that|which) (?:goes|go) with)(?= )"
)
_BARE_MATCH = frozenset(("matches", "match", "matching", "with"))  # last word of a bare match
_IN_COLOUR = (("in", "colour"), ("in", "color"), ("by", "colour"), ("by", "color"), ("colour", "wise"),
              ("color", "wise"), ("in", "colours"), ("in", "colors"))
_EXCEPT_RE = re.compile(r"^(?:except for|except|but not|but|other than|apart from|excluding|besides|save for)(?= )")
# "that are (not) white", "which is coloured white", "whose colour is white", "coloured white" (the last two
# only before a colour: "coloured like" is a comparison; "the cups in white" is rewritten to "that are white"
# by lgmcts.language.rephrase, which sees what follows the colour)
# "with the colour white", "of colour white", "coloured in white"; "that have a white colour" (group "after",
# its colour word read after the colours); "that are white in colour" (a trailing "in colour" is read too)
_ORDER_AFTER_COLOURS = frozenset(("order", "sequence", "then", "first", "last", "pattern"))
_COLOUR_NOUNS = ("colour", "color", "colours", "colors")
_THAT_ARE_RE = re.compile(r"^(?:(?:that|which|who) (?:are|is)(?P<neg> not)?(?: colou?red| in| of colou?r"
                          r"| (?:of )?the colou?rs?| (?:of )?a colou?r)?"
                          r"|(?P<col>(?:whose colou?rs? (?:is|are)(?P<neg2> not)?|(?:(?:that|which) )?colou?red(?: in)?"
                          r"|(?:(?:that|which) (?:has|have) |with |having |of |in )(?:the |a )?colou?r"
                          r"|(?P<after>(?:(?:that|which) (?:has|have)|with|having) (?:a|the)))))(?= )")


def read_postmodifiers(tokens: list[str], start: int, end: int, v: SceneVocabulary, cands: frozenset[int],
                       notes: list[str], match: Callable, *, comparisons: bool = True) -> tuple[int, frozenset[int]]:
    """Narrow ``cands`` by the post-modifiers from ``tokens[end]``: ``(new end, candidates)``.

    Args:
        tokens, start, end: the tokens, where the noun phrase starts and the position right after its head.
        cands: ids the head noun describes.
        notes: receives one remark per modifier, for the evidence.
        match: reads the phrase after a comparison or exclusion (signature of
            :func:`lgmcts.language.grounding.match_reference`).
        comparisons: read comparisons and exclusions too (False inside one: no nesting).
    """
    support = read_support(tokens, start, end, v, cands, notes, match)
    if support is not None:  # "the packet that is on the tray" (lgmcts.language.relational)
        end, cands = support
    m = _THAT_ARE_RE.match(" ".join(tokens[end:]) + " ")
    if m:  # "the cups that are white", "the blocks that are not red"
        k = end + len(m.group(0).split())
        if not m.group("col") and k + 1 < len(tokens) and tokens[k] in ("a", "an") \
                and read_head(tokens, k + 1, v) is not None:
            k += 1  # "the blue thing that is not a jar": the kind, as "that are not jars"
        col = read_colors(tokens, k, v)
        noun = read_head(tokens, k, v) if not col[1] and not m.group("col") else None
        if col[1] and m.group("col") and col[0] < len(tokens) and (read_head(tokens, col[0], v) is not None
                                                                 or tokens[col[0]] in _ORDER_AFTER_COLOURS
                                                                 or tokens[col[0]] in lx.PATTERN_NOUNS):
            # "the cups in red bowls": the colour of another noun; "in red, blue, green order": an order;
            # "in a red circle": the pattern's colour, never the objects'
            col = (col[0], [])
        if col[1] and m.group("after") and col[0] < len(tokens) and tokens[col[0]] in _COLOUR_NOUNS:
            col = (col[0] + 1, col[1])  # "that have a white colour" (the rephrasing may have dropped "colour")
        if col[1] or (noun is not None and not noun[3]):
            ids = frozenset().union(*(ids for _, ids in col[1])) if col[1] else noun[1]
            neg = bool(m.group("neg") or m.group("neg2"))
            cands = cands - ids if neg else cands & ids
            end = col[0] if col[1] else noun[0]
            if tuple(tokens[end:end + 2]) in _IN_COLOUR[:2] + _IN_COLOUR[6:]:  # "that are white in colour"
                end += 2
            if end < len(tokens) and tokens[end] in ("ones", "one", "colored", "coloured"):
                end += 1
            if neg:
                notes.append(f"'{' '.join(tokens[start:end])}': the negation removed {sorted(ids)}")
    if comparisons:
        while True:
            sc = _same_color(tokens, end, v, cands, match)
            if sc is not None:
                end, cands, note = sc
                notes.append(note)
                continue
            mx = _EXCEPT_RE.match(" ".join(tokens[end:]) + " ")
            if mx:
                k = end + len(mx.group(0).split())
                ex = match(tokens, k, v, allow_postmodifiers=False)
                if ex is None:
                    raise ParseError(f"cannot tell what '{' '.join(tokens[end:k + 3])}' excludes.",
                                     remedy="Say e.g. 'all blocks except the red one' or 'except object 3'.")
                removed = frozenset(ex.candidates) & cands
                while True:  # "except the blocks and the bowls": more exclusions of members
                    k2 = ex.end
                    while k2 < len(tokens) and tokens[k2] in _CONJ:
                        k2 += 1
                    more = match(tokens, k2, v, allow_postmodifiers=False) if k2 > ex.end else None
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
    return end, cands


def _same_color(tokens: list[str], i: int, v: SceneVocabulary, candidates: frozenset[int],
                match: Callable) -> tuple[int, frozenset[int], str] | None:
    rest = " ".join(tokens[i:]) + " "
    m = _SAME_COLOR_RE.match(rest)
    if not m or not m.group(0).strip():
        return None
    j = i + len(m.group(0).split())
    ref = match(tokens, j, v, allow_postmodifiers=False)
    if ref is None:
        raise ParseError(f"'{' '.join(tokens[i:j])}' must be followed by the object to compare with.",
                         remedy="Say e.g. 'objects whose color is the same as the heart'.")
    ref_ids = definite_ids(ref, v.scene)
    colors = {v.scene.obj(k).color.strip().lower() for k in ref_ids}
    same = frozenset(o.id for o in v.scene.objects if o.color.strip().lower() in colors) - frozenset(ref_ids)
    note = (f"'{ref.words}' is {', '.join(v.scene.obj(k).describe() for k in ref_ids)}; same colour "
            f"({', '.join(sorted(colors))}) excluding it: {sorted(candidates & same)}")
    end = ref.end
    if tuple(tokens[end:end + 2]) in _IN_COLOUR:  # "that matches the heart in colour"
        end += 2
    elif end < len(tokens) and tokens[end] in ("colour", "color") and m.group(0).split()[-1] in _BARE_MATCH:
        end += 1  # "which matches the heart's colour" (tokenised "the heart colour")
    return end, candidates & same, note


def definite_ids(ref, scene: Scene) -> tuple[int, ...]:
    """Ids of a reference that must name specific objects (comparisons, exclusions)."""
    if not ref.candidates:
        raise ParseError(f"no object in the scene is '{ref.words}'.",
                         remedy=f"Name objects the scene has: {scene.describe()}.")
    if ref.mode == "the" and ref.count is not None and len(ref.candidates) != ref.count:
        raise ParseError(f"'{ref.words}' is ambiguous: it matches objects {list(ref.candidates)}.",
                         remedy="Add a colour or use the id, e.g. 'object 3'.")
    return ref.candidates

