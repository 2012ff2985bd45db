"""Parse-only evaluation: score a language backend on a file of instructions with expected goals.

A case file is JSON Lines, one case a line::

    {"scene": "mixed", "text": "Line up the blocks.", "goals": [["line", [0, 1, 2, 3]]]}
    {"scene": "mixed", "text": "Put the block in a line.", "error": "ambiguous"}
    {"scene": "mixed", "text": "Stack the red and blue blocks.", "goals": [["tower", [0, 1]]], "any_order": true}

``scene`` names a file ``<scene>.json`` (``lgmcts.scene/1``) in the scenes folder. A case expects
either ``goals`` (compact goals, below) or a refusal (``error``: a word the refusal should contain,
reported but not required for the score). Compact goals:

* ``[pattern, [ids]]`` for line, circle, rectangle, tower (tower bottom to top) and keep;
* ``["spatial", [ids], [relations], anchor]`` where ``anchor`` is an id, or a list of ids of
  which any one will do (the ``anchors`` of the goal format).

Goals are compared by meaning, not by spelling: the order of goals does not matter; objects of
line, circle, rectangle and keep are sets; a tower is ordered (unless the case says
``"any_order": true``) and towers that chain (the top of one is the bottom of the next) are one
tower; a spatial goal over several objects is the same as one goal per object; several keep
goals are one; a goal whose single anchor is one of the expected ``anchors`` is correct (the
planner may choose any of them).

Outcomes: ``correct`` (the expected goals, or a refusal where one is expected), ``refused``
(a :class:`~lgmcts.errors.ParseError` where goals were expected: safe, but a miss) and
``silent_wrong`` (goals that mean something else, or goals where a refusal was expected: the
outcome a robot must never have).

>>> canonical_goals([["tower", [0, 1]], ["tower", [1, 2]], ["line", [3, 2]]])
(('line', (2, 3)), ('tower', (0, 1, 2)))
"""

from __future__ import annotations

import json
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from lgmcts.errors import BenchmarkError, LgmctsError, ParseError
from lgmcts.goals import Goal, GoalSet
from lgmcts.scene import load_scene

SET_PATTERNS_ORDERED = ("tower",)


def load_parse_cases(path: str | Path) -> list[dict]:
    """Read a case file (JSON Lines); raises :class:`BenchmarkError` naming the bad line."""
    p = Path(path)
    try:
        lines = p.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise BenchmarkError(f"cannot read case file {str(p)!r}: {exc}.", remedy="Check the path.") from None
    cases = []
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            case = json.loads(line)
        except json.JSONDecodeError as exc:
            raise BenchmarkError(f"{p}:{n}: not valid JSON ({exc.msg}).",
                                 remedy="Write one JSON object a line.") from None
        if not isinstance(case, dict) or not isinstance(case.get("scene"), str) or not isinstance(case.get("text"), str):
            raise BenchmarkError(f"{p}:{n}: a case needs string fields 'scene' and 'text'.",
                                 remedy='Write e.g. {"scene": "mixed", "text": "...", "goals": [["line", [0, 1]]]}.')
        if ("goals" in case) == ("error" in case):
            raise BenchmarkError(f"{p}:{n}: a case needs exactly one of 'goals' or 'error'.",
                                 remedy="Give the expected goals, or the expected refusal's key word.")
        if "goals" in case:
            try:
                canonical_goals(case["goals"])
            except (TypeError, ValueError, IndexError) as exc:
                raise BenchmarkError(f"{p}:{n}: cannot read the expected goals ({exc}).",
                                     remedy='Use compact goals such as ["spatial", [1], ["left"], 4].') from None
        cases.append(case)
    if not cases:
        raise BenchmarkError(f"case file {str(p)!r} has no cases.", remedy="Add one JSON object a line.")
    return cases


def load_case_scenes(folder: str | Path, names: Sequence[str]) -> dict:
    """Load ``<name>.json`` from ``folder`` for every scene name the cases use."""
    out = {}
    for name in sorted(set(names)):
        path = Path(folder) / f"{name}.json"
        if not path.is_file():
            raise BenchmarkError(f"the cases use scene {name!r} but {str(path)!r} does not exist.",
                                 remedy="Pass --scenes with the folder that holds one <scene>.json per scene.")
        out[name] = load_scene(path)
    return out


def _compact(goal) -> list:
    if isinstance(goal, Goal):
        if goal.pattern == "spatial":
            anchors = list(getattr(goal, "anchors", ()) or ()) or [goal.anchor]
            return ["spatial", list(goal.objects), list(goal.relation), anchors]
        return [goal.pattern, list(goal.objects)]
    return list(goal)


def canonical_goals(goals, *, any_order: bool = False) -> tuple:
    """The meaning of a goal list as a sorted tuple (see the module docstring for the rules)."""
    towers: list[list[int]] = []
    keep: set[int] = set()
    out: list[tuple] = []
    for g in goals:
        c = _compact(g)
        pattern, objects = str(c[0]), [int(o) for o in c[1]]
        if pattern == "spatial":
            anchor = c[3]
            anchors = tuple(sorted({int(a) for a in anchor})) if isinstance(anchor, (list, tuple)) else (int(anchor),)
            for o in objects:
                out.append(("spatial", o, tuple(sorted(c[2])), anchors))
        elif pattern == "keep":
            keep.update(objects)
        elif pattern in SET_PATTERNS_ORDERED:
            towers.append(objects)
        else:
            out.append((pattern, tuple(sorted(objects))))
    merged = True
    while merged:  # towers that chain are one tower
        merged = False
        for i, a in enumerate(towers):
            for j, b in enumerate(towers):
                if i != j and a[-1] == b[0]:
                    towers[i] = a + b[1:]
                    del towers[j]
                    merged = True
                    break
            if merged:
                break
    for t in towers:
        out.append(("tower", tuple(sorted(t)) if any_order else tuple(t)))
    if keep:
        out.append(("keep", tuple(sorted(keep))))
    return tuple(sorted(out, key=repr))


def goals_agree(got, want, *, any_order: bool = False) -> bool:
    """Whether parsed goals ``got`` mean the expected compact goals ``want``.

    A parsed spatial goal with one anchor agrees with an expected list of anchors that holds it.
    """
    g = canonical_goals(got, any_order=any_order)
    w = canonical_goals(want, any_order=any_order)
    if len(g) != len(w):
        return False
    for a, b in zip(g, w):
        if a == b:
            continue
        if a[0] == b[0] == "spatial" and a[:3] == b[:3] and set(a[3]) <= set(b[3]) and len(a[3]) >= 1:
            continue
        return False
    return True


@dataclass(frozen=True)
class ParseCaseResult:
    """The outcome of one case: ``correct``, ``refused``, ``silent_wrong`` or ``crashed``."""

    index: int
    scene: str
    text: str
    outcome: str
    got: tuple = ()
    message: str = ""
    seconds: float = 0.0

    @property
    def refusal(self) -> bool:
        """Whether the backend refused (a ParseError), rightly or not."""
        return self.outcome == "refused" or (self.outcome == "correct" and not self.got and bool(self.message))


@dataclass(frozen=True)
class ParseBenchResult:
    """Scores of a backend on a case file."""

    cases: tuple[ParseCaseResult, ...]

    def count(self, outcome: str) -> int:
        return sum(c.outcome == outcome for c in self.cases)

    @property
    def accuracy(self) -> float:
        return self.count("correct") / max(1, len(self.cases))

    @property
    def median_ms(self) -> float:
        return 1000.0 * statistics.median(c.seconds for c in self.cases) if self.cases else 0.0

    def summary(self) -> dict:
        return {"cases": len(self.cases), "correct": self.count("correct"), "accuracy": round(self.accuracy, 4),
                "silent_wrong": self.count("silent_wrong"), "refused_wrongly": self.count("refused"),
                "refusals": sum(c.refusal for c in self.cases),
                "crashed": self.count("crashed"), "median_ms": round(self.median_ms, 2)}


def score_parser(cases: Sequence[dict], scenes: dict, parse_fn: Callable) -> ParseBenchResult:
    """Run ``parse_fn(text, scene) -> result with .goals`` on every case and score it.

    Args:
        cases: cases from :func:`load_parse_cases`.
        scenes: scene name -> :class:`~lgmcts.scene.Scene`.
        parse_fn: the backend; a :class:`ParseError` is a refusal, any other
            :class:`LgmctsError` (e.g. an unreachable LLM) counts as ``crashed``.
    """
    out = []
    for k, case in enumerate(cases):
        scene = scenes[case["scene"]]
        t0 = time.perf_counter()
        try:
            r = parse_fn(case["text"], scene)
        except ParseError as exc:
            dt = time.perf_counter() - t0
            outcome = "correct" if "error" in case else "refused"
            out.append(ParseCaseResult(k, case["scene"], case["text"], outcome, (), str(exc) or "refused", dt))
            continue
        except LgmctsError as exc:
            out.append(ParseCaseResult(k, case["scene"], case["text"], "crashed", (), str(exc),
                                       time.perf_counter() - t0))
            continue
        dt = time.perf_counter() - t0
        goals = r.goals.goals if isinstance(r.goals, GoalSet) else tuple(r.goals)
        got = tuple(tuple(_compact(g)) for g in goals)
        ok = "goals" in case and goals_agree(goals, case["goals"], any_order=bool(case.get("any_order")))
        out.append(ParseCaseResult(k, case["scene"], case["text"], "correct" if ok else "silent_wrong", got, "", dt))
    return ParseBenchResult(tuple(out))
