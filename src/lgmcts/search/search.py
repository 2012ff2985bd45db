"""The generic MCTS loop: selection, widening (expansion + the domain's simulation), back-up.

One *iteration* is one descent from the root:

1. At each node, if progressive widening allows another live child, ask the domain for one
   sample. A new child is created, its reward is back-propagated, and the iteration ends.
   A failed sample counts against the node (``dead_after`` consecutive failures: the node
   stops widening); a sample whose state repeats the node's, an ancestor's or a sibling's is
   a no-op (no "stay" nodes) and is pruned the same way.
2. Otherwise descend to the live child of highest UCB (natural log, rewards in [0, 1]).
3. A node that can no longer widen and has no live child is dead; deadness propagates up.
   A dead root ends the search early with status ``exhausted``.

The first solved state ends the search (the paper's behaviour) unless ``config.refine``:
then the search continues for ``refine_iter`` more iterations (or ``refine_time_s``),
pruning every node that can no longer lead to a strictly shorter solution.

Determinism: the only randomness is ``rng``, consumed by ``problem.sample`` in a fixed
order; ties in selection go to the oldest child. Same problem, config and seed, same result
(unless a time budget cuts the run short).

>>> import numpy as np
>>> from lgmcts.search import SearchConfig, Transition, run_search
>>> class Count:  # reach 3 by steps of +1
...     def sample(self, s, rng): return Transition(+1, s + 1)
...     def reward(self, s): return s / 3
...     def is_solved(self, s): return s == 3
...     def width(self, s): return 1
...     def key(self, s): return s
>>> run_search(Count(), 0, SearchConfig(max_iter=10), np.random.default_rng(0)).actions
(1, 1, 1)
"""

from __future__ import annotations

import time
from typing import Any, Callable

import numpy as np

from lgmcts.search.base import EXHAUSTED, SearchConfig, SearchProblem, SearchResult
from lgmcts.search.selection import select_ucb, widening_allowance
from lgmcts.search.tree import Tree

ProgressFn = Callable[[int, int, float], None]  # (iteration, nodes, best_reward)
PROGRESS_EVERY = 64  # iterations between progress callbacks


def run_search(
    problem: SearchProblem,
    root_state: Any,
    config: SearchConfig,
    rng: np.random.Generator,
    *,
    select: Callable[[Tree, int, float], int] = select_ucb,
    progress: ProgressFn | None = None,
) -> SearchResult:
    """Search from ``root_state`` for a path to a solved state.

    Args:
        problem: the domain (see :class:`~lgmcts.search.base.SearchProblem`).
        root_state: the start state.
        config: budget and knobs.
        rng: the only source of randomness, consumed by ``problem.sample``.
        select: child selection rule (default UCB, paper eq. 1).
        progress: called every ``PROGRESS_EVERY`` iterations with (iteration, nodes, best reward).

    Returns:
        A :class:`SearchResult`; its ``actions`` replay ``root_state`` into a solved state when
        ``status == "solved"``.
    """
    t0 = time.perf_counter()
    tree = Tree()
    root = tree.add(-1, None, root_state, problem.key(root_state), problem.reward(root_state))
    widths: list[int] = []

    def width_of(n: int) -> int:
        while len(widths) <= n:
            widths.append(-1)
        if widths[n] < 0:
            widths[n] = max(0, int(problem.width(tree.state[n])))
        return widths[n]

    if problem.is_solved(root_state):
        return _result(tree, "solved", root, root, 0, t0, 0, 1)

    best = root
    solution: int | None = None
    first_iter: int | None = None
    n_solutions = 0
    it = 0
    stop_iter = config.max_iter
    deadline = None if config.time_budget_s is None else t0 + config.time_budget_s

    while it < stop_iter and not tree.dead[root]:
        if deadline is not None and time.perf_counter() >= deadline:
            break
        it += 1
        if progress is not None and it % PROGRESS_EVERY == 0:
            progress(it, len(tree), tree.reward[best])
        best_len = None if solution is None else tree.depth[solution]
        node = root
        while True:
            depth = tree.depth[node]
            if best_len is not None and depth + 1 >= best_len:
                tree.mark_dead(node)  # nothing below can beat the incumbent
                break
            if not tree.exhausted[node]:
                w = width_of(node)
                if len(tree.children[node]) >= w or (config.max_depth is not None and depth >= config.max_depth):
                    tree.exhausted[node] = True
            if not tree.exhausted[node] and tree.live_children[node] < widening_allowance(
                    tree.visits[node], width_of(node), config.pw_c, config.pw_alpha):
                out = problem.sample(tree.state[node], rng)
                if out is EXHAUSTED:
                    tree.exhausted[node] = True
                elif out is not None:
                    key = problem.key(out.state)
                    if not tree.is_repeat(node, key):
                        child = tree.add(node, out.action, out.state, key, problem.reward(out.state))
                        tree.failures[node] = 0
                        tree.backpropagate(child, tree.reward[child])
                        if _better(tree, child, best):
                            best = child
                        if problem.is_solved(out.state):
                            n_solutions += 1
                            if solution is None or tree.depth[child] < tree.depth[solution]:
                                solution = child
                            if first_iter is None:
                                first_iter = it
                                stop_iter = it + config.refine_iter if config.refine else it
                                if config.refine and config.refine_time_s is not None:
                                    refine_deadline = time.perf_counter() + config.refine_time_s
                                    deadline = refine_deadline if deadline is None else min(deadline, refine_deadline)
                            tree.mark_dead(child)  # a solution is a leaf
                        break
                    out = None  # a no-op, a cycle or a duplicate: prune like a failure
                if out is None:
                    tree.failures[node] += 1
                    if tree.failures[node] >= config.dead_after:
                        tree.exhausted[node] = True
                if tree.live_children[node] == 0:
                    if tree.exhausted[node]:
                        tree.mark_dead(node)
                    break  # a failed attempt with nowhere to go: retry next iteration
            elif tree.live_children[node] == 0:
                tree.exhausted[node] = True
                tree.mark_dead(node)
                break
            node = select(tree, node, config.ucb_c)

    if solution is not None:
        return _result(tree, "solved", solution, solution, it, t0, first_iter, n_solutions)
    status = "exhausted" if tree.dead[root] else "budget"
    return _result(tree, status, None, best, it, t0, None, 0)


def _better(tree: Tree, a: int, b: int) -> bool:
    """Is node ``a`` a better partial result than ``b``: more reward, then shallower."""
    ra, rb = tree.reward[a], tree.reward[b]
    return ra > rb or (ra == rb and tree.depth[a] < tree.depth[b])


def _result(tree: Tree, status: str, solution: int | None, best: int, it: int, t0: float,
            first_iter: int | None, n_solutions: int) -> SearchResult:
    actions, states = tree.path(solution) if solution is not None else ((), ())
    best_actions, best_states = tree.path(best)
    return SearchResult(
        status=status, actions=actions, states=states, best_actions=best_actions, best_states=best_states,
        best_reward=tree.reward[best], iterations=it, nodes=len(tree), time_s=time.perf_counter() - t0,
        first_solution_iter=first_iter, solutions=n_solutions,
    )
