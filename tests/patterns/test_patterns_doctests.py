import doctest
import importlib

import pytest

MODULES = ["lgmcts.patterns", "lgmcts.patterns.fitting", "lgmcts.patterns.line", "lgmcts.patterns.registry",
           "lgmcts.patterns.success", "lgmcts.patterns.spatial", "lgmcts.patterns.rectangle",
           "lgmcts.patterns.rectangle_polish"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.attempted > 0 and result.failed == 0
