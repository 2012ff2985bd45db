"""Perception accuracy on a seeded catalogue of rendered scenes (lgmcts.perception.catalogue).

    MUJOCO_GL=egl python benchmarks/perceive_accuracy.py [--n 40] [--seed 0] [--noise realistic] [--masks]
        [--verbose] [--cache DIR]

Renders each scene from the default D455-like camera, adds seeded sensor noise, perceives it
(without masks unless --masks: then the true instance masks are given) and prints the pooled
figures of lgmcts.perception.catalogue.summarise, per scene kind and overall, as JSON lines.
Seeds 1, 2 and 3 are development splits the thresholds were tuned on (5 and 6 too, for the footprint
fits); seed 0 is the test split.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

from lgmcts.perception.catalogue import KINDS, catalogue_scene, score_scene, summarise  # noqa: E402
from lgmcts.perception.perceive import perceive_frame  # noqa: E402
from perceive_errors import frame_of  # noqa: E402  (benchmarks/, beside this script)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40)
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--noise", default="realistic", choices=["none", "realistic"])
    ap.add_argument("--masks", action="store_true")
    ap.add_argument("--verbose", action="store_true")
    ap.add_argument("--cache", type=Path, default=None, help="keep the rendered, noisy frames here (.npz)")
    args = ap.parse_args(argv)
    by_kind = {k: [] for k in KINDS}
    for i in range(args.start, args.start + args.n):
        scene = catalogue_scene(i, seed=args.seed)
        frame = frame_of(i, args.seed, args.noise, args.cache)
        res = perceive_frame(frame, masks=frame.segmentation if args.masks else None)
        sc = score_scene(scene, res.scene)
        by_kind[KINDS[i % len(KINDS)]].append(sc)
        if args.verbose:
            bad = [o for o in sc.objects if o.centre_err_m > 0.008 or (o.yaw_err_rad or 0) > 0.087
                   or o.size_err_m > 0.005 or not (o.shape_ok and o.color_ok and o.support_ok)]
            print(f"scene {i} ({KINDS[i % 4]}): {len(scene.objects)} objects, missed {sc.missed}, invented "
                  f"{sc.invented}, warnings {list(res.warnings)}", file=sys.stderr)
            for o in bad:
                t = scene.obj(o.true_id)
                q = res.scene.obj(o.perceived_id)
                print(f"   true {t.id} {t.color} {t.name} {t.shape.type} on={t.on} | got {q.color} {q.name} "
                      f"{q.shape.type} on={q.on} centre {o.centre_err_m * 1000:.1f} mm yaw "
                      f"{(o.yaw_err_rad or 0) * 57.3:.1f} deg size {o.size_err_m * 1000:.1f} mm", file=sys.stderr)
    for k, v in by_kind.items():
        if v:
            print(json.dumps({"kind": k, "scenes": len(v), **summarise(v)}))
    allv = [s for v in by_kind.values() for s in v]
    print(json.dumps({"kind": "all", "scenes": len(allv), "noise": args.noise, "masks": args.masks,
                      "seed": args.seed, **summarise(allv)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
