"""Speed of f_free and exact checks on random scenes of 6, 10, 20 and 30 objects.

Run: ``.venv/bin/python benchmarks/freespace_speed.py [--repeat N]``. Prints one JSON line
per scene size with median times: ``free_mask_ms`` (obstacle rasters cached, as in the
planner's hot loop where most objects stay put), ``free_mask_cold_ms`` (all caches
cleared), ``free_mask_exact_ms`` (``exact=True``, warm caches), ``sample_pose_ms`` (mask +
draw + exact confirmation), ``exact_free_us`` and ``colliders_us``, ``sample_pose_blocked_ms`` (a 2 mm Gaussian prior on top of another
object, so the fast product is empty and the exact fallback runs); plus the fraction of
exactly free cell centres the fast mask marks (``mask_recall``) and how many of 1000 sampled
centres it marks free wrongly (``mask_false_free``, must be 0).
Grid: the default 5 mm cells on a 0.4 m x 0.8 m table (160 x 80 cells).
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import numpy as np

from lgmcts import freespace as fs
from lgmcts.patterns.curve import gaussian_density
from lgmcts.scene import Box, Cylinder, Pose2D, Prism, Scene, SceneObject, Workspace, footprint_inside
from lgmcts.scene.grid import Grid

SHAPES = (
    Box((0.05, 0.05, 0.05)),
    Box((0.10, 0.03, 0.04)),
    Cylinder(0.03, 0.06),
    Prism(((-0.02, -0.02), (0.02, -0.02), (0.02, -0.01), (-0.01, -0.01), (-0.01, 0.02), (-0.02, 0.02)), 0.02),
)


def random_scene(n: int, seed: int) -> Scene:
    rng = np.random.default_rng(seed)
    ws = Workspace()
    objs: list[SceneObject] = []
    while len(objs) < n:
        o = SceneObject(len(objs), "thing", "red", SHAPES[int(rng.integers(len(SHAPES)))],
                        Pose2D(rng.uniform(*ws.x), rng.uniform(*ws.y), rng.uniform(-math.pi, math.pi)))
        if footprint_inside(ws, o.footprint) and not any(o.footprint.intersection(q.footprint).area > 0 for q in objs):
            objs.append(o)
    return Scene(ws, tuple(objs))


def _median_ms(fn, repeat: int) -> float:
    times = []
    for k in range(repeat):
        t = time.perf_counter()
        fn(k)
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times)


def measure(n: int, repeat: int) -> dict:
    scene = random_scene(n, seed=n)
    grid = Grid(scene.workspace)
    rng = np.random.default_rng(0)
    yaws = rng.uniform(-math.pi, math.pi, repeat)
    poses = [Pose2D(rng.uniform(0.3, 0.7), rng.uniform(-0.4, 0.4), y) for y in yaws]
    movers = [k % n for k in range(repeat)]

    def cold(k):
        fs._obstacle_cells.cache_clear()
        fs.footprint_kernel.cache_clear()
        fs.free_mask(scene, movers[k], yaws[k], grid)

    for k in range(repeat):  # warm the caches the hot loop would have
        fs.free_mask(scene, movers[k], yaws[k], grid)
    row = {
        "objects": n,
        "grid": list(grid.shape),
        "free_mask_ms": _median_ms(lambda k: fs.free_mask(scene, movers[k], yaws[k], grid), repeat),
        "free_mask_cold_ms": _median_ms(cold, repeat),
    }
    row["free_mask_exact_ms"] = _median_ms(
        lambda k: fs.free_mask(scene, movers[k], yaws[k], grid, exact=True), max(10, repeat // 10))
    for k in range(repeat):
        fs.free_mask(scene, movers[k], yaws[k], grid)
    row["sample_pose_ms"] = _median_ms(lambda k: fs.sample_pose(scene, movers[k], grid, rng, yaw=yaws[k]), repeat)
    # A concentrated prior (sigma 2 mm) centred on another object: the fast product is empty,
    # so this is the cost of a failed goal sample including the exact fallback.
    blocked = [gaussian_density(grid, (scene.pose(m).x, scene.pose(m).y), 0.002, 3.0) for m in range(n)]
    row["sample_pose_blocked_ms"] = _median_ms(
        lambda k: fs.sample_pose(scene, (k + 1) % n, grid, rng, yaw=yaws[k], density=blocked[k % n]), repeat)
    row["exact_free_us"] = 1e3 * _median_ms(lambda k: fs.exact_free(scene, movers[k], poses[k]), repeat)
    row["colliders_us"] = 1e3 * _median_ms(lambda k: fs.colliders(scene, movers[k], poses[k]), repeat)
    # How much exactly free space the conservative mask keeps (cell centres, one object, one yaw).
    mask = fs.free_mask(scene, 0, 0.3, grid)
    cells = np.argwhere(np.ones(grid.shape, bool))[rng.choice(grid.ny * grid.nx, 1000, replace=False)]
    exact = np.array([fs.exact_free(scene, 0, Pose2D(grid.xs[j], grid.ys[i], 0.3)) for i, j in cells])
    row["mask_recall"] = float(mask[cells[:, 0], cells[:, 1]][exact].mean()) if exact.any() else None
    row["mask_false_free"] = int((mask[cells[:, 0], cells[:, 1]] & ~exact).sum())
    return {k: round(v, 3) if isinstance(v, float) else v for k, v in row.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=200)
    args = ap.parse_args()
    for n in (6, 10, 20, 30):
        print(json.dumps(measure(n, args.repeat)))


if __name__ == "__main__":
    main()
