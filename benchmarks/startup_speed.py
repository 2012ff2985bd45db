"""Start-up speed of the command line: wall and CPU time of light ``lgmcts`` calls, and their imports.

Run: ``.venv/bin/python benchmarks/startup_speed.py [--runs N] [--imports K] [--json FILE]``.

Each command runs ``--runs`` times (default 10) as a fresh process (``python -m lgmcts.cli``,
what the ``lgmcts`` console script runs) on the repository's example files, output to a
temporary directory; it prints the median and the best wall time (s) and the median CPU
time (user + system of the child, s). ``plan`` is a call that needs no embedding model (a
goal file, no instruction): the target is a median under 0.4 s wall. With ``--imports K``
it also runs each command once under ``python -X importtime`` and prints the ``K`` imports
with the largest cumulative time (ms; importtime's own overhead inflates them a little).

Commands: ``--help``, ``plan`` (the demo scene and goal), ``validate`` (the demo plan,
written by one ``plan`` call first), ``show`` (a PNG), ``schema scene``. By default the
children cache bytecode in a temporary directory (``PYTHONPYCACHEPREFIX``; one warm-up run
per command), as an installed package has its ``.pyc`` files; ``--no-bytecode`` measures
compiling every lgmcts module on every run instead.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lgmcts.outputs import write_atomic  # the measured commands run in fresh processes

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "examples" / "scenes" / "demo-unstack-relocate.json"
GOAL = ROOT / "examples" / "goals" / "demo-unstack-relocate.json"


def commands(tmp: Path) -> dict[str, list[str]]:
    plan_file = tmp / "plan.json"
    return {
        "--help": ["--help"],
        "plan": ["plan", "--scene", str(SCENE), "--goal", str(GOAL)],
        "validate": ["validate", str(SCENE), str(GOAL), str(plan_file)],
        "show": ["show", str(SCENE), "--out", str(tmp / "scene.png"), "--force"],
        "schema": ["schema", "scene"],
    }


def _env(pycache: str | None) -> dict[str, str]:
    """The children's environment: this worktree's sources first; with ``pycache`` a directory
    for their bytecode (an installed package has its .pyc files; PYTHONDONTWRITEBYTECODE, if
    set, would make every run compile every lgmcts module again), else no bytecode caching."""
    env = dict(os.environ)
    if pycache is not None:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = pycache
    else:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    src = str(ROOT / "src")
    env["PYTHONPATH"] = src + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.setdefault("MUJOCO_GL", "egl")
    env.setdefault("HF_HUB_OFFLINE", "1")
    env.setdefault("TRANSFORMERS_OFFLINE", "1")
    return env


def run_once(argv: list[str], env: dict[str, str], extra: tuple[str, ...] = ()) -> tuple[float, float, str]:
    """``(wall s, child CPU s, stderr)`` of one ``python [extra] -m lgmcts.cli argv`` process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, *extra, "-m", "lgmcts.cli", *argv], env=env, capture_output=True,
                          text=True, check=False)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode not in (0, 1):
        raise SystemExit(f"lgmcts {' '.join(argv)} exited {proc.returncode}: {proc.stderr[-500:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, proc.stderr


def top_imports(stderr: str, k: int) -> list[tuple[float, str]]:
    """The ``k`` imports with the largest cumulative time (ms, name) in ``-X importtime`` output."""
    rows = []
    for line in stderr.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        _, self_us, cum_us, name = (part.strip() for part in line.replace("import time:", "|", 1).split("|"))
        rows.append((int(cum_us) / 1e3, name))
    return sorted(rows, reverse=True)[:k]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10, help="processes per command (default 10)")
    ap.add_argument("--imports", type=int, default=0, metavar="K", help="also print the K slowest imports per command")
    ap.add_argument("--commands", default="--help,plan,validate,show,schema", help="comma-separated commands")
    ap.add_argument("--no-bytecode", action="store_true",
                    help="compile every module on every run (no .pyc files), as with PYTHONDONTWRITEBYTECODE")
    ap.add_argument("--json", metavar="FILE", help="also write one JSON line per command here")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        env = _env(None if args.no_bytecode else str(tmp / "pycache"))
        print(f"bytecode: {'none (compiled on every run)' if args.no_bytecode else 'cached (as installed)'}")
        cmds = commands(tmp)
        run_once(["plan", "--scene", str(SCENE), "--goal", str(GOAL), "--plan-file", str(tmp / "plan.json")], env)
        for argv in commands(tmp).values():  # writes the bytecode cache (and warms the file system cache)
            run_once(argv, env)
        print(f"{'command':10s} {'wall med':>9s} {'wall min':>9s} {'cpu med':>8s}")
        for name in args.commands.split(","):
            walls, cpus = [], []
            for _ in range(args.runs):
                wall, cpu, _ = run_once(cmds[name], env)
                walls.append(wall)
                cpus.append(cpu)
            row = {"command": name, "runs": args.runs, "wall_s": {"median": statistics.median(walls), "min": min(walls)},
                   "cpu_s": {"median": statistics.median(cpus)}}
            rows.append(row)
            print(f"{name:10s} {row['wall_s']['median']:8.3f}s {row['wall_s']['min']:8.3f}s {row['cpu_s']['median']:7.3f}s")
            if args.imports:
                _, _, err = run_once(cmds[name], env, ("-X", "importtime"))
                for ms, mod in top_imports(err, args.imports):
                    print(f"    {ms:7.1f} ms  {mod}")
    if args.json:
        write_atomic(args.json, "".join(json.dumps(r) + "\n" for r in rows))


if __name__ == "__main__":
    main()
