"""Perception speed: median wall time per 640 x 480 RGB-D frame, by object count.

    MUJOCO_GL=egl python benchmarks/perceive_speed.py [--counts 0 4 8 12 16] [--repeats 5] [--masks]

Scenes of N kitting and household objects (lgmcts.perception.catalogue's placement) are
rendered once from the default D455-like camera with realistic noise; the time of
lgmcts.perception.perceive (back-projection, plane, segmentation, fits, names) is measured,
not the rendering: wall time and CPU time of the process (on a shared, loaded machine the CPU
time is the fairer figure), and apart the CPU time of its fixed first stage
(lgmcts.perception.tabletop.find_table_top: back-projection, table plane, workspace, heights),
paid whatever the number of objects. Aim: <= 200 ms per frame on the development machine.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from lgmcts.perception.catalogue import _household, _kitting, _place  # noqa: E402
from lgmcts.perception.noise import add_realistic_noise  # noqa: E402
from lgmcts.perception.perceive import perceive_frame  # noqa: E402
from lgmcts.perception.render import render_frame  # noqa: E402
from lgmcts.perception.tabletop import find_table_top  # noqa: E402
from lgmcts.scene import Scene, SceneObject, Workspace  # noqa: E402


def scene_with(n: int, seed: int) -> Scene:
    rng = np.random.default_rng([seed, n])
    ws, placed, objs = Workspace(), [], []
    while len(objs) < n:
        name, shape, colour = _kitting(rng) if rng.random() < 0.6 else _household(rng, ["cup", "can", "box", "fork",
                                                                                      "bowl", "plate"])
        pose = _place(rng, ws, placed, shape, (0.01, 0.03))
        if pose is not None:
            objs.append(SceneObject(len(objs), name, colour, shape, pose))
    return Scene(ws, tuple(objs))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", type=int, nargs="+", default=[0, 4, 8, 12, 16])
    ap.add_argument("--scenes", type=int, default=3, help="scenes per count")
    ap.add_argument("--repeats", type=int, default=3, help="timed runs per scene")
    ap.add_argument("--masks", action="store_true", help="give the true instance masks")
    args = ap.parse_args(argv)
    all_times, all_cpu, all_table = [], [], []
    for n in args.counts:
        times, cpu, table = [], [], []
        for s in range(args.scenes):
            frame = add_realistic_noise(render_frame(scene_with(n, s)), seed=s)
            masks = frame.segmentation if args.masks else None
            perceive_frame(frame, masks=masks)  # warm caches (templates, imports)
            for _ in range(args.repeats):
                t0, c0 = time.perf_counter(), time.process_time()
                perceive_frame(frame, masks=masks)
                times.append(time.perf_counter() - t0)
                cpu.append(time.process_time() - c0)
                c0 = time.process_time()
                find_table_top(frame.depth_m, frame.camera, workspace=None, seed=0)
                table.append(time.process_time() - c0)
        all_times += times
        all_cpu += cpu
        all_table += table
        print(json.dumps({"objects": n, "median_ms": round(1000 * statistics.median(times), 1),
                          "median_cpu_ms": round(1000 * statistics.median(cpu), 1),
                          "table_cpu_ms": round(1000 * statistics.median(table), 1),
                          "min_ms": round(1000 * min(times), 1), "frames": len(times)}))
    print(json.dumps({"objects": "all", "median_ms": round(1000 * statistics.median(all_times), 1),
                      "median_cpu_ms": round(1000 * statistics.median(all_cpu), 1),
                      "table_cpu_ms": round(1000 * statistics.median(all_table), 1), "load": os.getloadavg()[0],
                      "masks": args.masks, "frame": "640x480"}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
