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
import os
import sys

from lgmcts.cli.console import ErrorStyleParser, accept_debug_everywhere, log_to_stderr
from lgmcts.errors import LgmctsError

# Order shown in `lgmcts --help`. A module missing from the installation is skipped.
COMMAND_MODULES = ("parse", "plan", "validate", "execute", "export", "show", "show_prior", "schema", "bench",
                   "render", "perceive", "run", "serve")

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser of every command; for an ``argv`` that names a command, of that command alone
    (registering all of them costs start-up time; ``--help`` or an unknown command gets them all)."""
    parser = ErrorStyleParser(
        prog="lgmcts",
        description="Rearrange tabletop objects as a natural-language instruction asks, with executable plans.",
    )
    parser.add_argument("--debug", action="store_true", help="show full tracebacks on errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    command = next((a for a in argv or () if not a.startswith("-")), "")
    first = [m for m in COMMAND_MODULES if m == command.replace("-", "_")]
    for name in first + [m for m in COMMAND_MODULES if m not in first]:
        if first and command in sub.choices:
            break
        modname = f"lgmcts.cli.{name}"
        if importlib.util.find_spec(modname) is None:
            continue
        importlib.import_module(modname).register(sub)
    accept_debug_everywhere(parser)
    return parser


def format_error(exc: LgmctsError) -> str:
    text = f"error: {exc.message}"
    if exc.remedy:
        text += f"\n  fix: {exc.remedy}"
    return text


def main(argv: list[str] | None = None) -> int:
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")
    log_to_stderr()
    parser = build_parser(sys.argv[1:] if argv is None else argv)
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
