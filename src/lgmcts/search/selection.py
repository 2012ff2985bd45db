"""Swappable pieces of the search: child selection (UCB) and progressive widening.

A selection function has the signature ``select(tree, node, c) -> child id`` and only ever
returns a live child; a widening function ``allowance(visits, width, pw_c, pw_alpha) -> int``
says how many live children a node may hold.

UCB is paper eq. 1 with the natural logarithm (the authors' code used log10, which
under-explores by a factor of sqrt(ln 10)):

    UCB(s, a) = w(f(s,a)) / n(f(s,a)) + C * sqrt( ln n(s) / n(f(s,a)) )

>>> round(ucb_score(value_sum=1.0, visits=2, parent_visits=10, c=1.0), 4)
1.573
"""

from __future__ import annotations

import math

from lgmcts.search.tree import Tree


def ucb_score(*, value_sum: float, visits: int, parent_visits: int, c: float) -> float:
    """UCB of a child with ``visits >= 1``; rewards are assumed in [0, 1]."""
    if visits <= 0:
        return math.inf
    exploit = value_sum / visits
    return exploit + c * math.sqrt(math.log(max(parent_visits, 1)) / visits)


def select_ucb(tree: Tree, node: int, c: float) -> int:
    """The live child of ``node`` with the highest UCB; ties go to the oldest child.

    Raises:
        ValueError: ``node`` has no live child (callers check ``live_children`` first).
    """
    best, best_score = -1, -math.inf
    n_parent = tree.visits[node]
    log_n = math.log(max(n_parent, 1))
    for ch in tree.children[node]:
        if tree.dead[ch]:
            continue
        v = tree.visits[ch]
        score = math.inf if v <= 0 else tree.value_sum[ch] / v + c * math.sqrt(log_n / v)
        if score > best_score:
            best, best_score = ch, score
    if best < 0:
        raise ValueError(f"node {node} has no live child to select")
    return best


def select_greedy(tree: Tree, node: int, c: float) -> int:
    """The live child with the highest mean value (pure exploitation; ``c`` ignored)."""
    return select_ucb(tree, node, 0.0)


def widening_allowance(visits: int, width: int, pw_c: float, pw_alpha: float) -> int:
    """Live children a node visited ``visits`` times may hold: ``floor(pw_c * n^alpha)``.

    At least 1, at most ``width``. With the defaults (``pw_c = 1``, ``alpha = 1/2``) the k-th
    child needs k^2 visits, so a promising branch is followed deep before its ancestors
    widen. With ``pw_alpha = 1`` and ``pw_c >= 1`` this degenerates to expanding every child
    before going deeper, as the authors' code does.

    >>> [widening_allowance(n, 10, 1.0, 0.5) for n in (0, 1, 3, 4, 9, 100, 10_000)]
    [1, 1, 1, 2, 3, 10, 10]
    """
    allowed = max(1, math.floor(pw_c * max(visits, 0) ** pw_alpha + 1e-9))
    return min(allowed, width)
