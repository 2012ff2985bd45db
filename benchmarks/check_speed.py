"""Success-check speed: every pattern's check on starts, targets and near misses of benchmark tasks.

Run: ``.venv/bin/python benchmarks/check_speed.py [--tasks N] [--near K] [--hard M] [--clock C] [--json FILE]``.

Scenes: for ``N`` tasks of each suite (elgr-v1 and structformer-v1, spread over the suite),
the start, the ground-truth target and ``K`` near misses of the target (one member of one goal
moved 1-4 cm in a random direction); plus ``N`` rectangle starts with two members stacked (one
centre shared, as on a start with a stack), the case that used to take ~0.45 s. Each check is
timed ``--repeat`` times and the fastest run kept, in the clock of ``--clock``: ``thread`` (CPU
time of this thread, ``time.thread_time``; the default: on a shared machine wall time mostly
measures the other processes), ``process`` (``time.process_time``, the clock before) or ``wall``
(``time.perf_counter``); the other two clocks' figures of the same runs are printed below (each
run is timed in all three). Prints, per pattern, the number of checks, the median, p99 and max
time (ms), the number over 1 ms, and the share that pass.

``--hard M`` times the hard point sets instead: the 360 stored cases of
tests/data/rectangle_fit_old_verdicts.json (near misses of the old fit, the ones that used to run
all 25 generations of its evolution strategy among them) and ``M`` constructed sets
(:func:`hard_point_sets`: 4-12 members, noise up to and past the tolerance, members stacked on a
shared centre, duplicates, all members on a few centres, collinear members, a member pushed out,
tiny and huge rectangles), each checked as a rectangle, a circle and a line goal.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from lgmcts.bench import get_suite
from lgmcts.goals import Goal
from lgmcts.outputs import write_atomic
from lgmcts.patterns import get_pattern
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace

BLOCK = Box((0.04, 0.04, 0.04))
STORED = Path(__file__).resolve().parents[1] / "tests" / "data" / "rectangle_fit_old_verdicts.json"
HARD_KINDS = ("noisy", "stacked", "pushed", "collinear", "duplicates", "few centres", "tiny", "huge")


def task_cases(n_tasks: int, n_near: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    for suite_id in ("elgr-v1", "structformer-v1"):
        suite = get_suite(suite_id)
        for index in np.linspace(0, suite.size - 1, n_tasks).astype(int):
            task = suite.generate(int(index))
            for goal in task.goals.goals:
                yield goal, task.scene, "start"
                yield goal, task.target, "target"
                for _ in range(n_near):
                    oid = int(rng.choice(goal.objects))
                    p, d, a = task.target.pose(oid), rng.uniform(0.01, 0.04), rng.uniform(-math.pi, math.pi)
                    moved = Pose2D(p.x + d * math.cos(a), p.y + d * math.sin(a), p.yaw)
                    yield goal, task.target.with_pose(oid, moved, task.target.obj(oid).on), "near"


def stacked_rectangle_starts(n: int, seed: int = 1):
    """Rectangle goals over 5-6 members whose start has two members sharing a centre."""
    rng = np.random.default_rng(seed)
    ws = Workspace()
    for _ in range(n):
        k = int(rng.integers(4, 6))
        xy = np.c_[rng.uniform(ws.x[0] + 0.03, ws.x[1] - 0.03, k), rng.uniform(ws.y[0] + 0.03, ws.y[1] - 0.03, k)]
        objs = [SceneObject(i, "block", "red", BLOCK, Pose2D(float(x), float(y))) for i, (x, y) in enumerate(xy)]
        base = objs[int(rng.integers(k))]
        objs.append(SceneObject(k, "block", "blue", BLOCK, base.pose, base.id))
        yield Goal("rectangle", tuple(range(k + 1))), Scene(ws, tuple(objs)), "stacked start"


def hard_point_sets(n_sets: int, seed: int = 7):
    """``(kind, points)``: noisy rectangles (w x h, 4-12 members, corners first, the others on
    the sides, each centre moved up to 1.2-3 cm: around the 2 cm tolerance), then changed by
    kind (:data:`HARD_KINDS`, in turn): ``stacked`` copies 1-2 centres onto others, ``pushed``
    moves one member 2-5 cm, ``collinear`` puts every member on a line (2 mm noise),
    ``duplicates`` repeats the first 1-3 centres, ``few centres`` puts every member on one of 4,
    ``tiny`` has sides of 5-8 cm (the shortest side allowed is 5 cm), ``huge`` of 0.4-1.5 m;
    then a random rigid motion."""
    rng = np.random.default_rng(seed)
    for k in range(n_sets):
        kind = HARD_KINDS[k % len(HARD_KINDS)]
        n = int(rng.integers(4, 13))
        w, h = rng.uniform(0.06, 0.35, 2)
        if kind == "tiny":
            w, h = rng.uniform(0.05, 0.08, 2)
        elif kind == "huge":
            w, h = rng.uniform(0.4, 1.5, 2)
        corners = np.array([(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)])
        sides = rng.integers(0, 4, max(0, n - 4))
        extra = [corners[s] + rng.uniform(0.1, 0.9) * (corners[(s + 1) % 4] - corners[s]) for s in sides]
        pts = np.vstack([corners, np.array(extra).reshape(-1, 2)])
        noise_m = rng.uniform(0.012, 0.03)
        ang = rng.uniform(0.0, 2.0 * math.pi, len(pts))
        pts = pts + (noise_m * np.sqrt(rng.uniform(0.0, 1.0, len(pts))))[:, None] * np.c_[np.cos(ang), np.sin(ang)]
        if kind == "stacked":
            for _ in range(int(rng.integers(1, 3))):
                pts[int(rng.integers(1, len(pts)))] = pts[int(rng.integers(len(pts)))]
        elif kind == "pushed":
            i, a = int(rng.integers(len(pts))), rng.uniform(0.0, 2.0 * math.pi)
            pts[i] += rng.uniform(0.02, 0.05) * np.array([math.cos(a), math.sin(a)])
        elif kind == "collinear":
            pts = np.c_[np.sort(rng.uniform(0.0, 0.3, n)), 0.002 * rng.standard_normal(n)]
        elif kind == "duplicates":
            pts = np.vstack([pts, pts[:int(rng.integers(1, 4))]])[:12]
        elif kind == "few centres":
            pts = pts[:4][rng.integers(0, 4, n)]
        th = rng.uniform(0.0, 2.0 * math.pi)
        c, s = math.cos(th), math.sin(th)
        yield kind, pts @ np.array([[c, s], [-s, c]]) + np.array([rng.uniform(0.3, 0.7), rng.uniform(-0.3, 0.3)])


def scene_of(points: np.ndarray) -> Scene:
    """Blocks at ``points``; a block at the centre of an earlier one rests on it (a stack)."""
    objs: list[SceneObject] = []
    for i, (x, y) in enumerate(points.tolist()):
        below = next((o.id for o in reversed(objs) if (o.pose.x, o.pose.y) == (x, y)), None)
        objs.append(SceneObject(i, "block", "red", BLOCK, Pose2D(x, y), below))
    return Scene(Workspace(), tuple(objs))


def hard_cases(n_sets: int):
    """The stored rectangle cases (as rectangle goals) and :func:`hard_point_sets` (as
    rectangle, circle and line goals)."""
    for case in json.loads(STORED.read_text())["cases"]:
        pts = np.array(case["points"])
        yield Goal("rectangle", tuple(range(len(pts)))), scene_of(pts), "stored"
    for kind, pts in hard_point_sets(n_sets):
        scene = scene_of(pts)
        for pattern in ("rectangle", "circle", "line"):
            yield Goal(pattern, tuple(range(len(pts)))), scene, kind


CLOCKS = {"thread": time.thread_time, "process": time.process_time, "wall": time.perf_counter}


def time_check(goal: Goal, scene: Scene, repeat: int) -> tuple[dict[str, float], bool]:
    """The fastest of ``repeat`` runs of the goal's check in each of :data:`CLOCKS` (ms), and its verdict."""
    spec = get_pattern(goal.pattern)
    best, ok = dict.fromkeys(CLOCKS, math.inf), False
    thread, process, wall = time.thread_time, time.process_time, time.perf_counter
    for _ in range(repeat):
        w0, p0, t0 = wall(), process(), thread()
        ok = spec.check(goal, scene).ok
        t1, p1, w1 = thread(), process(), wall()
        for name, dt in (("thread", t1 - t0), ("process", p1 - p0), ("wall", w1 - w0)):
            best[name] = min(best[name], dt)
    return {name: v * 1e3 for name, v in best.items()}, ok


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tasks", type=int, default=60, help="tasks per suite (default 60)")
    ap.add_argument("--near", type=int, default=4, help="near misses per goal (default 4)")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs per check; the fastest counts (default 3)")
    ap.add_argument("--hard", type=int, metavar="M", default=0,
                    help="time the stored rectangle cases and M constructed hard sets instead (e.g. 800)")
    ap.add_argument("--clock", choices=sorted(CLOCKS), default="thread",
                    help="the clock of the table (default thread: this thread's CPU time)")
    ap.add_argument("--json", metavar="FILE", help="also write one JSON line per pattern here")
    args = ap.parse_args()
    rows: dict[str, list[tuple[float, bool, str]]] = {}
    others: dict[str, dict[str, list[float]]] = {}
    slowest: list[tuple[float, str, str]] = []
    if args.hard:
        cases = list(hard_cases(args.hard))
    else:
        cases = list(task_cases(args.tasks, args.near)) + list(stacked_rectangle_starts(args.tasks))
    for goal, scene, kind in cases:
        times, ok = time_check(goal, scene, args.repeat)
        ms = times[args.clock]
        rows.setdefault(goal.pattern, []).append((ms, ok, kind))
        for name, v in times.items():
            others.setdefault(goal.pattern, {}).setdefault(name, []).append(v)
        slowest.append((ms, goal.pattern, kind))
    out = []
    print(f"clock: {args.clock}")
    print(f"{'pattern':10s} {'checks':>6s} {'med ms':>7s} {'p99 ms':>7s} {'max ms':>7s} {'>1 ms':>5s} {'pass':>5s}")
    for pattern, vals in sorted(rows.items()):
        t = np.array([v[0] for v in vals])
        r = {"pattern": pattern, "checks": len(vals), "median_ms": float(np.median(t)),
             "p99_ms": float(np.percentile(t, 99)), "max_ms": float(t.max()), "over_1ms": int((t > 1.0).sum()),
             "pass_share": float(np.mean([v[1] for v in vals])), "clock": args.clock}
        for name, v in others[pattern].items():
            if name != args.clock:
                r[f"{name}_p99_ms"], r[f"{name}_max_ms"] = float(np.percentile(v, 99)), float(np.max(v))
                r[f"{name}_over_1ms"] = int((np.array(v) > 1.0).sum())
        out.append(r)
        print(f"{pattern:10s} {r['checks']:6d} {r['median_ms']:7.3f} {r['p99_ms']:7.3f} {r['max_ms']:7.3f} "
              f"{r['over_1ms']:5d} {r['pass_share']:5.0%}")
    for r in out:
        print(f"{r['pattern']:10s} " + ", ".join(
            f"{name} p99 {r[f'{name}_p99_ms']:.3f} max {r[f'{name}_max_ms']:.3f} >1 ms {r[f'{name}_over_1ms']}"
            for name in CLOCKS if name != args.clock))
    print("slowest:", ", ".join(f"{p} {k} {ms:.2f} ms" for ms, p, k in sorted(slowest, reverse=True)[:5]))
    if args.json:
        write_atomic(args.json, "".join(json.dumps(r) + "\n" for r in out))


if __name__ == "__main__":
    main()
