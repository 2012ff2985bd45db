"""``lgmcts parse``: turn an instruction in words into goals.

    lgmcts parse --scene S "INSTRUCTION" [--llm MODEL] [--base-url URL] [--json]
    lgmcts parse --scene S --batch FILE [--llm MODEL] [--base-url URL]

Single instruction: prints which objects go into which pattern and why, or with ``--json``
the ``lgmcts.goal/1`` document. A ParseError exits 2 with its message. ``--batch`` parses
one instruction per line of FILE (``-``: standard input) in one process and prints one JSON
line per input line: the goal document, or ``{"error": "..."}``; exit 1 when any failed.
"""

from __future__ import annotations

import json
import sys

from lgmcts.cli import argtypes


def register(sub) -> None:
    p = sub.add_parser("parse", help="turn an instruction into goals (offline, or with an LLM)",
                       description="Parse an instruction into lgmcts.goal/1 goals for a scene. "
                                   "Offline and deterministic by default; --llm uses an OpenAI-compatible "
                                   "endpoint (OPENAI_API_KEY / OPENAI_BASE_URL).")
    p.add_argument("--scene", required=True, help="scene file (lgmcts.scene/1)")
    p.add_argument("instruction", nargs="?", help="the instruction, quoted")
    p.add_argument("--batch", metavar="FILE", help="parse one instruction per line of FILE ('-': stdin)")
    p.add_argument("--json", action="store_true", help="print the lgmcts.goal/1 JSON instead of an explanation")
    p.add_argument("--llm", metavar="MODEL", help="use this model on an OpenAI-compatible endpoint")
    p.add_argument("--base-url", metavar="URL", help="endpoint root, e.g. http://localhost:11434/v1")
    p.add_argument("--timeout-s", type=argtypes.timeout_s, default=None,
                   help="LLM request timeout in seconds (default 60)")
    p.set_defaults(func=run)


def _parser(args):
    from lgmcts.errors import ParseError

    if args.base_url and not args.llm:
        raise ParseError("--base-url only applies to an LLM backend.", remedy="Add --llm MODEL, or drop --base-url.")
    if not args.llm:
        from lgmcts.language.offline import OfflineParser

        return OfflineParser()
    from lgmcts.language.llm import LLMConfig, LLMParser

    extra = {"timeout_s": args.timeout_s} if args.timeout_s else {}
    return LLMParser(LLMConfig.from_env(model=args.llm, base_url=args.base_url, **extra))


def _batch_lines(path: str):
    from lgmcts.errors import ParseError

    if path == "-":
        return sys.stdin.read().splitlines()
    try:
        with open(path, encoding="utf-8") as fh:
            return fh.read().splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise ParseError(f"cannot read batch file {path!r}: {exc}.", remedy="Check the path.") from None


def run(args) -> int:
    from lgmcts.errors import LgmctsError, ParseError
    from lgmcts.goals import goals_to_dict
    from lgmcts.language import parse
    from lgmcts.scene import load_scene

    if (args.instruction is None) == (args.batch is None):
        raise ParseError("give either one INSTRUCTION or --batch FILE.",
                         remedy='For example: lgmcts parse --scene scene.json "put all blocks in a line".')
    scene = load_scene(args.scene)
    parser = _parser(args)
    if args.instruction is not None:
        result = parse(args.instruction, scene, parser=parser)
        if args.json:
            print(json.dumps(goals_to_dict(result.goals)))
        else:
            print(result.explain(scene))
        return 0
    failed = 0
    for line in _batch_lines(args.batch):
        try:
            result = parse(line, scene, parser=parser)
            out = goals_to_dict(result.goals)
        except LgmctsError as exc:
            failed += 1
            out = {"error": exc.message, "fix": exc.remedy}
        print(json.dumps(out), flush=False)
    sys.stdout.flush()
    return 1 if failed else 0
