"""``lgmcts bench parse``: score a language backend on a file of instructions with expected goals.

    lgmcts bench parse CASES.jsonl --scenes DIR [--llm MODEL --base-url URL] [--json] [--out FILE]

CASES.jsonl holds one case a line (:mod:`lgmcts.bench.parse_eval`); DIR holds one
``<scene>.json`` per scene name the cases use. Prints accuracy, the silent-wrong count (goals
that mean something else, or goals where a refusal was expected), the refusals and the
cases missed; ``--json`` prints one JSON line instead; ``--out`` writes one JSON line per case.
Exit 0 when no answer was silently wrong, 1 otherwise. The shipped case files are
``tests/data/parse_cases*.jsonl`` with scenes in ``tests/data/parse_scenes/``.
"""

from __future__ import annotations

import argparse
import json


def register(sub) -> None:
    p = sub.add_parser("parse", help="score the parser (offline or an LLM) on instructions with expected goals")
    p.add_argument("cases", metavar="CASES.jsonl", help="one case a line: scene, text, goals or error")
    p.add_argument("--scenes", required=True, metavar="DIR", help="folder with one <scene>.json per scene name")
    p.add_argument("--llm", metavar="MODEL", help="score this model on an OpenAI-compatible endpoint")
    p.add_argument("--base-url", metavar="URL", help="endpoint root (default OPENAI_BASE_URL)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON line")
    p.add_argument("--out", metavar="FILE", help="write one JSON line per case here (not over an input)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from lgmcts.bench.parse_eval import load_case_scenes, load_parse_cases, score_parser
    from lgmcts.errors import BenchmarkError
    from lgmcts.language import get_parser

    if args.base_url and not args.llm:
        raise BenchmarkError("--base-url only applies to an LLM backend.", remedy="Add --llm MODEL, or drop --base-url.")
    cases = load_parse_cases(args.cases)
    scenes = load_case_scenes(args.scenes, [c["scene"] for c in cases])
    if args.out and Path(args.out).resolve() in {Path(args.cases).resolve(),
                                                 *(Path(args.scenes).resolve() / f"{s}.json" for s in scenes)}:
        raise BenchmarkError(f"--out {args.out!r} is an input file.", remedy="Write the per-case lines elsewhere.")
    parser = get_parser(llm=args.llm, base_url=args.base_url)
    result = score_parser(cases, scenes, parser.parse)
    summary = {"backend": parser.name, "cases_file": str(args.cases), **result.summary()}
    if args.out:
        _write_lines(args.out, [{"index": c.index, "scene": c.scene, "text": c.text, "outcome": c.outcome,
                                 "got": [list(g) for g in c.got], "message": c.message,
                                 "ms": round(c.seconds * 1e3, 3)} for c in result.cases])
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"{parser.name} on {args.cases}: {summary['correct']}/{summary['cases']} correct "
              f"({100 * summary['accuracy']:.1f}%), {summary['silent_wrong']} silently wrong, "
              f"{summary['refused_wrongly']} refused where goals were expected, {summary['refusals']} refusals in all, "
              f"{summary['crashed']} backend errors; median {summary['median_ms']} ms per instruction")
        for c in result.cases:
            if c.outcome == "correct":
                continue
            want = cases[c.index].get("goals", f"refusal ({cases[c.index].get('error')})")
            got = [list(g) for g in c.got] if c.got else c.message[:160]
            print(f"  {c.outcome}: [{c.scene}] {c.text!r}\n      expected {want}\n      got      {got}")
    return 1 if summary["silent_wrong"] else 0


def _write_lines(path: str, rows: list[dict]) -> None:
    import os
    import tempfile
    from pathlib import Path

    target = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=str(target.parent or Path(".")))
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write("".join(json.dumps(r) + "\n" for r in rows))
    os.replace(tmp, target)
