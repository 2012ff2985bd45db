"""Every perception error of a round trip, one line each, with its likely cause.

    MUJOCO_GL=egl python benchmarks/perceive_errors.py [--n 40] [--seed 1] [--masks] [--cache DIR]
        [--size-tol-mm 5] [--yaw-tol-deg 5] [--json]

Renders the scenes of :mod:`lgmcts.perception.catalogue` (realistic noise, as
``benchmarks/perceive_accuracy.py``), perceives them and lists, per scene, every true object
missed, every perceived object invented, and every matched object whose support, shape, size
(over ``--size-tol-mm``) or yaw (over ``--yaw-tol-deg``, modulo symmetry) is wrong: true vs perceived, and a cause read off the true instance
masks of the render:

* ``fully hidden``: no pixel of the object is visible in the true segmentation (what is on it
  covers it; no camera placed there sees it) -- physically impossible to perceive;
* ``warned hidden``: missed, and perception warned that the object it lies under rests on
  something it cannot see (the honest answer);
* ``merged into P``: most of its visible pixels went to perceived object P (matched to another);
* ``split of T``: an invented object whose pixels are mostly of true object T, matched to
  another perceived one; ``table/shadow``: pixels mostly of no object (edges, noise);
* ``lower member``: an object with others on it (its footprint seen only around them), with the
  fraction of its footprint the camera sees;
* ``thin``, ``touching`` (a neighbour within 6 mm), ``far`` (more than 0.75 m from the camera).

``--cache DIR`` keeps the rendered, noisy frames (``.npz``) for the next run. Seed 1 is the
development split (seeds 2 and 3 too, to widen it); seed 0 the test split (report it, do not tune on it).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from lgmcts.perception.catalogue import KINDS, _dims, catalogue_scene, score_scene  # noqa: E402
from lgmcts.perception.noise import apply_noise  # noqa: E402
from lgmcts.perception.perceive import perceive_frame  # noqa: E402
from lgmcts.perception.render import Frame, render_frame  # noqa: E402
from lgmcts.scene.shapes import footprint_at  # noqa: E402

TOUCH_M = 0.006
FAR_M = 0.75
THIN_M = 0.012


def frame_of(i: int, seed: int, noise: str, cache: Path | None) -> Frame:
    """The noisy render of catalogue scene ``i`` (from ``cache`` when it holds it)."""
    from lgmcts.perception.camera import default_camera

    path = cache / f"s{seed}_{noise}_{i}.npz" if cache else None
    if path is not None and path.exists():
        z = np.load(path)
        return Frame(z["rgb"], z["depth_m"], default_camera(), z["segmentation"])
    frame = apply_noise(render_frame(catalogue_scene(i, seed=seed)), noise, seed=1000 * seed + i)
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.npz")
        np.savez_compressed(tmp, rgb=frame.rgb, depth_m=frame.depth_m, segmentation=frame.segmentation)
        tmp.replace(path)
    return frame


def _desc(o) -> str:
    dims = "x".join(f"{d * 1000:.0f}" for d in _dims(o.shape))
    return f"{o.id} {o.color} {o.name} {o.shape.type} {dims} mm on={o.on}"


def diagnose(i: int, seed: int, noise: str, masks: bool, cache: Path | None, size_tol_m: float,
             yaw_tol_deg: float = 5.0) -> list[dict]:
    truth = catalogue_scene(i, seed=seed)
    frame = frame_of(i, seed, noise, cache)
    res = perceive_frame(frame, masks=frame.segmentation if masks else None)
    sc = score_scene(truth, res.scene)
    seg = frame.segmentation.astype(np.int64)
    labels = res.debug["pixel_labels"]
    cam = frame.camera
    rows = []
    fps = {o.id: footprint_at(o.shape, o.pose) for o in truth.objects}
    to_perceived = {o.true_id: o.perceived_id for o in sc.objects}

    def causes_true(t) -> list[str]:
        out = []
        n_vis = int(np.count_nonzero(seg == t.id + 1))
        if truth.children(t.id):
            # the visible part of the top face: the footprint minus what lies on it
            above = [fps[j] for j in truth.above(t.id)]
            from shapely.ops import unary_union
            share = 1.0 - fps[t.id].intersection(unary_union(above)).area / fps[t.id].area
            out.append(f"lower member (top {share:.0%} uncovered, {n_vis} px)")
        if n_vis == 0:
            out.append("fully hidden")
        if t.height < THIN_M:
            out.append(f"thin ({t.height * 1000:.0f} mm)")
        near = [j for j in fps if j != t.id and fps[j].distance(fps[t.id]) < TOUCH_M
                and j not in truth.above(t.id) and t.id not in truth.above(j)]
        if near:
            out.append(f"touching {near}")
        dist = float(np.linalg.norm(np.array([t.pose.x, t.pose.y, t.height]) - np.asarray(cam.position_m)))
        if dist > FAR_M:
            out.append(f"far ({dist:.2f} m)")
        return out

    for tid in sc.missed:
        t = truth.obj(tid)
        c = causes_true(t)
        on_top = [j for j in truth.above(tid)]
        got = {int(v) - 1 for v in np.unique(labels[seg == tid + 1]) if v > 0}
        if got:
            c.append(f"merged into perceived {sorted(got)}")
        warned = [p for p in res.hidden_under if any(to_perceived.get(j) == p for j in on_top)]
        if warned:
            c.append("warned hidden")
        rows.append({"scene": i, "kind": "missed", "true": _desc(t), "perceived": None, "cause": c})
    for pid in sc.invented:
        p = res.scene.obj(pid)
        under = seg[labels == pid + 1]
        ids, counts = np.unique(under, return_counts=True)
        major = int(ids[np.argmax(counts)]) - 1 if len(ids) else -1
        share = float(counts.max() / counts.sum()) if len(ids) else 0.0
        if major < 0:
            cause = [f"table/shadow ({share:.0%} of its pixels on no object)"]
        else:
            tm = truth.obj(major)
            cause = [f"split of true {major} ({tm.name} {tm.shape.type}, {share:.0%} of its pixels)"
                     + (f", matched to perceived {to_perceived[major]}" if major in to_perceived else "")]
            cause += causes_true(tm)
        rows.append({"scene": i, "kind": "invented", "true": None, "perceived": _desc(p), "cause": cause,
                     "top_mm": round(1000 * (res.scene.base_z(pid) + p.height), 1)})
    for o in sc.objects:
        t, p = truth.obj(o.true_id), res.scene.obj(o.perceived_id)
        kinds = []
        if not o.support_ok:
            kinds.append("support")
        if not o.shape_ok:
            kinds.append("shape")
        elif o.size_err_m > size_tol_m:
            kinds.append(f"size {o.size_err_m * 1000:.1f} mm")
        if not o.color_ok:
            kinds.append("colour")
        if o.shape_ok and o.yaw_err_rad is not None and o.yaw_err_rad > math.radians(yaw_tol_deg):
            kinds.append(f"yaw {math.degrees(o.yaw_err_rad):.1f} deg")
        for k in kinds:
            rows.append({"scene": i, "kind": k.split()[0], "what": k, "true": _desc(t), "perceived": _desc(p),
                         "cause": causes_true(t)})
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--noise", default="realistic", choices=["none", "realistic"])
    ap.add_argument("--masks", action="store_true")
    ap.add_argument("--cache", type=Path, default=None)
    ap.add_argument("--size-tol-mm", type=float, default=5.0)
    ap.add_argument("--yaw-tol-deg", type=float, default=5.0)
    ap.add_argument("--json", action="store_true", help="one JSON line per error")
    args = ap.parse_args(argv)
    tally: dict[str, int] = {}
    for i in range(args.start, args.start + args.n):
        for row in diagnose(i, args.seed, args.noise, args.masks, args.cache, args.size_tol_mm / 1000,
                              args.yaw_tol_deg):
            tally[row["kind"]] = tally.get(row["kind"], 0) + 1
            if "fully hidden" in row["cause"]:
                tally["fully hidden"] = tally.get("fully hidden", 0) + 1
            if args.json:
                print(json.dumps(row))
            else:
                what = row.get("what", row["kind"])
                print(f"scene {i:2d} ({KINDS[i % 4]:9s}) {what:14s} true [{row['true']}] got [{row['perceived']}]"
                      f" cause: {'; '.join(row['cause']) or '?'}")
    print(json.dumps({"seed": args.seed, "masks": args.masks, "scenes": args.n, **tally}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
