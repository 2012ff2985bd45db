"""Noun compounds and set phrases, read before the clauses: "plant pots", "pots of paint", "far side of".

:func:`reword` runs on the whole instruction's tokens (from :func:`lgmcts.language.rephrase.rephrase`)
and returns new tokens and one note per change. Each rule keeps the meaning, and each draws its
words from data (:mod:`lgmcts.language.wordbook`):

1. **Colour suffixes**: "orange coloured pots" -> "orange pots"; "the coloured pencils" -> "the pencils"
   (right after a determiner "coloured" is a kind word; "the same-coloured bowl" keeps it).
2. **Measure words**: "the ball of string" -> "the string" (``measure_words``; never when the
   measure word itself names an object of the scene); a count noun says how many: "the pair of
   gloves" -> "the two gloves" (``count_nouns``; the count is then checked against the scene).
3. **"X of Y" for a name "Y X"**: "the pots of paint" -> "the paint pots", "a packet of seeds" ->
   "a seed packet", "the pot of red paint" -> "the red paint pot" (only when "Y X" is the name of an
   object in the scene).
4. **Noun compounds**: a singular scene noun right before another scene noun says what kind of a
   thing the second is, and is no object of its own: "the plant pots" (a scene with a "plant
   label" and "flower pots") are the pots, never the pots and the label. Letters and short words
   are not read so ("b c" are two letters).
5. **Relation paraphrases** (``relation_paraphrases``): "on the far side of" -> "behind", "on the
   robot's side of" -> "in front of".
6. **Restated directions** (``restated_directions``): "behind the twine, away from the robot" ->
   "behind the twine"; a restatement of another direction than its clause's relation ("in front
   of the twine, away from the robot") is a :class:`ParseError`; followed by "than" ("closer to the
   robot than the vase") the phrase is a relation of its own, never a restatement. The same phrases name a side:
   "on the side of the tray (that is) away from the robot" -> "behind the tray"; "on the side of
   the tray" with no such phrase names no side and is refused (an embedding match would pick one).
7. **"both" after two objects**: "the shampoo and the lotion both behind the razor" -> without
   "both"; after a number of objects other than two it is a ParseError (the count disagrees).
8. **A keep tail before an exclusion**: "leave everything where it is except the duck" -> "leave
   everything except the duck where it is" (the exclusion belongs to the kept objects).
10. **"X on Y" before a relation**: "put the soap on the dish behind the cup" is "the soap that is on
   the dish" when the soap stands on the dish; otherwise (stack it there, and put it behind the cup?)
   it is a ParseError. Read as two objects joined by a filler, it moved the dish too.
9. **"X on Y" among kept objects**: "keep the tray and the packet on it where they are" -> "... the
   packet that is on it ..." (a keep clause has no tower goal: its "on" says which packet, read by
   :mod:`lgmcts.language.relational`).

>>> from lgmcts.scene import Box, Pose2D, SceneObject, Scene, Workspace
>>> from lgmcts.language.vocabulary import SceneVocabulary
>>> objs = tuple(SceneObject(i, n, c, Box((0.04, 0.04, 0.04)), Pose2D(0.35 + 0.08 * i, 0.0, 0.0))
...              for i, (n, c) in enumerate([("flower pot", "red"), ("plant label", "white"), ("paint pot", "blue")]))
>>> v = SceneVocabulary(Scene(Workspace(), objs))
>>> " ".join(reword("line up the plant pots and the pots of paint".split(), v)[0])
'line up the pots and the paint pots'
"""

from __future__ import annotations

from lgmcts.errors import ParseError
from lgmcts.language import lexicon as lx, wordbook
from lgmcts.language.grounding import match_reference
from lgmcts.language.spans import find_refs
from lgmcts.language.vocabulary import SceneVocabulary

_NUMBER_WORD = {v: k for k, v in lx.NUMBER_WORDS.items() if k not in ("a", "an", "single")}
_MIN_COMPOUND_WORD = 3  # letters of a noun read as the modifier of a compound ("plant pots")
_CLAUSE_BOUNDARY = frozenset((";", ".", "!", "?", ":", "then", "and", "but"))
_DETERMINERS = frozenset(("the", "a", "an", "all", "every", "each", "both", "these", "those", "my", "your"))
_NOT_AFTER_COLOUR_SUFFIX = frozenset(("like", "the", "as", "same", "of"))


def reword(tokens: list[str], vocab: SceneVocabulary) -> tuple[list[str], list[str]]:
    """``(tokens, notes)`` with the rules of the module docstring applied."""
    notes: list[str] = []
    present = set(tokens)
    if present & wordbook.word_set("colour_suffixes"):
        tokens = _colour_suffixes(tokens, vocab, notes)
    if "of" in present:
        tokens = _of_phrases(tokens, vocab, notes)
    tokens = _compounds(tokens, vocab, notes)
    if "side" in present:
        tokens = _paraphrases(tokens, notes)
    if "side" in present:
        tokens = _side_of(tokens, vocab, notes)
    tokens = _restated(tokens, notes)
    if "both" in present:
        tokens = _both(tokens, vocab, notes)
    if present & {"on", "upon", "atop"} and present & set(lx.DIRECTION_WORDS):
        tokens = _on_before_relation(tokens, vocab, notes)
    if present & lx.KEEP_LEAD_VERBS:
        tokens = _keep_except(tokens, vocab, notes)
        if "on" in present:
            tokens = _keep_on(tokens, vocab, notes)
    return tokens, notes


def _colour_suffixes(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    out: list[str] = []
    for k, t in enumerate(tokens):
        nxt = tokens[k + 1] if k + 1 < len(tokens) else ""
        if t in wordbook.word_set("colour_suffixes") and out and vocab.match_color([out[-1]], 0) is not None \
                and nxt not in _NOT_AFTER_COLOUR_SUFFIX:
            notes.append(f"'{out[-1]} {t}' read as '{out[-1]}'")
            continue
        if t in ("coloured", "colored") and out and out[-1] in _DETERMINERS and vocab.match_noun(tokens, k + 1):
            notes.append(f"'{t} {nxt}' read as '{nxt}' (a kind of {nxt}, no colour)")  # "the coloured pencils"
            continue
        out.append(t)
    return out


def _of_phrases(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    k = 1
    while k < len(tokens) - 1:
        if tokens[k] != "of":
            k += 1
            continue
        x, y = tokens[k - 1], tokens[k + 1]
        noun_after = vocab.match_noun(tokens, k + 1)
        if x in wordbook.word_set("measure_words") and vocab.match_noun([x], 0) is None and noun_after is not None:
            notes.append(f"'{x} of {y}' read as '{y}'")  # "the ball of string": the string
            tokens = tokens[:k - 1] + tokens[k + 1:]
            continue
        if x in wordbook.count_nouns() and noun_after is not None and vocab.match_noun([x], 0) is None:
            n = wordbook.count_nouns()[x]  # "the pair of gloves": the two gloves (the count is checked)
            notes.append(f"'{x} of' read as '{_NUMBER_WORD[n]}'")
            tokens = tokens[:k - 1] + [_NUMBER_WORD[n]] + tokens[k + 1:]
            continue
        colour = vocab.match_color(tokens, k + 1)  # "the pot of red paint": the red paint pot
        c_end = colour[0] if colour is not None else k + 1
        y = tokens[c_end] if c_end < len(tokens) else ""
        name = (lx.singular(y), x)
        m = vocab.match_noun(list(name), 0)
        if y and m is not None and m[0] == 2 and vocab.match_noun([x], 0) is not None and (x, "of") != name:
            notes.append(f"'{' '.join(tokens[k - 1:c_end + 1])}' read as '{' '.join([*tokens[k + 1:c_end], *name])}'")
            tokens = tokens[:k - 1] + tokens[k + 1:c_end] + list(name) + tokens[c_end + 1:]
            continue
        k += 1
    return tokens


def _compounds(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    k = 0
    while k < len(tokens) - 1:
        first = vocab.match_noun(tokens, k)
        if first is None or first[0] != k + 1 or first[2] != "sg" or len(tokens[k]) < _MIN_COMPOUND_WORD:
            k += 1
            continue
        second = vocab.match_noun(tokens, k + 1)
        if second is None or len(tokens[k + 1]) < _MIN_COMPOUND_WORD or not second[1] \
                or vocab.match_color(tokens, k) is not None:  # "the orange fruit": a colour, not the oranges' kind
            k += 1
            continue
        if vocab.is_name(tokens[k]):  # "the knife fork and spoon": a list without its comma, or a kind of fork?
            said = " ".join(tokens[k:second[0]])
            raise ParseError(f"'{said}' could be two objects ('{tokens[k]}' is an object of the scene, and a comma "
                             f"may be missing) or a kind of {lx.singular(tokens[second[0] - 1])}; the parser will "
                             f"not pick one.", remedy=f"Separate the objects with ',' or 'and': '{tokens[k]}, "
                                                      f"{' '.join(tokens[k + 1:second[0]])}'.")
        notes.append(f"'{' '.join(tokens[k:second[0]])}' read as '{' '.join(tokens[k + 1:second[0]])}' "
                     f"('{tokens[k]}' says what kind of {lx.singular(tokens[second[0] - 1])} is meant)")
        tokens = tokens[:k] + tokens[k + 1:]
    return tokens


def _paraphrases(tokens: list[str], notes: list[str]) -> list[str]:
    text = f" {' '.join(tokens)} "
    for phrase, rel in wordbook.relation_paraphrases():
        if f" {phrase} " in text:
            notes.append(f"'{phrase}' read as '{rel}'")
            text = text.replace(f" {phrase} ", f" {rel} ")
    return text.split()


_REL_WORDS = {"behind": ["behind"], "front": ["in", "front", "of"], "left": ["to", "the", "left", "of"],
              "right": ["to", "the", "right", "of"]}


_SIDE_WORDS = {"far": "behind", "farther": "behind", "further": "behind", "near": "front", "nearer": "front",
               "closer": "front"}  # "on the tray's far side" (tokenised "on the tray far side")


def _side_of(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    for k in range(1, len(tokens) - 2):
        if tokens[k - 1] not in ("on", "at", "to") or tokens[k] in ("the", "far", "near") and tokens[k + 1] == "side":
            continue
        try:
            ref = match_reference(tokens, k, vocab, allow_postmodifiers=False)
        except ParseError:
            ref = None
        if ref is None or tokens[ref.end:ref.end + 1] not in [[w] for w in _SIDE_WORDS] \
                or tokens[ref.end + 1:ref.end + 2] != ["side"]:
            continue
        new = _REL_WORDS[_SIDE_WORDS[tokens[ref.end]]] + tokens[ref.start:ref.end]
        notes.append(f"'{' '.join(tokens[k - 1:ref.end + 2])}' read as '{' '.join(new)}'")
        return _side_of(tokens[:k - 1] + new + tokens[ref.end + 2:], vocab, notes)
    for k in range(1, len(tokens) - 3):
        if tokens[k - 1] not in ("on", "at", "to") or tokens[k:k + 3] != ["the", "side", "of"]:
            continue
        try:
            ref = match_reference(tokens, k + 3, vocab, allow_postmodifiers=False)
        except ParseError:
            ref = None
        if ref is None:
            continue
        e = ref.end + (2 if tokens[ref.end:ref.end + 2] in (["that", "is"], ["which", "is"]) else 0)
        for rel, phrases in wordbook.restated_directions().items():
            phrase = next((p for p in phrases if tokens[e:e + len(p.split())] == p.split()), None)
            if phrase is None or rel not in _REL_WORDS:
                continue
            new = _REL_WORDS[rel] + tokens[ref.start:ref.end]
            notes.append(f"'{' '.join(tokens[k - 1:e + len(phrase.split())])}' read as '{' '.join(new)}'")
            return _side_of(tokens[:k - 1] + new + tokens[e + len(phrase.split()):], vocab, notes)
        raise ParseError(f"'{' '.join(tokens[k - 1:ref.end])}' names no side of {ref.words}.",
                         remedy=f"Say which side: left of, right of, in front of or behind {ref.words}.")
    return tokens


def _restated(tokens: list[str], notes: list[str]) -> list[str]:
    present = set(tokens)
    for rel, phrases in wordbook.restated_directions().items():
        for phrase in phrases:
            words = phrase.split()
            if not present.issuperset(words):
                continue
            n = len(words)
            k = 0
            while k <= len(tokens) - n:
                if tokens[k:k + n] != words:
                    k += 1
                    continue
                s = k
                while s > 0 and tokens[s - 1] not in _CLAUSE_BOUNDARY:
                    s -= 1
                said = [lx.DIRECTION_WORDS[t] for t in tokens[s:k] if t in lx.DIRECTION_WORDS]
                # no relation before it in its clause, or "closer to the robot than X" (a relation of its
                # own): left to the clause reader
                if not said or tokens[k + n:k + n + 1] == ["than"]:
                    k += n
                    continue
                if said[-1] != rel:
                    raise ParseError(f"'{' '.join(tokens[s:k + n])}': '{phrase}' says {rel}, but the relation "
                                     f"before it says {said[-1]}; the parser will not pick one.",
                                     remedy=f"Say one direction, e.g. '{' '.join(tokens[s:k]).rstrip(' ,')}'.")
                e = k + n
                if k > 0 and tokens[k - 1] == ",":
                    k -= 1
                notes.append(f"'{phrase}' restates '{rel}': dropped")
                tokens = tokens[:k] + tokens[e:]
    return tokens


def _both(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    for k, t in enumerate(tokens):
        if t != "both" or k == 0:
            continue
        ending = [r for r in refs if r.end == k]
        if not ending or (k + 1 < len(tokens) and (tokens[k + 1] in ("of", "the") or vocab.match_noun(tokens, k + 1))):
            continue  # "both" as a determiner ("both cups") is read with its noun phrase
        unit = [ending[0]]
        for r in reversed([r for r in refs if r.end <= unit[0].start]):
            if set(tokens[r.end:unit[0].start]) <= {",", "and"} and r.end < unit[0].start:
                unit.insert(0, r)
            else:
                break
        count = sum((r.count if r.mode == "the" and r.count else len(r.candidates)) for r in unit)
        said = " ".join(tokens[unit[0].start:k + 1])
        if count != 2:
            raise ParseError(f"'{said}': 'both' says two objects, but the words before it name {count}.",
                             remedy="Name the two objects, or drop 'both'.")
        notes.append(f"'both' after two objects ('{said}') dropped")
        return _both(tokens[:k] + tokens[k + 1:], vocab, notes)
    return tokens


_ONE_WORD_TAILS = frozenset(("alone", "untouched", "unmoved"))  # "leave everything alone except the duck"
_EXCEPT_WORDS = (("except", "for"), ("apart", "from"), ("other", "than"), ("save", "for"), ("except",), ("but",),
                 ("excluding",), ("besides",))


def _keep_except(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    for k, t in enumerate(tokens):
        if t not in lx.KEEP_LEAD_VERBS:
            continue
        for e in range(k + 2, len(tokens)):
            tail = next((tl for tl in sorted(lx.KEEP_TAILS, key=len, reverse=True)
                         if (len(tl) >= 2 or tl[0] in _ONE_WORD_TAILS) and tuple(tokens[e - len(tl):e]) == tl
                         and e - len(tl) > k + 1), None)
            if tail is None:
                continue
            ex = next((w for w in _EXCEPT_WORDS if tuple(tokens[e:e + len(w)]) == w), None)
            if ex is None:
                break
            try:
                ref = match_reference(tokens, e + len(ex), vocab, allow_postmodifiers=False)
            except ParseError:
                ref = None
            if ref is None:
                break
            s = e - len(tail)
            new = tokens[:s] + tokens[e:ref.end] + list(tail) + tokens[ref.end:]
            notes.append(f"'{' '.join(tokens[s:ref.end])}' read as '{' '.join(new[s:ref.end])}'")
            return new
    return tokens


def _keep_on(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    k = next((i for i, t in enumerate(tokens) if t in lx.KEEP_LEAD_VERBS), None)
    if k is None:
        return tokens
    e = k + 1
    while e < len(tokens) and tokens[e] not in (_CLAUSE_BOUNDARY | {","}) - {"and"} and not (
            tokens[e] == "and" and e + 1 < len(tokens) and tokens[e + 1] in lx.VERBS):
        e += 1
    tail = next((q for q in range(k + 2, e) for tl in lx.KEEP_TAILS
                 if len(tl) >= 2 and tuple(tokens[q:q + len(tl)]) == tl and q + len(tl) == e), None)
    if tail is None:  # only a keep clause with its tail ("where they are") is sure to name objects only
        return tokens
    for q in range(k + 2, tail - 1):
        if tokens[q] != "on" or vocab.match_noun(tokens, q - 1) is None or vocab.match_noun(tokens, q - 1)[0] != q:
            continue
        new = tokens[:q] + ["that", "is"] + tokens[q:]
        notes.append(f"'{tokens[q - 1]} on' among kept objects read as '{tokens[q - 1]} that is on'")
        return new
    return tokens


_ON_WORDS = (("on", "top", "of"), ("on",), ("upon",), ("atop",))


def _on_before_relation(tokens: list[str], vocab: SceneVocabulary, notes: list[str]) -> list[str]:
    try:
        refs = find_refs(tokens, vocab, [False] * len(tokens))
    except ParseError:
        return tokens
    scene = vocab.scene
    for a, b in zip(refs, refs[1:]):
        if tuple(tokens[a.end:b.start]) not in _ON_WORDS:
            continue
        after = tokens[b.end:b.end + 4]
        if after and after[0] in ("left", "right") and after[1:2] != ["of"]:
            continue  # "on the star's left" (tokenised "on the star left"): a possessive direction
        k = 0
        while k < len(after) and after[k] in lx.RELATION_GLUE and after[k] not in lx.DIRECTION_WORDS:
            k += 1
        if k >= len(after) or after[k] not in lx.DIRECTION_WORDS:
            continue
        on_b = [i for i in a.candidates if scene.obj(i).on in b.candidates]
        said = " ".join(tokens[a.start:b.end])
        if not on_b:
            raise ParseError(f"'{said}' before '{' '.join(after[:k + 1])}': stack {a.words} on {b.words} and put "
                             f"it there, or move both? The parser will not pick one.",
                             remedy=f"Say it in two clauses: 'put {a.words} on {b.words}, then put it ...'.")
        notes.append(f"'{said}' read as '{a.words} that is on {b.words}' ({a.words} stands on it)")
        return _on_before_relation(tokens[:a.end] + ["that", "is"] + tokens[a.end:], vocab, notes)
    return tokens
