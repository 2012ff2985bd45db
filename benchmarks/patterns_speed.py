"""Speed of the pattern priors and success checks on the default grid.

Run: ``.venv/bin/python benchmarks/patterns_speed.py [--repeat N]``. Prints one JSON line
per (pattern, k) with median times of ``density()`` with its caches cleared
(``density_cold_ms``: what a new branch of the search pays) and cached (``density_warm_us``),
of ``sample()`` (``sample_us``), and of the pattern's success check on a completed
arrangement (``check_us``). Six members of 5 cm blocks; spatial: one object next to an
anchor. Grid: the default 5 mm cells on a 0.4 m x 0.8 m table (160 x 80 cells).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from lgmcts.goals import Goal
from lgmcts.patterns import PriorContext, get_pattern
from lgmcts.patterns import curve, spatial, tower
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
from lgmcts.scene.grid import Grid

CACHES = (curve._first_density, curve._second_density, curve._curve_density, curve._affine_maps,
          tower._table_density, tower._delta_density, spatial._sector_density)


def clear_caches() -> None:
    for f in CACHES:
        f.cache_clear()


def completed(goal: Goal, scene: Scene, rng: np.random.Generator) -> tuple[Scene, list]:
    spec = get_pattern(goal.pattern)
    placed: list = []
    for oid in goal.objects:
        ctx = PriorContext(goal, oid, tuple(placed), scene)
        pose = spec.sample(ctx, rng)
        scene = scene.with_pose(oid, pose, spec.support(ctx))
        placed.append((oid, pose))
    return scene, placed


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    objs = tuple(SceneObject(i, "block", "red", Box((0.05, 0.05, 0.05)), Pose2D(0.5, 0.0)) for i in range(7))
    base = Scene(Workspace(), objs).with_pose(6, Pose2D(0.5, 0.0, 0.0))
    grid = Grid(base.workspace)
    goals = {"line": Goal("line", tuple(range(6))), "circle": Goal("circle", tuple(range(6))),
             "rectangle": Goal("rectangle", tuple(range(6))), "tower": Goal("tower", (0, 1, 2)),
             "spatial": Goal("spatial", (0,), ("left", "behind"), anchor=6)}
    for name, goal in goals.items():
        spec = get_pattern(name)
        final, placed = completed(goal, base, rng)
        ks = (0,) if name == "spatial" else (0, 1) if name == "tower" else (0, 1, 2)
        for k in ks:
            ctx = PriorContext(goal, goal.objects[k], tuple(placed[:k]), final)

            def cold():
                clear_caches()
                spec.density(ctx, grid)

            cold_s = median_time(cold, args.repeat)
            warm_s = median_time(lambda: spec.density(ctx, grid), args.repeat)
            sample_s = median_time(lambda: spec.sample(ctx, rng), args.repeat)
            check_s = median_time(lambda: spec.check(goal, final), max(10, args.repeat // 10))
            print(json.dumps({"pattern": name, "k": k, "grid": list(grid.shape),
                              "density_cold_ms": round(cold_s * 1e3, 4), "density_warm_us": round(warm_s * 1e6, 2),
                              "sample_us": round(sample_s * 1e6, 1), "check_us": round(check_s * 1e6, 1)}))


if __name__ == "__main__":
    main()
