"""The suite registry: suite ids to :class:`~lgmcts.bench.suite.SuiteSpec` factories.

This module imports the built-in generators and registers them; the generators import only
the value types of :mod:`lgmcts.bench.suite`, so neither imports the other. A new suite is a
module with a ``suite_spec() -> SuiteSpec`` factory, added to ``BUILTIN`` here or registered
by its user with :func:`register_suite`.

>>> get_suite("elgr-v1").size
1600
>>> "clutter-v1" in suite_ids()
True
"""

from __future__ import annotations

from typing import Callable

from lgmcts.bench import clutter, elgr, elgr_v2, structformer
from lgmcts.bench.suite import SuiteSpec
from lgmcts.errors import BenchmarkError

BUILTIN = (elgr, elgr_v2, structformer, clutter)  # modules with SUITE_ID and suite_spec()
_SUITES: dict[str, Callable[[], SuiteSpec]] = {m.SUITE_ID: m.suite_spec for m in BUILTIN}


def register_suite(suite_id: str, factory: Callable[[], SuiteSpec]) -> None:
    """Register a suite under ``suite_id`` (``factory()`` is called each time the suite is asked for)."""
    _SUITES[suite_id] = factory


def suite_ids() -> list[str]:
    """The registered suite ids, sorted."""
    return sorted(_SUITES)


def get_suite(suite_id: str) -> SuiteSpec:
    """The suite with id ``suite_id``; raises :class:`BenchmarkError` if unknown."""
    if suite_id not in _SUITES:
        raise BenchmarkError(f"unknown benchmark suite {suite_id!r}.",
                             remedy=f"Use one of {sorted(_SUITES)}.")
    return _SUITES[suite_id]()
