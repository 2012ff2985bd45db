"""The domain-free MCTS core: contracts, tree, selection, search loop.

A domain implements :class:`SearchProblem` (sample / reward / is_solved / width / key) and
calls :func:`run_search`; the core knows nothing of scenes or goals.
"""

from lgmcts.search.base import EXHAUSTED, SearchConfig, SearchProblem, SearchResult, Transition
from lgmcts.search.search import run_search
from lgmcts.search.selection import select_greedy, select_ucb, ucb_score, widening_allowance
from lgmcts.search.tree import Tree

__all__ = [
    "EXHAUSTED", "SearchConfig", "SearchProblem", "SearchResult", "Transition", "Tree", "run_search",
    "select_greedy", "select_ucb", "ucb_score", "widening_allowance",
]
