"""The pattern registry: how every other package looks patterns up by name.

A module-level default registry holds the built-ins (line, circle, rectangle, tower,
spatial), registered when :mod:`lgmcts.patterns` is imported. A user pattern is a
:class:`~lgmcts.patterns.base.PatternSpec` instance registered the same way; its
``key_phrases`` then key it in the language package's prior database like the built-ins.

>>> from lgmcts.patterns import LinePattern, PatternRegistry
>>> reg = PatternRegistry()
>>> reg.register(LinePattern())
>>> reg.names(), "line" in reg
(['line'], True)
"""

from __future__ import annotations

import re
from typing import Iterator

from lgmcts.errors import GoalError
from lgmcts.patterns.base import PatternSpec

_NAME_RE = re.compile(r"^[a-z][a-z0-9_\-]*$")


class PatternRegistry:
    """Patterns by name, in registration order."""

    def __init__(self, specs: tuple[PatternSpec, ...] = ()) -> None:
        self._specs: dict[str, PatternSpec] = {}
        for spec in specs:
            self.register(spec)

    def register(self, spec: PatternSpec, *, replace: bool = False) -> None:
        """Add ``spec`` under ``spec.name``.

        Raises:
            GoalError: the spec is not a PatternSpec instance, its name or key phrases are
                malformed, or the name is taken and ``replace`` is False.
        """
        if isinstance(spec, type):
            raise GoalError(f"register_pattern got the class {spec.__name__}, not an instance.",
                            remedy=f"Register an instance: register_pattern({spec.__name__}()).")
        if not isinstance(spec, PatternSpec):
            raise GoalError(f"register_pattern got {type(spec).__name__}, not a PatternSpec.",
                            remedy="Subclass lgmcts.patterns.PatternSpec and register an instance of it.")
        name = spec.name
        if not isinstance(name, str) or not _NAME_RE.match(name):
            raise GoalError(f"pattern name {name!r} is not a lower-case identifier.",
                            remedy="Set the class attribute `name`, e.g. name = \"zigzag\".")
        phrases = spec.key_phrases
        if (not isinstance(phrases, tuple) or not phrases
                or not all(isinstance(p, str) and p.strip() for p in phrases)):
            raise GoalError(f"pattern '{name}' has no usable key_phrases ({phrases!r}).",
                            remedy="Set key_phrases to a tuple of example phrases, e.g. (\"zigzag\", \"in a zigzag\").")
        if not isinstance(spec.min_objects, int) or spec.min_objects < 1:
            raise GoalError(f"pattern '{name}' has min_objects={spec.min_objects!r}.",
                            remedy="Set min_objects to a positive integer.")
        if name in self._specs and not replace:
            raise GoalError(f"pattern '{name}' is already registered ({type(self._specs[name]).__name__}).",
                            remedy="Choose another name, or pass replace=True to override it on purpose.")
        self._specs[name] = spec

    def unregister(self, name: str) -> None:
        """Remove a pattern (raises GoalError when unknown)."""
        self.get(name)
        del self._specs[name]

    def get(self, name: str) -> PatternSpec:
        """The pattern called ``name``; GoalError listing the known names when unknown."""
        try:
            return self._specs[name]
        except (KeyError, TypeError):
            raise GoalError(f"unknown pattern {name!r}; known patterns: {', '.join(self._specs) or '(none)'}.",
                            remedy="Use one of the known patterns, or register yours with "
                                   "lgmcts.patterns.register_pattern(MyPattern()).") from None

    def names(self) -> list[str]:
        """Registered names in registration order."""
        return list(self._specs)

    def __contains__(self, name: object) -> bool:
        return name in self._specs

    def __iter__(self) -> Iterator[PatternSpec]:
        return iter(list(self._specs.values()))

    def __len__(self) -> int:
        return len(self._specs)


DEFAULT_REGISTRY = PatternRegistry()


def register_pattern(spec: PatternSpec, *, replace: bool = False) -> None:
    """Register ``spec`` in the default registry (see :meth:`PatternRegistry.register`)."""
    DEFAULT_REGISTRY.register(spec, replace=replace)


def get_pattern(name: str) -> PatternSpec:
    """The pattern called ``name`` in the default registry (GoalError when unknown)."""
    return DEFAULT_REGISTRY.get(name)


def pattern_names() -> list[str]:
    """Names in the default registry, built-ins first."""
    return DEFAULT_REGISTRY.names()


def resolve_registry(registry: PatternRegistry | None) -> PatternRegistry:
    """``registry`` or the default one."""
    return DEFAULT_REGISTRY if registry is None else registry
