"""The search tree as plain data: parallel lists indexed by node id (root = 0).

Nodes are never removed; a dead end is flagged instead. The tree is the search's private
working memory (mutable), while the states it stores are the domain's immutable values.

Invariants:
    * ``parent[0] == -1`` and ``parent[n] < n`` for every other node.
    * ``visits[n] >= 1`` for every node except possibly the root; ``value_sum[n] / visits[n]``
      is the mean back-propagated reward, in [0, 1].
    * ``live_children[n]`` counts the children of ``n`` that are not dead.
    * a node is dead only when it cannot widen (``exhausted``) and has no live child.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Hashable


@dataclass
class Tree:
    """Parallel arrays describing every node; see the module invariants."""

    parent: list[int] = field(default_factory=list)
    action: list[Any] = field(default_factory=list)
    state: list[Any] = field(default_factory=list)
    key: list[Hashable] = field(default_factory=list)
    depth: list[int] = field(default_factory=list)
    reward: list[float] = field(default_factory=list)
    visits: list[int] = field(default_factory=list)
    value_sum: list[float] = field(default_factory=list)
    children: list[list[int]] = field(default_factory=list)
    live_children: list[int] = field(default_factory=list)
    failures: list[int] = field(default_factory=list)
    exhausted: list[bool] = field(default_factory=list)
    dead: list[bool] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.parent)

    def add(self, parent: int, action: Any, state: Any, key: Hashable, reward: float) -> int:
        """Append a node (unvisited) under ``parent`` (-1 for the root); returns its id."""
        nid = len(self.parent)
        self.parent.append(parent)
        self.action.append(action)
        self.state.append(state)
        self.key.append(key)
        self.depth.append(0 if parent < 0 else self.depth[parent] + 1)
        self.reward.append(float(reward))
        self.visits.append(0)
        self.value_sum.append(0.0)
        self.children.append([])
        self.live_children.append(0)
        self.failures.append(0)
        self.exhausted.append(False)
        self.dead.append(False)
        if parent >= 0:
            self.children[parent].append(nid)
            self.live_children[parent] += 1
        return nid

    def backpropagate(self, node: int, value: float) -> None:
        """Add one visit with ``value`` to ``node`` and each of its ancestors."""
        while node >= 0:
            self.visits[node] += 1
            self.value_sum[node] += value
            node = self.parent[node]

    def mark_dead(self, node: int) -> None:
        """Flag ``node`` dead and propagate to ancestors that thereby become dead ends."""
        while node >= 0 and not self.dead[node]:
            self.dead[node] = True
            self.exhausted[node] = True
            p = self.parent[node]
            if p < 0:
                return
            self.live_children[p] -= 1
            if self.live_children[p] > 0 or not self.exhausted[p]:
                return
            node = p

    def ancestors(self, node: int) -> list[int]:
        """``node`` and its ancestors, nearest first."""
        out = []
        while node >= 0:
            out.append(node)
            node = self.parent[node]
        return out

    def path(self, node: int) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
        """``(actions, states)`` from the root to ``node``; states include the root's."""
        chain = self.ancestors(node)[::-1]
        return tuple(self.action[n] for n in chain[1:]), tuple(self.state[n] for n in chain)

    def is_repeat(self, node: int, key: Hashable) -> bool:
        """True when a new child of ``node`` with state identity ``key`` would change nothing.

        That is, ``key`` is the key of ``node`` itself (a "stay" no-op), of an ancestor (a
        cycle), or of an existing child (a duplicate sibling).
        """
        if any(self.key[ch] == key for ch in self.children[node]):
            return True
        while node >= 0:
            if self.key[node] == key:
                return True
            node = self.parent[node]
        return False
