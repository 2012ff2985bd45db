import numpy as np
import pytest

import lgmcts.patterns as P
from lgmcts.errors import GoalError
from lgmcts.goals import Goal, GoalSet
from lgmcts.patterns import CheckResult, PatternRegistry, PatternSpec, PriorContext
from lgmcts.patterns.registry import DEFAULT_REGISTRY
from lgmcts.scene.grid import Grid

from pattern_scenes import WS, scene_at


class Diagonal(PatternSpec):
    """A user pattern: centres with x - y constant (within 1 cm)."""

    name = "diagonal"
    key_phrases = ("diagonal", "along a diagonal")
    min_objects = 2

    def check(self, goal, scene):
        d = [scene.pose(i).x - scene.pose(i).y for i in goal.objects]
        spread = max(d) - min(d)
        return CheckResult(spread <= 0.01, "" if spread <= 0.01 else f"spread {spread:.3f} m", {})

    def density(self, ctx, grid):
        X, Y = grid.mesh
        return (np.abs(X - Y - 0.5) < 0.005).astype(float)


def test_builtins_are_registered_in_order():
    assert P.pattern_names()[:5] == ["line", "circle", "rectangle", "tower", "spatial"]
    for name in P.pattern_names()[:5]:
        spec = P.get_pattern(name)
        assert spec.name == name and name in DEFAULT_REGISTRY
        assert len(spec.key_phrases) >= 5 and all(isinstance(p, str) for p in spec.key_phrases)
    assert [P.get_pattern(n).min_objects for n in ("line", "circle", "rectangle", "tower")] == [2, 3, 4, 2]
    assert P.get_pattern("tower").ordered and P.get_pattern("tower").stacks
    assert P.get_pattern("spatial").anchored and not P.get_pattern("line").anchored
    assert {s.name for s in DEFAULT_REGISTRY} >= {"line", "circle", "rectangle", "tower", "spatial"}


def test_key_phrases_include_common_paraphrases():
    phrases = {n: set(P.get_pattern(n).key_phrases) for n in P.pattern_names()[:5]}
    assert {"line", "a row", "a column", "a straight line", "a queue"} <= phrases["line"]
    assert {"circle", "a ring", "round"} <= phrases["circle"]
    assert {"rectangle", "a square", "a box shape", "a frame"} <= phrases["rectangle"]
    assert {"tower", "a stack", "a pile", "on top of each other"} <= phrases["tower"]
    assert {"left of", "right of", "in front of", "behind"} <= phrases["spatial"]


def test_custom_pattern_registers_and_works_everywhere():
    reg = PatternRegistry()
    reg.register(Diagonal())
    assert reg.names() == ["diagonal"] and "diagonal" in reg and len(reg) == 1
    s = scene_at([(0.5, 0.0), (0.6, 0.1), (0.45, -0.05)])
    goals = GoalSet((Goal("diagonal", (0, 1, 2)),))
    P.validate_goals(goals, s, registry=reg)
    assert P.check_goals(goals, s, registry=reg).ok
    d = reg.get("diagonal").density(PriorContext(goals.goals[0], 0, (), s), Grid(WS))
    assert d.shape == Grid(WS).shape and d.sum() > 0


def test_duplicate_registration_is_an_error_unless_replace():
    reg = PatternRegistry((Diagonal(),))
    with pytest.raises(GoalError, match="pattern 'diagonal' is already registered") as exc:
        reg.register(Diagonal())
    assert "replace=True" in exc.value.remedy
    other = Diagonal()
    reg.register(other, replace=True)
    assert reg.get("diagonal") is other


def test_unknown_pattern_lists_known_names_with_a_remedy():
    with pytest.raises(GoalError) as exc:
        P.get_pattern("zigzag")
    assert "unknown pattern 'zigzag'" in exc.value.message
    assert "line, circle, rectangle, tower, spatial" in exc.value.message
    assert "register_pattern" in exc.value.remedy


def test_malformed_specs_are_rejected():
    reg = PatternRegistry()
    with pytest.raises(GoalError, match="not an instance"):
        reg.register(Diagonal)
    with pytest.raises(GoalError, match="not a PatternSpec"):
        reg.register(object())

    class NoPhrases(Diagonal):
        name = "nophrases"
        key_phrases = ()

    class BadName(Diagonal):
        name = "Bad Name"

    with pytest.raises(GoalError, match="key_phrases"):
        reg.register(NoPhrases())
    with pytest.raises(GoalError, match="lower-case identifier"):
        reg.register(BadName())


def test_default_registry_functions_round_trip():
    spec = Diagonal()
    P.register_pattern(spec)
    try:
        assert P.get_pattern("diagonal") is spec and "diagonal" in P.pattern_names()
        with pytest.raises(GoalError):
            P.register_pattern(Diagonal())
    finally:
        DEFAULT_REGISTRY.unregister("diagonal")
    assert "diagonal" not in P.pattern_names()
