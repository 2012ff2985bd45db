"""Mutation check of the benchmark grader: break each grading function, the tests must notice.

For every mutant below, a scratch copy of ``src/lgmcts`` is made with one function's body
replaced by a wrong answer (always pass, always fail, ...), and the grader tests run against
that copy. A mutant that leaves the tests green "survives": the grading path it breaks is
untested. Exit status 1 when any mutant survives.

    python benchmarks/mutate_grader.py            # every mutant
    python benchmarks/mutate_grader.py -k judge   # mutants whose name contains "judge"
"""

from __future__ import annotations

import argparse
import ast
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TESTS = ["tests/bench/test_grader.py", "tests/bench/test_bench_run.py"]

# (name, module path under src/lgmcts, function, replacement first statement)
MUTANTS = [
    ("truth_holds-always-passes", "bench/judge.py", "truth_holds", "return True, []"),
    ("truth_holds-always-fails", "bench/judge.py", "truth_holds", "return False, ['mutant']"),
    ("goals_match-always-true", "bench/judge.py", "goals_match", "return True"),
    ("goals_match-always-false", "bench/judge.py", "goals_match", "return False"),
    ("failure_class-always-ok", "bench/results.py", "failure_class", "return 'ok'"),
    ("judge-always-passes", "bench/judge.py", "judge", "return None, None, True"),
    ("judge-always-fails", "bench/judge.py", "judge", "return None, 'semantic: mutant', False"),
    ("judge-never-executes", "bench/judge.py", "judge",
     "from lgmcts.planner import apply_plan; return apply_plan(task.scene, plan), None, True"),
    ("wrong-label-always-semantic", "bench/judge.py", "_wrong", "return 'semantic: mutant'"),
    ("sequential-always-fails", "bench/methods.py", "run_sequential",
     "return MethodOutcome(task.goals, None, False, failure='unsolved: mutant')"),
    ("sequential-no-restarts", "bench/sequential.py", "sequential_plan", "budget_draws = 1"),
    ("pmcts-always-fails", "bench/methods.py", "run_pmcts",
     "return MethodOutcome(task.goals, None, False, failure='unsolved: mutant')"),
    ("failure_table-empty", "bench/report.py", "failure_table",
     "return ['suite', 'method', 'class', 'count', 'example task', 'example reason'], []"),
]


def mutate(src_root: Path, module: str, function: str, statement: str) -> None:
    """Put ``statement`` as the first statement of ``function`` in ``src_root/lgmcts/module``."""
    path = src_root / "lgmcts" / module
    text = path.read_text(encoding="utf-8")
    tree = ast.parse(text)
    node = next((n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))
                 and n.name == function), None)
    if node is None:
        raise SystemExit(f"mutate_grader: no function {function!r} in {module} (update MUTANTS)")
    first = node.body[0]
    lines = text.splitlines(keepends=True)
    indent = " " * first.col_offset
    lines.insert(first.lineno - 1, f"{indent}{statement}\n")
    path.write_text("".join(lines), encoding="utf-8")


def run_tests(src_root: Path, tests: list[str]) -> tuple[bool, float]:
    env = dict(os.environ, PYTHONPATH=str(src_root), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"),
               HF_HUB_OFFLINE="1", TRANSFORMERS_OFFLINE="1")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "pytest", *tests, "-x", "-q", "-p", "no:cacheprovider"],
                          cwd=ROOT, env=env, capture_output=True, text=True)
    return proc.returncode == 0, time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-k", default="", help="only mutants whose name contains this text")
    ap.add_argument("--tests", nargs="+", default=TESTS, help=f"test files to run (default: {' '.join(TESTS)})")
    args = ap.parse_args(argv)
    chosen = [m for m in MUTANTS if args.k in m[0]]
    with tempfile.TemporaryDirectory(prefix="lgmcts-mutants-") as tmp:
        clean = Path(tmp) / "clean"
        shutil.copytree(ROOT / "src", clean, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        green, secs = run_tests(clean, args.tests)
        print(f"unmutated copy: tests {'pass' if green else 'FAIL'} ({secs:.1f} s)")
        if not green:
            print("the grader tests fail without any mutation: fix them first")
            return 2
        survivors = []
        for name, module, function, statement in chosen:
            work = Path(tmp) / name
            shutil.copytree(clean, work)
            mutate(work, module, function, statement)
            passed, secs = run_tests(work, args.tests)
            print(f"{'SURVIVED' if passed else 'killed  '}  {name:32s} ({secs:.1f} s)")
            if passed:
                survivors.append(name)
            shutil.rmtree(work)
    print(f"{len(chosen) - len(survivors)} of {len(chosen)} mutants killed")
    return 1 if survivors else 0


if __name__ == "__main__":
    raise SystemExit(main())
