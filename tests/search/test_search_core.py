"""The domain-free MCTS core on toy problems with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lgmcts.search import (
    EXHAUSTED,
    SearchConfig,
    Transition,
    Tree,
    run_search,
    select_ucb,
    ucb_score,
    widening_allowance,
)


class SortBySwaps:
    """Sort a permutation by random adjacent swaps. Action: index i (swap i, i+1)."""

    def __init__(self, n: int, width: int = 4):
        self.n, self._width = n, width

    def sample(self, s, rng):
        i = int(rng.integers(0, self.n - 1))
        t = list(s)
        t[i], t[i + 1] = t[i + 1], t[i]
        return Transition(i, tuple(t))

    def reward(self, s):
        return sum(a == b for a, b in zip(s, sorted(s))) / self.n

    def is_solved(self, s):
        return list(s) == sorted(s)

    def width(self, s):
        return self._width

    def key(self, s):
        return s


def replay_swaps(s, actions):
    t = list(s)
    for i in actions:
        t[i], t[i + 1] = t[i + 1], t[i]
    return tuple(t)


class DeadEnds:
    """A tree of depth 3 and branching 2 with no solution anywhere: must end early."""

    def __init__(self):
        self.calls = 0

    def sample(self, s, rng):
        self.calls += 1
        depth, _ = s
        if depth >= 3:
            return EXHAUSTED
        return Transition(int(rng.integers(1 << 30)), (depth + 1, int(rng.integers(1 << 30))))

    def reward(self, s):
        return s[0] / 4

    def is_solved(self, s):
        return False

    def width(self, s):
        return 2

    def key(self, s):
        return s


class Counter:
    """Reach ``target`` from 0 by steps from ``steps``; overshooting fails. Shortest: few big steps."""

    def __init__(self, target=10, steps=(1, 2, 5), width=6, noop_every=0):
        self.target, self.steps, self._width, self.noop_every = target, steps, width, noop_every
        self.calls = 0

    def sample(self, s, rng):
        self.calls += 1
        if self.noop_every and self.calls % self.noop_every == 0:
            return Transition(0, s)  # a "stay" action that changes nothing
        step = self.steps[int(rng.integers(len(self.steps)))]
        if s + step > self.target:
            return None
        return Transition(step, s + step)

    def reward(self, s):
        return s / self.target

    def is_solved(self, s):
        return s == self.target

    def width(self, s):
        return self._width

    def key(self, s):
        return s


def test_ucb_uses_natural_log():
    # mean 0.5, bonus sqrt(ln(100) / 4) with the natural log
    assert ucb_score(value_sum=2.0, visits=4, parent_visits=100, c=1.0) == pytest.approx(
        0.5 + math.sqrt(math.log(100) / 4))
    assert ucb_score(value_sum=0.0, visits=0, parent_visits=3, c=1.0) == math.inf


def test_select_ucb_skips_dead_and_prefers_oldest_on_ties():
    tree = Tree()
    root = tree.add(-1, None, "r", "r", 0.0)
    a = tree.add(root, "a", "a", "a", 0.5)
    b = tree.add(root, "b", "b", "b", 0.5)
    for ch in (a, b):
        tree.backpropagate(ch, 0.5)
    assert select_ucb(tree, root, 1.0) == a
    tree.mark_dead(a)
    assert select_ucb(tree, root, 1.0) == b
    assert not tree.dead[root]  # the root can still widen


def test_widening_allowance_grows_with_visits_and_respects_width():
    assert widening_allowance(0, 5, 1.0, 0.5) == 1
    assert widening_allowance(3, 5, 1.0, 0.5) == 1
    assert widening_allowance(9, 5, 1.0, 0.5) == 3
    assert widening_allowance(10_000, 5, 1.0, 0.5) == 5
    assert widening_allowance(3, 10, 1.0, 1.0) == 3  # alpha 1: expand-all-first


def test_sorting_puzzle_solution_replays_to_sorted():
    start = (3, 1, 4, 0, 2)
    res = run_search(SortBySwaps(5), start, SearchConfig(max_iter=5_000), np.random.default_rng(1))
    assert res.status == "solved"
    assert replay_swaps(start, res.actions) == (0, 1, 2, 3, 4)
    assert res.states[0] == start and res.states[-1] == (0, 1, 2, 3, 4)
    assert len(res.states) == len(res.actions) + 1
    assert res.best_reward == 1.0 and res.iterations < 5_000


def test_already_solved_root_gives_empty_plan():
    res = run_search(SortBySwaps(3), (0, 1, 2), SearchConfig(), np.random.default_rng(0))
    assert res.status == "solved" and res.actions == () and res.iterations == 0


def test_dead_end_problem_terminates_early():
    prob = DeadEnds()
    res = run_search(prob, (0, 0), SearchConfig(max_iter=10_000), np.random.default_rng(0))
    assert res.status == "exhausted"
    # 1 + 2 + 4 + 8 nodes at most, each needing a handful of samples
    assert res.nodes <= 15
    assert res.iterations < 100
    assert res.best_reward == 0.75 and len(res.best_actions) == 3  # the deepest partial path


def test_always_failing_sampler_dies_after_dead_after_attempts():
    class Never(Counter):
        def sample(self, s, rng):
            return None

    res = run_search(Never(), 0, SearchConfig(dead_after=5), np.random.default_rng(0))
    assert res.status == "exhausted" and res.iterations == 5 and res.nodes == 1


def test_budget_status_when_search_cannot_prove_anything():
    class Endless(Counter):
        def is_solved(self, s):
            return False

        def sample(self, s, rng):
            return Transition(1, s + float(rng.random()))  # always new, never solved

    res = run_search(Endless(), 0.0, SearchConfig(max_iter=200), np.random.default_rng(0))
    assert res.status == "budget" and res.iterations == 200 and res.actions == ()
    assert len(res.best_actions) >= 1


def test_noop_children_are_pruned():
    prob = Counter(noop_every=2)
    res = run_search(prob, 0, SearchConfig(max_iter=3_000, refine=True, refine_iter=500), np.random.default_rng(3))
    assert res.status == "solved"
    assert all(a != 0 for a in res.actions)
    assert sum(res.actions) == 10


def test_tree_never_holds_noop_or_duplicate_children():
    captured = {}

    def grab(tree_select):
        def sel(tree, node, c):
            captured["tree"] = tree
            return tree_select(tree, node, c)
        return sel

    run_search(Counter(noop_every=3), 0, SearchConfig(max_iter=400), np.random.default_rng(5), select=grab(select_ucb))
    tree = captured["tree"]
    for n in range(len(tree)):
        keys = [tree.key[c] for c in tree.children[n]]
        assert len(keys) == len(set(keys))
        assert tree.key[n] not in keys
        assert tree.live_children[n] == sum(not tree.dead[c] for c in tree.children[n])


def test_progressive_widening_bounds_live_children():
    captured = {}

    def sel(tree, node, c):
        captured["tree"] = tree
        return select_ucb(tree, node, c)

    cfg = SearchConfig(max_iter=300, pw_c=1.0, pw_alpha=0.5)
    run_search(SortBySwaps(7, width=6), (6, 5, 4, 3, 2, 1, 0), cfg, np.random.default_rng(2), select=sel)
    tree = captured["tree"]
    assert len(tree) > 20
    for n in range(len(tree)):
        assert tree.live_children[n] <= widening_allowance(tree.visits[n], 6, 1.0, 0.5)
        assert len(tree.children[n]) <= 6


def test_refine_finds_a_shorter_plan():
    first = run_search(Counter(), 0, SearchConfig(max_iter=5_000), np.random.default_rng(0))
    refined = run_search(Counter(), 0, SearchConfig(max_iter=5_000, refine=True, refine_iter=3_000),
                         np.random.default_rng(0))
    assert first.status == refined.status == "solved"
    assert sum(refined.actions) == 10
    assert len(refined.actions) <= len(first.actions)
    assert len(refined.actions) == 2  # 5 + 5 is the unique shortest
    assert refined.first_solution_iter == first.iterations


def test_max_depth_makes_too_long_tasks_exhausted():
    res = run_search(Counter(target=10, steps=(1,)), 0, SearchConfig(max_depth=5), np.random.default_rng(0))
    assert res.status == "exhausted"
    assert len(res.best_actions) == 5


def test_same_seed_same_result_different_seed_differs():
    start = (3, 1, 4, 0, 2)
    runs = [run_search(SortBySwaps(5), start, SearchConfig(max_iter=5_000), np.random.default_rng(s))
            for s in (11, 11, 12)]
    assert runs[0].status == "solved"
    assert runs[0].actions == runs[1].actions
    assert (runs[0].iterations, runs[0].nodes) == (runs[1].iterations, runs[1].nodes)
    assert runs[0].actions != runs[2].actions


def test_config_rejects_nonsense():
    with pytest.raises(ValueError):
        SearchConfig(dead_after=0)
    with pytest.raises(ValueError):
        SearchConfig(pw_alpha=2.0)
    with pytest.raises(TypeError):
        SearchConfig(100)  # keyword-only
