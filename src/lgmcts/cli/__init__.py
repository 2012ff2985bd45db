"""The ``lgmcts`` command line.

Each command lives in its own module under :mod:`lgmcts.cli` and exposes
``register(subparsers)``, which adds its sub-parser and sets ``func`` to a handler
``handler(args) -> int`` (the exit code). Modules import heavy dependencies inside their
handlers so that ``lgmcts --help`` and light commands start fast.

Exit codes: 0 success, 1 the job ran but did not succeed (unsolved, execution failed),
2 bad input (with a message that says how to fix it), 3 an internal error (a bug).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import logging
import os
import sys

from lgmcts.errors import LgmctsError

# Order shown in `lgmcts --help`. A module missing from the installation is skipped.
COMMAND_MODULES = ("parse", "plan", "validate", "execute", "show", "show_prior", "schema", "bench")

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    """argparse with the project's error style (``error:`` / ``  fix:``, exit 2)."""

    def error(self, message: str):
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"error: {self.prog}: {message}\n"
                                  f"  fix: see `{self.prog} --help` for the arguments and their ranges.\n")


def _debug_everywhere(parser: argparse.ArgumentParser) -> None:
    """Accept ``--debug`` after any (sub)command too, e.g. ``lgmcts plan ... --debug``."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                sub.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                                 help="show full tracebacks on errors")
                _debug_everywhere(sub)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="lgmcts",
        description="Rearrange tabletop objects as a natural-language instruction asks, with executable plans.",
    )
    parser.add_argument("--debug", action="store_true", help="show full tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        modname = f"lgmcts.cli.{name}"
        if importlib.util.find_spec(modname) is None:
            continue
        importlib.import_module(modname).register(sub)
    _debug_everywhere(parser)
    return parser


class _StderrHandler(logging.StreamHandler):
    """Log records of the ``lgmcts`` loggers to the current ``sys.stderr`` (looked up per record)."""

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, value) -> None:
        pass

    def format(self, record: logging.LogRecord) -> str:
        text = record.getMessage()
        return f"{record.levelname.lower()}: {text}" if record.levelno >= logging.WARNING else text


def _log_to_stderr() -> None:
    """Progress notes (INFO) and warnings of lgmcts on stderr, once per process."""
    logger = logging.getLogger("lgmcts")
    if not any(isinstance(h, _StderrHandler) for h in logger.handlers):
        logger.addHandler(_StderrHandler())
        logger.setLevel(logging.INFO)


def format_error(exc: LgmctsError) -> str:
    text = f"error: {exc.message}"
    if exc.remedy:
        text += f"\n  fix: {exc.remedy}"
    return text


def main(argv: list[str] | None = None) -> int:
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")
    _log_to_stderr()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error already printed
        return exc.code if isinstance(exc.code, int) else EXIT_BAD_INPUT
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_BAD_INPUT if args.command is None and argv else EXIT_OK
    try:
        return int(args.func(args) or 0)
    except LgmctsError as exc:
        if args.debug:
            raise
        print(format_error(exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as exc:  # noqa: BLE001 - the last line of defence: never a bare traceback
        if args.debug:
            raise
        print(f"internal error: {type(exc).__name__}: {exc}\n  this is a bug in lgmcts; rerun with "
              f"`lgmcts --debug ...` for the traceback and report it.", file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
