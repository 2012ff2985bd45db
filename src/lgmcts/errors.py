"""Typed errors. Every message names the offending value and says how to fix it.

The command line turns each of these into a one-paragraph message and exit code 2;
nothing here should ever reach a user as a bare traceback.
"""

from __future__ import annotations


class LgmctsError(Exception):
    """Base class of every error lgmcts raises on purpose.

    Attributes:
        remedy: one sentence telling the user how to fix the problem (may be empty).
    """

    def __init__(self, message: str, *, remedy: str = "") -> None:
        self.message = message
        self.remedy = remedy
        super().__init__(f"{message} {remedy}".strip() if remedy else message)


class SceneError(LgmctsError):
    """A scene (file or value) is malformed or physically impossible."""


class GoalError(LgmctsError):
    """A goal (file or value) is malformed or does not fit the scene."""


class PlanFileError(LgmctsError):
    """A plan file is malformed or does not fit the scene."""


class ParseError(LgmctsError):
    """An instruction could not be turned into goals."""


class LLMError(LgmctsError):
    """An LLM endpoint failed or kept answering with invalid goals."""


class ExecutionError(LgmctsError):
    """The physics simulation could not be set up for a scene or plan."""


class BenchmarkError(LgmctsError):
    """A benchmark suite, method or run directory is unknown or malformed."""


class PerceptionError(LgmctsError):
    """Camera files, images or depth maps are malformed, or the table / workspace is not in view."""


class MissingDependencyError(LgmctsError):
    """An optional dependency is not installed."""


class ConfigError(LgmctsError, ValueError):
    """A configuration value is out of range (also a ``ValueError``, for callers that catch those)."""


class PlanValidationError(RuntimeError):
    """The planner produced a plan that its own validator rejects: a bug in lgmcts.

    Not an :class:`LgmctsError`: no input of the user's causes it, so the command line reports
    it as a bug (exit 3) rather than as bad input.
    """


class OutputError(LgmctsError):
    """An output path cannot or must not be written (a directory, an input, an existing file)."""


class UsageError(LgmctsError):
    """A command-line flag has a value outside its documented range."""
