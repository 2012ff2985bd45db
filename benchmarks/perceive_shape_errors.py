"""Every shape, name, size and yaw error of the perception round trips, one line per object.

    MUJOCO_GL=egl python benchmarks/perceive_shape_errors.py [--n 40] [--seed 1] [--cache DIR]
        [--suite elgr-v1 --split dev]

For each catalogue scene (:mod:`lgmcts.perception.catalogue`, realistic noise, no masks) and
each matched object whose shape type or name is wrong, whose size is off by more than 5 mm or
whose yaw is off by more than 5 degrees (modulo symmetry), prints the true and the perceived
name and shape type, the size and yaw errors, the fit's IoU, the distance from the camera
(m, camera centre to the object's top centre), the sample spacing there (mm, distance / fx)
and the hidden fraction (of the true footprint covered by true objects stacked on it).
With ``--suite``, the scenes are the start scenes of the first ``--n`` tasks of that split
(noise seeded as ``bench run --perceive realistic --seed 0`` seeds its first look).
``--cache DIR`` keeps the noisy renders as .npz files (a second run skips MuJoCo).
Seed 1 is the development split; seed 0 the test split (report only).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import shapely  # noqa: E402

from lgmcts.perception.camera import default_camera  # noqa: E402
from lgmcts.perception.catalogue import KINDS, catalogue_scene, score_scene  # noqa: E402
from lgmcts.perception.noise import apply_noise  # noqa: E402
from lgmcts.perception.perceive import perceive  # noqa: E402
from lgmcts.perception.render import render_frame  # noqa: E402

SIZE_TOL_M = 0.005
YAW_TOL_RAD = math.radians(5.0)


def frame_arrays(scene, key: str, seed: int, cache: Path | None):
    """(rgb, depth_m) of the render of ``scene`` with realistic noise seeded by ``seed``."""
    path = cache / f"{key}.npz" if cache else None
    if path is not None and path.exists():
        z = np.load(path)
        return z["rgb"], z["depth"]
    frame = apply_noise(render_frame(scene), "realistic", seed=seed)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.npz")
        np.savez_compressed(tmp, rgb=frame.rgb, depth=frame.depth_m)
        tmp.rename(path)
    return frame.rgb, frame.depth_m


def hidden_fraction(scene, oid: int) -> float:
    """Share of object ``oid``'s true footprint under the objects stacked on it."""
    fp = scene.obj(oid).footprint
    above = [scene.obj(o).footprint for o in scene.above(oid)] if scene.above(oid) else []
    if not above:
        return 0.0
    return float(shapely.union_all(above).intersection(fp).area / fp.area)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cache", type=Path, default=None)
    ap.add_argument("--suite", default=None, help="a benchmark suite id, e.g. elgr-v1")
    ap.add_argument("--split", default="dev", choices=["dev", "test"])
    args = ap.parse_args(argv)
    counts = {"objects": 0, "type": 0, "name": 0, "size": 0, "yaw": 0}
    if args.suite:
        from lgmcts.bench.registry import get_suite

        suite = get_suite(args.suite)
        todo = suite.split(args.split)[args.start:args.start + args.n]
    else:
        todo = range(args.start, args.start + args.n)
    for i in todo:
        if args.suite:
            scene, key, noise_seed, kind = suite.generate(i).scene, f"{args.suite}_{i}", i, args.suite
        else:
            scene, key, noise_seed, kind = catalogue_scene(i, seed=args.seed), f"seed{args.seed}_{i}", \
                1000 * args.seed + i, KINDS[i % 4]
        cam = default_camera(scene.workspace)
        rgb, depth = frame_arrays(scene, key, noise_seed, args.cache)
        res = perceive(rgb, depth, cam, workspace=scene.workspace if args.suite else None)
        sc = score_scene(scene, res.scene)
        info = {o.object_id: o for o in res.objects}
        counts["objects"] += len(sc.objects)
        for o in sc.objects:
            t, q = scene.obj(o.true_id), res.scene.obj(o.perceived_id)
            errs = [k for k, bad in (("type", not o.shape_ok), ("name", not o.name_ok),
                                     ("size", o.shape_ok and o.size_err_m > SIZE_TOL_M),
                                     ("yaw", (o.yaw_err_rad or 0.0) > YAW_TOL_RAD)) if bad]
            if not errs:
                continue
            for k in errs:
                counts[k] += 1
            top = np.array([t.pose.x, t.pose.y, scene.base_z(t.id) + t.height])
            dist = float(np.linalg.norm(top - np.asarray(cam.position_m)))
            yaw = "-" if o.yaw_err_rad is None else f"{math.degrees(o.yaw_err_rad):.1f}"
            print(f"scene {i:2d} {kind:9s} obj {t.id:2d} {','.join(errs):14s} true {t.name:9s} "
                  f"{t.shape.type:8s} got {q.name:9s} {q.shape.type:8s} iou {info[q.id].iou:.3f} "
                  f"size {o.size_err_m * 1000:5.1f} mm yaw {yaw:>5s} dist {dist:.2f} m "
                  f"spacing {dist / cam.fx * 1000:.2f} mm hidden {hidden_fraction(scene, t.id):.2f}"
                  f"{' on' if t.on is not None else ''}")
        for m in sc.missed:
            print(f"scene {i:2d} {kind:9s} obj {m:2d} missed         true {scene.obj(m).name}")
    print(counts, file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
