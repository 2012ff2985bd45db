"""The whole instruction before its clauses: typo correction, colloquial wording, rewrites.

:func:`prepare` is the first step of :class:`~lgmcts.language.offline.OfflineParser`: typos
(:mod:`lgmcts.language.typos`, against the words this scene and the prior database make
meaningful), reasons and purposes (:func:`lgmcts.language.asides.drop_reasons`), then colloquial wording (:mod:`lgmcts.language.colloquial`), the rewrites that need
the whole instruction (:mod:`lgmcts.language.discourse`) and words that point back
(:mod:`lgmcts.language.recall`, last: "the green one" is "the green block" by then). It returns
the new tokens and one note per change.
"""

from __future__ import annotations

from lgmcts.language import lexicon as lx, taxonomy, wordbook
from lgmcts.language.asides import KNOWN_WORDS as _ASIDE_WORDS, drop_reasons, drop_sign_offs, drop_wise_remarks
from lgmcts.language.colloquial import smooth
from lgmcts.language.contrasts import drop_rejected
from lgmcts.language.discourse import rewrite
from lgmcts.language.priors_db import PriorDatabase
from lgmcts.language.recall import recall
from lgmcts.language.sizes import SIZE_WORDS
from lgmcts.language.typos import correct_tokens
from lgmcts.language.vocabulary import MIN_CATEGORY_TYPO_LEN, SceneVocabulary


def prepare(tokens: list[str], vocab: SceneVocabulary, db: PriorDatabase,
             antecedents: list[str] | None = None) -> tuple[list[str], list[str]]:
    """Typo correction (:mod:`lgmcts.language.typos`), colloquial wording (:mod:`lgmcts.language.colloquial`),
    then the rewrites that need the whole instruction (:mod:`lgmcts.language.discourse`); returns tokens and notes."""
    tokens, spoken = _text_speak_and(tokens, vocab)
    targets, known = _typo_words(vocab, db)
    colors, nouns = _typo_context(vocab, targets)
    tokens, notes = correct_tokens(tokens, targets, known, colors=colors, nouns=nouns, names=_name_pairs(vocab))
    tokens, notes = drop_wise_remarks(tokens, notes)  # "colour-wise, ...": a remark on what the request is about
    tokens, notes = drop_sign_offs(tokens, notes)  # "..., no rush", "... ok": remarks that end a request
    tokens, notes = drop_reasons(tokens, notes)  # "so I can grab them", "because ...": before the pronouns
    tokens, plain = smooth(tokens, vocab, db)
    tokens, plain = drop_rejected(tokens, vocab, plain)  # "rather than B", "not X but Y", "A, not B"
    tokens, more = rewrite(tokens, vocab, antecedents)
    tokens, back = recall(tokens, vocab)  # after "the green one" -> "the green block" (an object to point at)
    return tokens, spoken + notes + plain + more + back


def _text_speak_and(tokens: list[str], vocab: SceneVocabulary) -> tuple[list[str], list[str]]:
    """"the shells n the buckets": text speak "n" between two words is "and", unless the scene has a letter N
    (then "n" may name it and stays, for the grammar to read or refuse)."""
    if "n" not in tokens or vocab.match_noun(["n"], 0) is not None or vocab.word_letter("n"):
        return tokens, []
    out = [("and" if t == "n" and 0 < k < len(tokens) - 1 and tokens[k - 1].isalpha() and tokens[k + 1].isalpha()
            else t) for k, t in enumerate(tokens)]
    return out, (["text speak 'n' read as 'and'"] if out != tokens else [])


_TYPO_CACHE: dict[tuple, tuple] = {}
_CONTEXT_CACHE: dict[tuple, tuple[frozenset[str], frozenset[str]]] = {}


def _typo_context(vocab: SceneVocabulary, targets: frozenset[str]) -> tuple[frozenset[str], frozenset[str]]:
    """``(colour words, noun words)`` among the typo targets: what may resolve a tie by grammar."""
    hit = _CONTEXT_CACHE.get(vocab.key)
    if hit is None:
        hit = (frozenset(w for w in targets if vocab.match_color([w], 0) is not None),
               frozenset(w for w in targets if vocab.match_noun([w], 0) is not None))
        if len(_CONTEXT_CACHE) > 64:
            _CONTEXT_CACHE.clear()
        _CONTEXT_CACHE[vocab.key] = hit
    return hit


_PAIR_CACHE: dict[tuple, frozenset[tuple[str, str]]] = {}


def _name_pairs(vocab: SceneVocabulary) -> frozenset[tuple[str, str]]:
    """The first two words of the scene's names of two or more words, the second also in the plural."""
    hit = _PAIR_CACHE.get(vocab.key)
    if hit is None:
        pairs = set()
        for o in vocab.scene.objects:
            words = lx.name_tokens(o.name)
            if len(words) >= 2:
                pairs |= {(words[0], words[1]), (words[0], lx.plural(words[1]))}
        hit = frozenset(pairs)
        if len(_PAIR_CACHE) > 64:
            _PAIR_CACHE.clear()
        _PAIR_CACHE[vocab.key] = hit
    return hit


def _typo_words(vocab: SceneVocabulary, db: PriorDatabase) -> tuple[frozenset[str], frozenset[str]]:
    """``(words a typo may be corrected to, words never corrected)`` for this scene and database."""
    ck = (vocab.key, id(db))
    hit = _TYPO_CACHE.get(ck)
    if hit is not None and hit[0] is db:
        return hit[1]
    out = _build_typo_words(vocab, db)
    if len(_TYPO_CACHE) > 64:
        _TYPO_CACHE.clear()
    _TYPO_CACHE[ck] = (db, out)
    return out


def _build_typo_words(vocab: SceneVocabulary, db: PriorDatabase) -> tuple[frozenset[str], frozenset[str]]:
    known = set(lx.FILLERS) | set(lx.VERBS) | set(lx.MENTION_VERBS) | set(lx.NUMBER_WORDS) | set(lx.NEGATION_WORDS)
    known |= set(lx.KEEP_NEGATED_VERBS) | set(lx.KEEP_STAY_VERBS) | set(lx.KEEP_LEAD_VERBS) | set(lx.RELATION_GLUE)
    known |= {w for tail in lx.KEEP_TAILS for w in tail} | {w for p in lx.ELSE_PHRASES for w in p}
    known |= set(lx.GENERIC_NOUNS_SG) | set(lx.GENERIC_NOUNS_PL) | set(lx.EVERYTHING_WORDS) | set(_EXTRA_KNOWN)
    known |= SIZE_WORDS  # "small" is no "scale", "big" no "bin"
    known |= set(lx.KIND_MODIFIERS) | set(wordbook.word_set("position_participles"))
    known |= set(wordbook.word_set("look_words")) | set(wordbook.word_set("selecting_words")) | set(_ASIDE_WORDS)
    known |= {w for phrase in wordbook.word_set("sign_offs") for w in phrase.split()}  # "rush" is no "brush"
    known |= {w for phrase in wordbook.word_set("result_openers") for w in phrase.split()}  # "result" is no "rest"
    content = set(vocab.content_words()) | set(lx.DIRECTION_WORDS) | set(lx.KNOWN_COLORS)
    content |= set(lx.TOWER_BOTTOM_WORDS) | set(lx.TOWER_TOP_WORDS) | set(lx.TOWER_MIDDLE_WORDS)
    glue = (set(lx.FILLERS) | set(lx.RELATION_GLUE)) - set(lx.DIRECTION_WORDS)
    content |= {w for k in db.keys for w in k.phrase.split() if w not in glue}  # not "side", "of"
    for w in taxonomy.category_words():  # as SceneVocabulary.content_words: "art supply" makes no target "art"
        content.update(x for x in w.split() if len(x) >= MIN_CATEGORY_TYPO_LEN)
        if len(w.split()[-1]) >= MIN_CATEGORY_TYPO_LEN:
            content.add(lx.plural(w.split()[-1]))
    content = {w for w in content if len(w) >= 3}
    # typos are corrected to content words and verbs only: a real word the parser does not know
    # ("hide") must stay unknown rather than become a filler or glue word ("side")
    # function words ("from", "with") are no target: a typo is never read as one, since they carry no goal
    content -= (set(_EXTRA_KNOWN) | set(lx.FILLERS)) - set(vocab.content_words()) - set(lx.DIRECTION_WORDS) \
        - set(lx.PATTERN_NOUNS) - set(lx.PATTERN_WORD_FAMILIES) - set(lx.TOWER_TOP_WORDS) - set(lx.TOWER_BOTTOM_WORDS) \
        - set(lx.TOWER_MIDDLE_WORDS) - {w for k in db.keys for w in k.phrase.split() if len(k.phrase.split()) == 1}
    verbs = {w for w in (*lx.VERBS, *lx.MENTION_VERBS, *lx.KEEP_NEGATED_VERBS, *lx.KEEP_LEAD_VERBS, "please")
             if len(w) >= 4} | {"the", "and", "put"}  # "teh", "adn", "ptu": swapped letters only (3-letter rule); "pput"
    return frozenset(content | verbs), frozenset(known)


_EXTRA_KNOWN = ("except", "but", "other", "than", "apart", "excluding", "besides", "save", "whose", "same",
                "color", "colour", "colors", "colours", "colored", "coloured", "like", "identical", "equal", "match",
                "matches", "matching", "share", "shares", "sharing", "which", "who", "has", "having", "with",
                "every", "each", "both", "any", "either", "these", "those", "this", "or", "id", "ids", "obj",
                "number", "numbers", "from", "through", "between", "next", "near", "beside", "besides", "around",
                "top", "bottom", "middle", "then", "under", "below", "above", "over", "onto", "atop", "upon",
                "tower", "stack", "row", "line", "ring", "circle", "pile", "square", "one", "another", "one",
                "first", "last", "second", "third", "fourth", "order", "any", "where", "is", "are", "was", "were",
                "matter", "matters", "regardless", "whatever", "whichever", "shade", "hue", "bother", "need", "point",
                "rather", "instead", "because", "cause")
