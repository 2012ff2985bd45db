"""Words: normalisation, plurals, category synonyms, colours, numbers, verbs and fillers.

Everything here is plain data and pure functions over strings; the scene-specific part
(which names and colours a scene has) is :mod:`lgmcts.language.grounding`.

>>> tokenize("Put the red blocks into a 'line'; please!")
['put', 'the', 'red', 'blocks', 'into', 'a', 'line', ';', 'please', '!']
>>> tokenize("I'd like the robot's cups")
['i', 'would', 'like', 'the', 'robot', 'cups']
>>> singular("boxes"), singular("cups"), plural("box")
('box', 'cup', 'boxes')
"""

from __future__ import annotations

import re
import unicodedata

from lgmcts.language import wordbook

# Clause separators kept as their own tokens by tokenize().
PUNCT_TOKENS = (";", ".", ",", "!", "?", ":")

_TOKEN_RE = re.compile(r"[a-z0-9]+|[;.,!?:]")

# Category synonyms: every word of a group names the same kind of object.
SYNONYM_GROUPS: tuple[frozenset[str], ...] = tuple(frozenset(g) for g in (
    {"block", "cube", "brick"},
    {"cup", "mug"},
    {"phone", "cellphone", "cell phone", "mobile phone", "smartphone", "mobile"},
    {"bowl"},
    {"bottle", "flask"},
    {"box", "carton"},
    {"can", "tin"},
    {"letter", "character"},
    {"pan", "frying pan", "skillet"},
    {"spoon", "teaspoon"},
    {"disc", "disk"},
))

# Words that say what kind of a thing an object is, never which one ("the soda can", "the coffee
# mug"): dropped right before a scene noun. Sizes and materials are not here: "the small cup" may
# single one out, and the scene does not know, so such a word is refused rather than dropped.
KIND_MODIFIERS = frozenset(("soda", "coke", "drink", "drinks", "drinking", "water", "coffee", "tea", "juice",
                            "milk", "beer", "wine", "soup", "cereal", "dinner", "dessert", "salad", "serving",
                            "mixing", "toy", "building", "cooking")) | frozenset(wordbook.builtin_list("kind_modifiers"))

# Words that refer to objects of any kind ("all red objects", "the yellow things").
GENERIC_NOUNS_SG = ("object", "thing", "item", "one", "piece", "toy")
GENERIC_NOUNS_PL = ("objects", "things", "items", "ones", "pieces", "toys", "stuff")
EVERYTHING_WORDS = ("everything", "anything")

# Colours the parser knows even when the scene has none of them, so it can say
# "no green object in the scene" instead of failing to place the word.
KNOWN_COLORS = (
    "red", "green", "blue", "yellow", "white", "black", "orange", "purple", "pink", "brown",
    "gray", "grey", "cyan", "magenta", "violet", "olive", "gold", "silver", "beige", "tan",
)

NUMBER_WORDS = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
                "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "single": 1,
                "a": 1, "an": 1}

# Verbs that only say "rearrange"; the pattern comes from other words. Never "leave" or "keep": they
# say the opposite (keep goals, lgmcts.language.negation), and unread they make a clause a refusal.
VERBS = frozenset((
    "put", "move", "place", "arrange", "set", "formulate", "organize", "organise", "position",
    "rearrange", "lay", "get", "bring", "gather", "relocate", "shift", "reposition", "drop",
    "sort", "order", "push", "slide", "carry", "take", "transfer", "rest",
    "putting", "moving", "placing", "arranging", "setting", "formulating", "organizing", "organising",
    "positioning", "rearranging", "laying", "getting", "bringing", "gathering", "relocating", "shifting",
    "sorting", "pushing", "sliding", "taking", "transferring", "dropping",
    "formulate", "align", "aligning", "goes", "go", "sit", "sits", "stand", "stands", "belong", "belongs",
    "end", "ends", "collect", "collecting", "assemble", "assembling", "construct", "constructing", "try",
    "trying", "attempt", "stick", "plonk", "shove", "chuck", "park", "nudge", "scoot", "pull", "popping",
    "sticking", "shoving", "parking",
)) | frozenset(wordbook.builtin_list("verbs"))  # "pop the duck behind the towel"

# Verbs that only bring an object into the conversation ("pick up the cup and put it ..."):
# a clause made of one of them and object references sets up a pronoun and asks for nothing.
MENTION_VERBS = frozenset(("pick", "take", "grab", "find", "look", "locate", "see", "get", "hold", "select",
                           "lift", "picking", "taking", "grabbing", "finding", "consider", "use", "using", "move",
                           "bring"))

# Negation: words that turn a clause around. A negated clause is read only as a keep goal
# ("do not move X"); any other negated clause is refused, never read without the "not".
NEGATION_WORDS = frozenset(("not", "never", "dont", "without", "no"))
# Verbs of a keep goal after a negation: "do not move X", "without touching X".
KEEP_NEGATED_VERBS = frozenset(("move", "moving", "touch", "touching", "disturb", "disturbing", "displace",
                                "displacing", "shift", "shifting", "bump", "bumping", "knock", "knocking",
                                "relocate", "relocating", "pick", "picking", "lift", "lifting", "rearrange",
                                "rearranging", "budge", "moved", "touched", "disturbed"))
# Phrases after "leave/keep X": "leave the cup where it is", "keep the bowls in place".
KEEP_TAILS = (("where", "it", "is"), ("where", "they", "are"), ("where", "it", "stands"), ("where", "they", "stand"),
              ("in", "place"), ("in", "its", "place"), ("in", "their", "place"), ("in", "their", "places"),
              ("alone",), ("untouched",), ("unmoved",), ("as", "it", "is"), ("as", "they", "are"), ("still",),
              ("put",), ("in", "position"), ("where", "it", "was"), ("where", "they", "were"), ("be",),
              ("in", "its", "spot"), ("in", "their", "spot"), ("in", "their", "spots"), ("as", "is"),
              ("were", "they", "are"), ("were", "it", "is"), ("in", "its", "current", "place"),
              ("in", "their", "current", "places"), ("where", "it", "currently", "is"),
              ("where", "they", "currently", "are"), ("in", "the", "same", "place"), ("in", "the", "same", "spot"),
              ("right", "where", "it", "is"), ("right", "where", "they", "are"), ("exactly", "where", "it", "is"),
              ("exactly", "where", "they", "are"), ("put", "where", "it", "is"), ("as", "it", "was"),
              ("as", "they", "were"), ("where", "it", "sits"), ("where", "they", "sit"), ("in", "its", "position"),
              ("in", "their", "positions"))
# "X stays (where it is)", "X must remain in place".
KEEP_STAY_VERBS = frozenset(("stay", "stays", "remain", "remains", "staying", "remaining"))
KEEP_LEAD_VERBS = frozenset(("leave", "keep", "leaving", "keeping"))
# "don't move anything else", "leave everything else where it is": every object no other goal names.
ELSE_PHRASES = (("anything", "else"), ("everything", "else"), ("the", "rest"), ("all", "the", "rest"),
                ("the", "other", "objects"), ("all", "other", "objects"), ("other", "objects"), ("the", "others"),
                ("nothing", "else"))
PRONOUNS_SG = frozenset(("it", "its"))
PRONOUNS_PL = frozenset(("them", "their"))
# Tower order words: "A at the bottom, then B, C on top", "B in the middle".
TOWER_BOTTOM_WORDS = frozenset(("bottom", "base", "lowest"))
TOWER_TOP_WORDS = frozenset(("top", "highest", "uppermost", "topmost"))
TOWER_MIDDLE_WORDS = frozenset(("middle", "center", "centre"))

# Words of a relation no pattern has ("next to", "near", "between", "around"): never matched by
# embedding to a key without them, never dropped; unread, they make the clause a refusal.
PROXIMITY_CUES = frozenset(("next", "near", "nearby", "beside", "besides", "close", "around", "between",
                            "middle", "centre", "center", "apart", "together", "adjacent", "alongside", "inside",
                            "within", "outside", "against", "touching", "along", "across", "diagonal",
                            "diagonally", "opposite", "facing", "under", "below", "beneath", "underneath", "above",
                            "over", "scattered", "spread", "surrounding", "surround", "encircling", "circling",
                            "among", "amid", "by"))

# Words that change which objects are meant or whether the clause holds ("except", "only", "or",
# "if"): a clause may not leave one of them unread, so they never go to embedding matching and are
# never swallowed into a pattern phrase; unread, they make the clause a refusal.
STRUCTURAL_WORDS = frozenset(("except", "excluding", "besides", "apart", "other", "than", "but", "only", "without",
                              "same", "each", "every", "both", "either", "neither", "nor", "or", "instead", "unless",
                              "if", "when", "until", "save", "not", "never", "no", "none", "twice", "again", "more",
                              "less", "fewer", "most", "least", "half", "whose", "which", "that", "some", "several",
                              "many", "few", "remaining", "rest"))

# Words that carry no meaning for the goal. Dropping them never changes which objects move.
FILLERS = frozenset((
    "please", "kindly", "can", "could", "would", "will", "you", "i", "we", "want", "like", "need", "wish",
    "to", "the", "now", "so", "that", "they", "them", "it", "its", "neatly", "nicely", "carefully",
    "together", "tidily", "just", "be", "are", "is", "should", "must", "let", "us", "lets", "me", "for", "do",
    "go", "ahead", "and", "also", "too", "as", "well", "then", "okay", "ok", "hey", "robot", "thanks",
    "thank", "up", "down", "all", "of", "there", "here", "table", "on", "in", "into", "at", "a", "an",
    "make", "sure", "finally", "first", "next", "afterwards", "after", "way", "while", "tabletop",
    "workspace", "area", "their", "positions", "position", "located", "placed", "put", "moved", "am", "have",
    "mind", "lets", "get", "end", "up", "should", "form", "arranged", "for", "ready", "quickly", "gently",
    "exactly", "really", "possible", "if", "could", "would", "might", "may", "shall", "everyone", "dear",
    "u", "pls", "plz", "pleez", "thx", "ty", "ya", "yo", "lol", "haha", "mate", "buddy", "btw", "yeah",
    "yep", "uh", "hmm", "oh", "asap", "does", "did", "this", "following", "hi", "hello", "alright", "allright",
    "very", "much",
)) | frozenset(wordbook.builtin_list("fillers"))  # "um", "cheers": lgmcts/data/language_words.json

# Ordinary English words that the typo corrector never changes: each is a real word, so it is no
# misspelling of a lexicon word ("spaced" is not "stacked", "orderly" is not "order"). The parser
# still has to read them (as a modifier, a filler) or refuse them, naming the word.
COMMON_WORDS = frozenset((
    "spaced", "spacing", "space", "evenly", "even", "equally", "orderly", "ordered", "neat", "tidy", "regular",
    "regularly", "uniform", "uniformly", "nice", "perfect", "proper", "properly", "straight", "loop", "out",
    "another", "outline", "border", "lined", "lining", "laid", "lays", "made", "makes", "making", "forms",
    "formed", "forming", "share", "shared", "stacks", "stocked", "stuck", "stick", "sticks", "black", "block",
    "locks", "lock", "stake", "steak", "snack", "slack", "track", "tracks", "rock", "rocks", "sock", "socks",
    "bell", "bill", "pill", "fill", "full", "hall", "closing", "closed", "close", "planet", "plans", "planned",
    "create", "creates", "creating", "candle", "candles", "sheet", "sheets", "paints", "cookie", "cookies",
    "wall", "wool", "tall", "tell", "till", "toll", "role", "roll", "pole", "hole", "whole", "sole", "rule",
    "arrow", "narrow", "crow", "grow", "brow", "throw", "through", "thorough", "thought", "though", "tough",
    "alone", "along", "among", "long", "line", "lone", "lane", "lime", "mine", "nine", "pine", "fine",
    "wine", "vine", "ride", "hide", "side", "wide", "tide", "bride", "pride", "guide", "aside", "inside",
    "outside", "beside", "flower", "flour", "floor", "door", "poor", "four", "hour", "pour", "sour", "your",
    "during", "ring", "rang", "rung", "king", "wing", "sing", "sting", "thing", "bring", "spring", "string",
    "circle", "cycle", "uncle", "single", "simple", "sample", "example", "shape", "shaped", "shapes", "round",
    "around", "ground", "sound", "found", "bound", "mound", "pound", "wound", "group", "grouped", "groups",
    "pattern", "patterns", "arrangement", "formation", "layout", "design", "figure", "way", "manner",
    "done", "gone", "bone", "none", "once", "when", "finished", "ready", "cluster", "clustered", "diagonal",
    "diagonally", "lift", "loft", "soft", "sort", "sorted", "light", "lighter", "dark", "darker", "bright",
    "pale", "tiny", "huge", "large", "larger", "small", "smaller", "big", "bigger", "little", "short", "shorter",
    "tall", "taller", "wide", "narrow", "flat", "empty", "full", "clean", "dirty", "new", "old", "heavy", "night",
    "fight", "sight", "tight", "eight", "facing", "faces", "face", "start", "started", "starting", "begin",
    "stare", "stir", "scar", "car", "bowling", "blocking", "height", "weight", "bend", "blend", "font", "frost", "tower", "power", "lower", "slower",
    "spread", "scatter", "scattered", "apart", "kind", "good", "bit", "tad", "touch", "tiny", "slightly", "roughly",
    "somewhat", "approximately", "about", "needs", "ought", "more", "less", "nest", "nested", "nesting", "together", "close", "closely", "cross", "across",
))

# Adjectives and adverbs before a pattern noun that say how well, not which pattern: "an evenly
# spaced row", "an orderly ring", "another neat circle". The pattern noun decides.
PATTERN_MODIFIERS = frozenset(("evenly", "spaced", "equally", "orderly", "neat", "tidy", "regular", "regularly",
                               "uniform", "uniformly", "nice", "perfect", "proper", "even", "well", "nicely",
                               "neatly", "tidily", "properly", "precise", "clean"))
# Nouns (and shape adjectives) that a pattern phrase ends in or starts with.
PATTERN_NOUNS = frozenset(("row", "rows", "line", "lines", "circle", "circles", "ring", "rings", "rectangle",
                           "rectangles", "square", "border", "outline", "loop", "arrangement", "column",
                           "stack", "tower", "pile", "circular", "rectangular", "straight", "round",
                           "formation", "shape", "queue", "frame"))

# Forms of one pattern word: a typo between two of them is no tie ("circlr": circle or circular).
PATTERN_WORD_FAMILIES = {w: fam for fam, words in (
    ("circle", ("circle", "circles", "circular", "circled")),
    ("rectangle", ("rectangle", "rectangles", "rectangular")),
    ("line", ("line", "lines", "lined", "linear")),
    ("tower", ("tower", "towers", "stack", "stacks", "stacked", "stacking")),
    ("pile", ("pile", "piles", "piled", "piling")),
) for w in words}

# Spatial direction words and the relation they name (front = towards the robot).
DIRECTION_WORDS = {"left": "left", "right": "right", "front": "front", "before": "front",
                   "behind": "behind", "back": "behind", "rear": "behind", "beyond": "behind"}
# Words that may sit inside a relation phrase around the direction words.
RELATION_GLUE = frozenset(("to", "the", "on", "at", "in", "of", "and", "side", "hand", "directly",
                           "just", "slightly", "immediately", "towards", "toward", "its"))

_IRREGULAR_PLURALS = {"knife": "knives", "leaf": "leaves", "mouse": "mice", "person": "people",
                      "child": "children", "tooth": "teeth", "foot": "feet", "man": "men",
                      "woman": "women", "die": "dice", "dice": "dice", "sheep": "sheep",
                      "fish": "fish", "glasses": "glasses", "scissors": "scissors"}
_IRREGULAR_SINGULARS = {v: k for k, v in _IRREGULAR_PLURALS.items()}


_CONTRACTIONS = ((r"'nt\b", "n't"), (r"\b(do|does|did|is|are|was|were|should|must|could|would|has|have)nt\b", r"\1n't"),
                 (r"\bcant\b", "can't"), (r"\bcan't\b", "can not"), (r"\bwon't\b", "will not"), (r"n't\b", " not"),
                 (r"\b(that|it|what|there|here|which|who)'s\b", r"\1 is"),
                 (r"\b(that|there|what)s\b", r"\1 is"),  # "thats", "theres" typed without the apostrophe
                 (r"'d\b", " would"), (r"'ll\b", " will"), (r"'m\b", " am"),
                 (r"'re\b", " are"), (r"'ve\b", " have"), (r"'s\b", ""))


# Words typed without their spaces: "infront of", "ontop of", "nextto".
_FUSED = ((r"\binfrontof\b", "in front of"), (r"\binfront\b", "in front"), (r"\bontopof\b", "on top of"),
          (r"\bontop\b", "on top"), (r"\bnextto\b", "next to"), (r"\bleftof\b", "left of"),
          (r"\brightof\b", "right of"), (r"\blineup\b", "line up"),
          (r"\bstackup\b", "stack up"), (r"\bpileup\b", "pile up"),
          (r"\beachother\b", "each other"), (r"\boneanother\b", "one another"),
          (r"\b(left|right|back|front)side\b", r"\1 side"), (r"\b(left|right)hand\b", r"\1 hand"))


def normalize(text: str) -> str:
    """Lower-case, strip accents, expand contractions ("I'd" -> "i would", "don't" -> "do not"),
    turn a dash between spaces (or an en/em dash) into a comma, other hyphens/underscores/slashes into spaces."""
    text = unicodedata.normalize("NFKD", text)
    text = "".join(c for c in text if not unicodedata.combining(c))
    text = text.lower().replace("\u2019", "'")
    for pattern, repl in _CONTRACTIONS:
        text = re.sub(pattern, repl, text)
    text = re.sub(r"[ \t]*[\r\n]+[ \t]*(?:[-*\u2022]|\d+[.)])?", " ; ", text.strip())  # one item a line: a clause
    text = re.sub(r"^(?:[-*\u2022]|\d+[.)])\s+", "", text)  # "1. stack the cups", "- stack the cups"
    text = re.sub(r"\s[-\u2013\u2014]+\s|\u2013|\u2014", " , ", text)  # a dash between words ("A - B"): a pause
    text = re.sub(r"[-_/]+", " ", text)
    text = re.sub(r"\s*&\s*", " and ", text)  # "the cups & the bowls"
    for pattern, repl in _FUSED:
        text = re.sub(pattern, repl, text)
    return text


def tokenize(text: str) -> list[str]:
    """Words (``[a-z0-9]+``) and clause punctuation, in order; everything else is dropped."""
    return _TOKEN_RE.findall(normalize(text))


def name_tokens(name: str) -> tuple[str, ...]:
    """Tokens of an object name or colour, without punctuation ("Letter-L" -> ("letter", "l"))."""
    return tuple(t for t in tokenize(name) if t not in PUNCT_TOKENS)


def plural(word: str) -> str:
    """English plural of one word ("box" -> "boxes", "strawberry" -> "strawberries")."""
    if wordbook.is_plural_only(word):  # "scissors": one object, and its plural
        return word
    if word in _IRREGULAR_PLURALS:
        return _IRREGULAR_PLURALS[word]
    if re.search(r"(s|x|z|ch|sh)$", word):
        return word + "es"
    if re.search(r"[^aeiou]y$", word):
        return word[:-1] + "ies"
    return word + "s"


def singular(word: str) -> str:
    """English singular of one word; the word itself when it does not look plural."""
    if wordbook.is_plural_only(word):
        return word
    if word in _IRREGULAR_SINGULARS:
        return _IRREGULAR_SINGULARS[word]
    if re.search(r"[^aeiou]ies$", word) and len(word) > 4:
        return word[:-3] + "y"
    if re.search(r"(ss|x|z|ch|sh)es$", word) or re.search(r"[^aeiou]oes$", word):
        return word[:-2]
    if word.endswith("s") and not word.endswith("ss") and len(word) > 2:
        return word[:-1]
    return word


def synonyms(noun: str) -> frozenset[str]:
    """The noun, every word of its synonym group ("mug" -> {"mug", "cup"}) and its aliases
    (:func:`lgmcts.language.wordbook.aliases`: "secateurs" -> "pruners", one way)."""
    out = {noun}
    for g in SYNONYM_GROUPS:
        if noun in g:
            out |= g
    return frozenset(out.union(*(wordbook.aliases(w) for w in out)))  # a mug is a "tumbler" too


def is_filler(token: str) -> bool:
    return token in FILLERS or token in PUNCT_TOKENS


def parse_number(token: str) -> int | None:
    """``"3"`` -> 3, ``"three"`` -> 3, else None (articles are not numbers here)."""
    if token.isdigit():
        return int(token)
    if token in ("a", "an"):
        return None
    return NUMBER_WORDS.get(token)
