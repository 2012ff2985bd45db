"""Mutated JSON documents for the fuzz and format tests (hypothesis strategies).

Importable from every test folder (``tests/`` holds the top-level conftest, so pytest puts it on
``sys.path``).
"""

from __future__ import annotations

import copy
from collections.abc import Iterator, Sequence

from hypothesis import strategies as st


def json_paths(doc, prefix: tuple = ()) -> Iterator[tuple]:
    """Every path (tuple of keys and indices) into a JSON document, the root's ``()`` first."""
    yield prefix
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from json_paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from json_paths(v, prefix + (i,))


@st.composite
def mutated(draw, base: dict, *, weird: Sequence, extra_keys: Sequence[str], values: st.SearchStrategy,
            max_mutations: int = 2) -> dict:
    """``base`` with one to ``max_mutations`` mutations: a value replaced (from ``values``), a key or
    item deleted, or an extra key (one of ``extra_keys``) or list item (one of ``weird``)."""
    doc = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, max_mutations))):
        paths = [p for p in json_paths(doc) if p]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        kind = draw(st.sampled_from(["replace", "replace", "replace", "delete", "extra"]))
        if kind == "replace":
            parent[path[-1]] = copy.deepcopy(draw(values))
        elif kind == "delete":
            if isinstance(parent, dict):
                del parent[path[-1]]
            else:
                parent.pop(path[-1])
        elif isinstance(parent, dict):
            parent[draw(st.sampled_from(list(extra_keys)))] = copy.deepcopy(draw(st.sampled_from(weird)))
        else:
            parent.append(copy.deepcopy(draw(st.sampled_from(weird))))
    return doc
