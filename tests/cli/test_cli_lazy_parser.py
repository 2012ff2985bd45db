"""The command line registers only the command it runs (start-up time), and parses every command
line exactly as the parser of all commands does; ``--help`` and unknown commands see every command."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from lgmcts import cli

ROOT = Path(__file__).resolve().parents[2]
SCENE = str(ROOT / "examples" / "scenes" / "demo-unstack-relocate.json")
GOAL = str(ROOT / "examples" / "goals" / "demo-unstack-relocate.json")
ARGVS = [
    ["plan", "--scene", SCENE, "--goal", GOAL],
    ["--debug", "plan", "--scene", SCENE, "--goal", GOAL, "--seed", "3", "--max-iter", "50"],
    ["validate", SCENE, GOAL, "plan.json"],
    ["schema", "scene"],
    ["show", SCENE, "--out", "x.png"],
    ["show-prior", SCENE, "--goal", GOAL],
    ["bench", "generate", "--help"],
    ["parse", "put the red blocks in a line", "--scene", SCENE],
]


def _commands(parser) -> list[str]:
    return list(parser._subparsers._group_actions[0].choices)


def _parsed(parser, argv):
    try:
        with contextlib.redirect_stdout(io.StringIO()) as out:
            return vars(parser.parse_args(argv))
    except SystemExit as exc:  # --help
        return ("exit", exc.code, out.getvalue())


@pytest.mark.parametrize("argv", ARGVS, ids=lambda a: " ".join(x for x in a if "/" not in x)[:40])
def test_a_command_line_is_parsed_as_by_the_parser_of_every_command(argv):
    lazy, full = cli.build_parser(argv), cli.build_parser()
    command = next(a for a in argv if not a.startswith("-"))
    assert _commands(lazy) == [command] and len(_commands(full)) > 5
    assert _parsed(lazy, argv) == _parsed(full, argv)


@pytest.mark.parametrize("argv", [[], ["--help"], ["--debug"], ["nosuch", "x"], ["pla"]])
def test_help_and_unknown_commands_see_every_command(argv):
    assert _commands(cli.build_parser(argv)) == _commands(cli.build_parser())


def test_an_unknown_command_is_a_usage_error_listing_the_commands(capsys):
    assert cli.main(["nosuch"]) == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'nosuch'" in err and "'plan'" in err and "'show-prior'" in err
