"""The command line's console conventions: argparse errors in the project's style, ``--debug``
after any subcommand, and lgmcts log records on stderr.

>>> p = ErrorStyleParser(prog="demo")
>>> sub = p.add_subparsers().add_parser("run")
>>> accept_debug_everywhere(p)
>>> p.parse_args(["run", "--debug"]).debug
True
"""

from __future__ import annotations

import argparse
import logging
import sys

EXIT_BAD_INPUT = 2


class ErrorStyleParser(argparse.ArgumentParser):
    """argparse whose usage errors read ``error: ...`` / ``  fix: ...`` and exit 2."""

    def error(self, message: str):
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"error: {self.prog}: {message}\n"
                                  f"  fix: see `{self.prog} --help` for the arguments and their ranges.\n")


def accept_debug_everywhere(parser: argparse.ArgumentParser) -> None:
    """Accept ``--debug`` after any (sub)command too, e.g. ``lgmcts plan ... --debug``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                if "--debug" not in sub._option_string_actions:
                    sub.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                                     help="show full tracebacks on errors")
                accept_debug_everywhere(sub)


class _StderrHandler(logging.StreamHandler):
    """Log records to the current ``sys.stderr`` (looked up per record, so redirection works)."""

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, value) -> None:
        pass

    def format(self, record: logging.LogRecord) -> str:
        text = record.getMessage()
        return f"{record.levelname.lower()}: {text}" if record.levelno >= logging.WARNING else text


def log_to_stderr() -> None:
    """Notes (INFO, e.g. "loading Sentence-BERT") and warnings of the ``lgmcts`` loggers on stderr; idempotent."""
    logger = logging.getLogger("lgmcts")
    if not any(isinstance(h, _StderrHandler) for h in logger.handlers):
        logger.addHandler(_StderrHandler())
        logger.setLevel(logging.INFO)
