"""The runnable examples in the language modules' docstrings."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["lgmcts.language", "lgmcts.language.base", "lgmcts.language.grounding", "lgmcts.language.lexicon",
           "lgmcts.language.offline", "lgmcts.language.priors_db", "lgmcts.language.prompt",
           "lgmcts.language.spans", "lgmcts.language.colloquial", "lgmcts.language.recall",
           "lgmcts.language.towers", "lgmcts.language.typos", "lgmcts.cli.parse",
           "lgmcts.language.wordbook", "lgmcts.language.compounds", "lgmcts.language.mentions",
           "lgmcts.language.anaphora", "lgmcts.language.relational", "lgmcts.language.taxonomy"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.failed == 0
