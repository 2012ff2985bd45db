"""Planner speed: plan time and iterations over seeded scenes, and overlap counts.

Run: ``.venv/bin/python benchmarks/plan_speed.py [--seeds N] [--repeat N] [--profile SETTING] [--json FILE]``.

Settings (objects drawn from a fixed catalogue of six object types, as in the benchmark
suites, on the default 0.4 m x 0.8 m table; 5 mm grid; K = 5; 10,000 iterations):

* ``reference``: a line over 4 objects plus one spatial relation, among 6 to 10 objects;
* ``n6``, ``n10``, ``n20``, ``n30``: that many objects and two patterns each, drawn from
  line / circle / rectangle / tower / spatial pairs over disjoint objects;
* ``n10s``: as ``n10``, with stacks in the start: two or three objects (goal members or not)
  rest on others, so plans unstack and the start-scene checks see members sharing a centre
  (target: no plan over 100 ms).

What the reference setting matches in the authors' planner (github changhaonan/LGMCTS-D, read
for its settings only; it is not installable here and none of its code is used):
``SamplingPlanner(n_samples=5)`` with ``MCTS.search(max_iter=10000)`` and ``UCB_scalar=1.0``
(``lgmcts/algorithm/planner.py``, ``mcts.py``; ``scripts/eval/eval_lgmcts.py`` sets
``n_samples = 5``), one sampler per goal object, and a region grid of ``resolution = 0.01`` m
over a 0.4 m x 0.8 m table (40 x 80 cells), with one cell of padding as clearance in the
LGMCTS region sampler. Ours: K = 5 and 10,000 iterations as theirs; our grid is 5 mm by
default (``--cell 0.01`` gives their 40 x 80 grid); our clearance is ``PlannerConfig.clearance_m``
(3 mm) with exact footprints. Their timing on such tasks is quoted (issue 9: a median of about
0.3-0.5 s on this machine), not measured here: a side-by-side run is not possible offline.

Per setting it prints the share solved and, over solved plans, the plan time (ms) and
iterations (median, p90, max), plan lengths, the number of plans with overlaps (the
planner validates its plans, so this must be 0), and the median and largest CPU time (less
sensitive than wall time to other processes on a busy machine). The first plan of the process (cold
caches: imports, kernels, pattern priors) is timed separately. ``--repeat N`` runs each setting N
times and also prints the median over the passes of their median CPU time, the range of the
largest plan and the load average (the JSON lines gain ``cpu_ms.median_over_repeats``,
``pass_medians`` and ``load_avg_1min``). ``--recheck N`` plans the N slowest seeds of each setting
(by CPU over all passes) three more times and names those whose fastest run is still over 100 ms
(``recheck`` in the JSON lines; every line lists its ten ``slowest_cpu_ms`` as ``[ms, seed]``). On a shared machine even CPU time grows with the load
(cores shared by hyperthreads, caches): compare before/after in alternating passes.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import math
import os
import pstats
import time
import zlib

import numpy as np

from lgmcts.goals import Goal, GoalSet
from lgmcts.outputs import write_atomic
from lgmcts.planner import PlannerConfig, plan, validate_plan
from lgmcts.scene import (Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace, arrangement_problems,
                          find_overlaps, footprint_inside)

CATALOGUE = (  # (name, shape): a fixed object library, as benchmark suites use
    ("block", Box((0.045, 0.045, 0.045))),
    ("block", Box((0.05, 0.03, 0.04))),
    ("bowl", Cylinder(0.03, 0.04)),
    ("cup", Cylinder(0.022, 0.06)),
    ("letter L", Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02),
                        (-0.02, 0.02)), 0.02)),
    ("box", Box((0.06, 0.04, 0.03))),
)
COLORS = ("red", "green", "blue", "yellow", "purple", "orange", "white", "black")
PAIRS = (("line", "spatial"), ("circle", "spatial"), ("line", "tower"), ("rectangle", "spatial"),
         ("circle", "line"), ("rectangle", "line"), ("tower", "spatial"), ("line", "line"))
SIZES = {"line": (3, 5), "circle": (3, 5), "rectangle": (4, 5), "tower": (2, 3), "spatial": (1, 1)}
MIN_GAP_M = 0.005  # m between objects of a generated scene
SLOW_PLAN_MS = 100.0  # ms CPU: the issue 9 target for n10s ("no plan over 100 ms")


def random_scene(rng: np.random.Generator, n: int, ws: Workspace = Workspace()) -> Scene:
    objs: list[SceneObject] = []
    while len(objs) < n:
        name, shape = CATALOGUE[int(rng.integers(len(CATALOGUE)))]
        o = SceneObject(len(objs), name, COLORS[len(objs) % len(COLORS)], shape,
                        Pose2D(float(rng.uniform(*ws.x)), float(rng.uniform(*ws.y)), float(rng.uniform(-math.pi, math.pi))))
        if footprint_inside(ws, o.footprint) and all(o.footprint.distance(q.footprint) >= MIN_GAP_M for q in objs):
            objs.append(o)
    return Scene(ws, tuple(objs))


def _goal(rng, pattern: str, pool: list[int], scene: Scene, reserve: int = 0) -> Goal:
    """A goal over objects of ``pool``, leaving at least ``reserve`` of them unused."""
    lo, hi = SIZES[pattern]
    k = max(lo, min(int(rng.integers(lo, hi + 1)), len(pool) - reserve))
    if pattern == "spatial":
        obj, anchor = (int(i) for i in rng.choice(pool, 2, replace=False))
        rel = (("left",), ("right",), ("front",), ("behind",), ("left", "front"), ("right", "behind"))[int(rng.integers(6))]
        return Goal("spatial", (obj,), rel, anchor)
    if pattern == "tower":  # stack on shapes whose centre is on their footprint
        pool = [i for i in pool if scene.obj(i).name != "letter L"]
    return Goal(pattern, tuple(int(i) for i in rng.choice(pool, k, replace=False)))


def with_stacks(scene: Scene, rng: np.random.Generator, k: int) -> Scene:
    """Put up to ``k`` objects on others (centred, random yaw); keeps only physically valid stacks."""
    for _ in range(4 * k):
        if k == 0:
            break
        top, base = (int(i) for i in rng.choice(scene.ids, 2, replace=False))
        if scene.children(top) or scene.obj(base).on is not None or scene.children(base):
            continue
        if scene.obj(base).name in ("letter L", "bowl") or scene.obj(base).shape.height > 0.05:
            continue
        b = scene.pose(base)
        trial = scene.with_pose(top, Pose2D(b.x, b.y, float(rng.uniform(-math.pi, math.pi))), base)
        if not arrangement_problems(trial):
            scene, k = trial, k - 1
    return scene


def case(setting: str, seed: int) -> tuple[Scene, GoalSet]:
    rng = np.random.default_rng([zlib.crc32(setting.encode()), seed])
    if setting == "reference":
        n = int(rng.integers(6, 11))
        scene = random_scene(rng, n)
        ids = list(scene.ids)
        line = tuple(int(i) for i in rng.choice(ids, 4, replace=False))
        rest = [i for i in ids if i not in line]
        obj = int(rng.choice(rest))
        anchor = int(rng.choice([i for i in ids if i != obj]))
        rel = (("left",), ("right",), ("front",), ("behind",))[int(rng.integers(4))]
        return scene, GoalSet((Goal("line", line), Goal("spatial", (obj,), rel, anchor)))
    n = int(setting[1:].rstrip("s"))
    scene = random_scene(rng, n)
    if setting.endswith("s"):
        scene = with_stacks(scene, rng, int(rng.integers(2, 4)))
    ids = list(scene.ids)
    while True:  # redraw pairs that do not fit the object count (e.g. rectangle + line among 6)
        a, b = PAIRS[int(rng.integers(len(PAIRS)))]
        try:
            g1 = _goal(rng, a, ids, scene, reserve=SIZES[b][0] + 2)
            used = set(g1.objects) | ({g1.anchor} if g1.anchor is not None else set())
            g2 = _goal(rng, b, [i for i in ids if i not in used], scene)
        except ValueError:
            continue
        return scene, GoalSet((g1, g2))


def pct(values, q):
    return float(np.percentile(values, q)) if values else float("nan")


def run_setting(setting: str, seeds: int, config: PlannerConfig) -> dict:
    times, cpu, iters, lengths, statuses, overlaps, by_seed = [], [], [], [], {}, 0, []
    for seed in range(seeds):
        scene, goals = case(setting, seed)
        t0, c0 = time.perf_counter(), time.process_time()
        res = plan(scene, goals, config, seed=seed)
        dt, dc = time.perf_counter() - t0, time.process_time() - c0
        statuses[res.status] = statuses.get(res.status, 0) + 1
        if res.status == "solved":
            times.append(dt * 1e3)
            cpu.append(dc * 1e3)
            by_seed.append((dc * 1e3, seed))
            iters.append(res.iterations)
            lengths.append(len(res.plan.actions))
            if not validate_plan(scene, goals, res.plan).ok or find_overlaps(res.final_scene):
                overlaps += 1
    return {
        "setting": setting, "seeds": seeds, "statuses": statuses,
        "solved": statuses.get("solved", 0) / seeds,
        "time_ms": {"median": pct(times, 50), "p90": pct(times, 90), "max": max(times, default=float("nan"))},
        "cpu_ms": {"median": pct(cpu, 50), "p90": pct(cpu, 90), "max": max(cpu, default=float("nan"))},
        "iterations": {"median": pct(iters, 50), "p90": pct(iters, 90), "max": max(iters, default=0)},
        "actions": {"median": pct(lengths, 50), "mean": float(np.mean(lengths)) if lengths else float("nan"),
                    "max": max(lengths, default=0)},
        "plans_with_overlaps": overlaps,
        "slowest_cpu_ms": [[round(c, 2), sd] for c, sd in sorted(by_seed, reverse=True)[:10]],
    }


def recheck(setting: str, seeds: list[int], config: PlannerConfig, runs: int = 3) -> list[dict]:
    """Plan each of ``seeds`` ``runs`` more times: CPU time (ms) of each run and iterations."""
    out = []
    for seed in seeds:
        scene, goals = case(setting, seed)
        cpu, res = [], None
        for _ in range(runs):
            c0 = time.process_time()
            res = plan(scene, goals, config, seed=seed)
            cpu.append((time.process_time() - c0) * 1e3)
        out.append({"seed": seed, "iterations": res.iterations, "cpu_ms": [round(c, 2) for c in cpu]})
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=50, help="scenes per setting (default 50)")
    ap.add_argument("--settings", default="reference,n6,n10,n10s,n20,n30", help="comma-separated settings")
    ap.add_argument("--profile", metavar="SETTING", help="cProfile one setting and print the top functions")
    ap.add_argument("--json", metavar="FILE", help="also write one JSON line per setting here")
    ap.add_argument("--samples", type=int, default=5, help="K, samples per goal and node (default 5)")
    ap.add_argument("--cell", type=float, default=0.005, help="grid cell (m); 0.01 gives the authors' 40 x 80 grid")
    ap.add_argument("--refine", action="store_true", help="refine for shorter plans (200 extra iterations)")
    ap.add_argument("--recheck", type=int, default=0, metavar="N",
                    help="plan the N slowest seeds of each setting (by CPU, over all passes) 3 more times and "
                         "count those whose fastest run is over 100 ms (a busy moment, or a slow plan)")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="run each setting N times; print each pass's median CPU time and their median, "
                         "and the load average (a shared machine: compare medians over repeats)")
    args = ap.parse_args()
    config = PlannerConfig(samples=args.samples, cell_m=args.cell, refine=args.refine, refine_iter=200)
    print(f"config: K = {config.samples}, cell {config.cell_m * 1000:.0f} mm, max_iter {config.max_iter}, "
          f"refine {config.refine}")

    scene, goals = case("reference", 10_000)
    t0 = time.perf_counter()
    plan(scene, goals, config, seed=0)
    print(f"cold first plan (imports, kernels and priors uncached): {(time.perf_counter() - t0) * 1e3:.1f} ms")

    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        run_setting(args.profile, args.seeds, config)
        prof.disable()
        pstats.Stats(prof).sort_stats("cumulative").print_stats(30)
        return

    rows = []
    print(f"{'setting':10s} {'solved':>7s} {'t med':>8s} {'t p90':>8s} {'t max':>9s} {'it med':>7s} {'it p90':>7s} "
          f"{'it max':>7s} {'acts':>5s} {'overlaps':>8s} {'cpu med':>8s} {'cpu max':>8s}")
    for setting in args.settings.split(","):
        passes = [run_setting(setting, args.seeds, config) for _ in range(max(1, args.repeat))]
        r = passes[0]
        if len(passes) > 1:
            meds = sorted(p["cpu_ms"]["median"] for p in passes)
            r = min(passes, key=lambda p: abs(p["cpu_ms"]["median"] - meds[len(meds) // 2]))
            r["cpu_ms"]["median_over_repeats"] = meds[len(meds) // 2]
            r["cpu_ms"]["pass_medians"] = [p["cpu_ms"]["median"] for p in passes]
            r["cpu_ms"]["max_worst_pass"] = max(p["cpu_ms"]["max"] for p in passes)
            r["cpu_ms"]["max_best_pass"] = min(p["cpu_ms"]["max"] for p in passes)
        r["load_avg_1min"] = round(os.getloadavg()[0], 2)
        rows.append(r)
        t, it = r["time_ms"], r["iterations"]
        print(f"{setting:10s} {r['solved']:7.0%} {t['median']:7.1f}ms {t['p90']:7.1f}ms {t['max']:8.1f}ms "
              f"{it['median']:7.0f} {it['p90']:7.0f} {it['max']:7d} {r['actions']['median']:5.0f} "
              f"{r['plans_with_overlaps']:8d} {r['cpu_ms']['median']:6.1f}ms {r['cpu_ms']['max']:6.1f}ms   {r['statuses']}")
        if args.recheck:
            worst: dict[int, float] = {}
            for p in passes:
                for c, sd in p["slowest_cpu_ms"]:
                    worst[sd] = max(worst.get(sd, 0.0), c)
            picked = sorted(worst, key=lambda sd: -worst[sd])[:args.recheck]
            r["recheck"] = recheck(setting, picked, config)
            over = [x["seed"] for x in r["recheck"] if min(x["cpu_ms"]) > SLOW_PLAN_MS]
            print(f"{'':10s} recheck of the {len(picked)} slowest: " + "; ".join(
                f"seed {x['seed']} ({x['iterations']} it) {'/'.join(f'{c:.0f}' for c in x['cpu_ms'])} ms"
                for x in r["recheck"]) + f"; fastest run over {SLOW_PLAN_MS:.0f} ms: {over or 'none'}")
        if "median_over_repeats" in r["cpu_ms"]:
            c = r["cpu_ms"]
            print(f"{'':10s} cpu median over {len(c['pass_medians'])} passes {c['median_over_repeats']:.2f} ms "
                  f"(passes {', '.join(f'{m:.2f}' for m in c['pass_medians'])}); largest plan "
                  f"{c['max_best_pass']:.1f}-{c['max_worst_pass']:.1f} ms; load average {r['load_avg_1min']}")
    if args.json:
        write_atomic(args.json, "".join(json.dumps(r) + "\n" for r in rows))


if __name__ == "__main__":
    main()
