"""Contracts of the domain-free search: the problem protocol, the configuration, the result.

The search knows nothing of scenes. A domain plugs in as a :class:`SearchProblem`: five small
functions over opaque, immutable states. The search owns the random generator and passes it
to the only stochastic hook, :meth:`SearchProblem.sample`.

>>> from lgmcts.search import SearchConfig
>>> SearchConfig(max_iter=50).ucb_c
1.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Generic, Hashable, Literal, Protocol, TypeVar

import numpy as np

from lgmcts.errors import ConfigError

S = TypeVar("S")  # state: immutable, shared between nodes
A = TypeVar("A")  # action: immutable value describing one transition


class _Exhausted:
    """Sentinel type of :data:`EXHAUSTED`."""

    _instance = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "EXHAUSTED"


EXHAUSTED = _Exhausted()
"""Returned by :meth:`SearchProblem.sample` when the state provably has no successor at all."""


@dataclass(frozen=True)
class Transition(Generic[A, S]):
    """One sampled edge of the tree: ``action`` applied to the parent gives ``state``."""

    action: A
    state: S


class SearchProblem(Protocol[S, A]):
    """What a domain provides. All methods must be deterministic except ``sample``.

    ``sample(state, rng)``
        Draw one successor of ``state``, consuming randomness only from ``rng``. Returns a
        :class:`Transition`, ``None`` when this attempt failed (the search may try again), or
        :data:`EXHAUSTED` when no attempt can ever succeed (the node becomes a dead end).
    ``reward(state)``
        Progress in ``[0, 1]`` (1: solved). Back-propagated as the value of a new node.
    ``is_solved(state)``
        The state satisfies the whole task; the path to it is a solution.
    ``width(state)``
        Most children worth sampling from ``state`` (e.g. K per goal that can be worked on);
        0 means the state has no successors.
    ``key(state)``
        A hashable identity of the state; a child whose key equals its parent's or an
        ancestor's changes nothing and is pruned (no "stay" nodes, no cycles).
    """

    def sample(self, state: S, rng: np.random.Generator) -> "Transition[A, S] | None | _Exhausted": ...

    def reward(self, state: S) -> float: ...

    def is_solved(self, state: S) -> bool: ...

    def width(self, state: S) -> int: ...

    def key(self, state: S) -> Hashable: ...


@dataclass(frozen=True, kw_only=True)
class SearchConfig:
    """Budget and knobs of the search.

    Attributes:
        max_iter: iterations (descents from the root) before giving up; the paper uses 10,000.
        time_budget_s: wall-clock cap (s) on the whole search, or None. A run that stops on
            time is not reproducible; leave None when determinism matters.
        ucb_c: exploration constant C of UCB (paper eq. 1), for rewards in [0, 1].
        pw_c, pw_alpha: progressive widening: a node visited ``n`` times may hold up to
            ``max(1, floor(pw_c * n ** pw_alpha))`` live children (bounded by ``width``).
        dead_after: consecutive failed samples after which a node stops widening; a node
            that cannot widen and has no live child is a dead end.
        max_depth: actions per path at most (None: unbounded). Nodes this deep never widen.
        refine: after the first solution keep searching for a strictly shorter one.
        refine_iter: extra iterations allowed after the first solution when refining.
        refine_time_s: extra wall-clock (s) allowed after the first solution, or None.
    """

    max_iter: int = 10_000
    time_budget_s: float | None = None
    ucb_c: float = 1.0
    pw_c: float = 1.0
    pw_alpha: float = 0.5
    dead_after: int = 8
    max_depth: int | None = None
    refine: bool = False
    refine_iter: int = 2_000
    refine_time_s: float | None = None

    def __post_init__(self) -> None:
        if self.max_iter < 0 or self.refine_iter < 0:
            raise ConfigError(f"max_iter and refine_iter must be >= 0, got {self.max_iter} and {self.refine_iter}.",
                              remedy="Pass a non-negative iteration count (0 disables that phase).")
        if self.dead_after < 1:
            raise ConfigError(f"dead_after must be >= 1, got {self.dead_after}.",
                              remedy="Pass the number of failed expansions after which a node is dead (default 8).")
        if self.pw_c <= 0 or not 0 <= self.pw_alpha <= 1:
            raise ConfigError(f"pw_c must be > 0 and pw_alpha in [0, 1], got pw_c={self.pw_c} and "
                              f"pw_alpha={self.pw_alpha}.", remedy="Use the defaults pw_c=1.0, pw_alpha=0.5.")


SearchStatus = Literal["solved", "exhausted", "budget"]


@dataclass(frozen=True)
class SearchResult(Generic[S, A]):
    """Outcome of :func:`lgmcts.search.run_search`.

    Attributes:
        status: ``solved`` (a path to a solved state), ``exhausted`` (every branch is a dead
            end: the search proved it cannot continue), ``budget`` (iterations or time ran out).
        actions: the solution path's actions in order (empty unless solved).
        states: the states along the solution path, root first (``len(actions) + 1``).
        best_actions, best_states: the path to the most rewarding node reached (the solution
            when solved); for an unsolved search, the best partial plan.
        best_reward: reward of that node, in [0, 1].
        iterations: descents performed; nodes: tree size; time_s: wall time (s).
        first_solution_iter: iteration at which the first solution appeared, or None.
        solutions: number of solutions found (more than one only when refining).
    """

    status: SearchStatus
    actions: tuple[Any, ...]
    states: tuple[Any, ...]
    best_actions: tuple[Any, ...]
    best_states: tuple[Any, ...]
    best_reward: float
    iterations: int
    nodes: int
    time_s: float
    first_solution_iter: int | None = None
    solutions: int = 0

    @property
    def solved(self) -> bool:
        return self.status == "solved"
