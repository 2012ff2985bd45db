"""``lgmcts perceive``: an RGB-D frame to an ``lgmcts.scene/1`` scene.

    lgmcts perceive --rgb RGB --depth DEPTH --camera CAM [--masks MASKS.png] [--labels LABELS.json]
                    [--workspace X0 X1 Y0 Y1] [--out SCENE.json] [--json] [--debug-dir DIR]

The scene goes to ``--out`` (else it is printed with ``--json``, else summarised).
``--debug-dir`` writes overlay.png (segments on the image), topview.png (fitted footprints on
the height map), scene.png (as ``lgmcts show`` draws it) and perception.json.
Exit codes: 0 perceived (warnings about left-out segments go to stderr), 2 bad input.
"""

from __future__ import annotations

import json
import sys


def add_input_args(p) -> None:
    p.add_argument("--rgb", required=True, metavar="RGB", help="colour image (PNG/JPEG), registered to the depth")
    p.add_argument("--depth", required=True, metavar="DEPTH", help="depth.npy (metres) or 16-bit PNG (depth units)")
    p.add_argument("--camera", required=True, metavar="CAM", help="camera file (lgmcts.camera/1)")
    p.add_argument("--masks", metavar="MASKS", help="instance-id PNG from a 2-D segmenter (0 = background)")
    p.add_argument("--labels", metavar="LABELS", help='JSON {"<mask id>": "name"} from a detector')
    p.add_argument("--workspace", nargs=4, type=float, metavar=("X0", "X1", "Y0", "Y1"),
                   help="workspace bounds (m); default: the table top's extent")


def register(sub) -> None:
    p = sub.add_parser("perceive", help="perceive a scene from an RGB-D image and its camera",
                       description="Back-project, fit the table, segment, fit footprints, name colours and "
                                   "shapes: write an lgmcts.scene/1 scene.")
    add_input_args(p)
    p.add_argument("--out", metavar="SCENE", help="write the scene here")
    p.add_argument("--json", action="store_true", help="print the scene JSON")
    p.add_argument("--debug-dir", metavar="DIR", help="write debug pictures here")
    p.add_argument("--seed", type=int, default=0, help="seed of the plane fit (default 0)")
    p.set_defaults(func=run)


def perceive_args(args):
    """Load the inputs named by ``args`` and perceive (shared with ``lgmcts run``)."""
    from lgmcts.errors import PerceptionError
    from lgmcts.perception.camera import load_camera
    from lgmcts.perception.io import read_depth, read_labels, read_masks, read_rgb
    from lgmcts.perception.perceive import perceive
    from lgmcts.scene import Workspace

    cam = load_camera(args.camera)
    rgb = read_rgb(args.rgb)
    depth = read_depth(args.depth, cam.depth_unit_m)
    masks = read_masks(args.masks) if args.masks else None
    labels = read_labels(args.labels) if args.labels else None
    ws = None
    if args.workspace:
        x0, x1, y0, y1 = args.workspace
        if not (x0 < x1 and y0 < y1):
            raise PerceptionError(f"--workspace {x0} {x1} {y0} {y1} is empty.", remedy="Give X0 < X1 and Y0 < Y1 (m).")
        ws = Workspace((x0, x1), (y0, y1))
    return perceive(rgb, depth, cam, masks=masks, labels=labels, workspace=ws, seed=getattr(args, "seed", 0))


def describe(result) -> str:
    lines = [f"perceived {len(result.scene.objects)} object(s) in {result.time_s * 1000:.0f} ms:"]
    for o, info in zip(result.scene.objects, result.objects):
        on = f" on {o.on}" if o.on is not None else ""
        lines.append(f"  {o.id:2d}. {o.color} {o.name} ({info.kind}, fit {info.iou:.2f}) at "
                     f"[{o.pose.x:.3f}, {o.pose.y:.3f}, {o.pose.yaw:.2f}], height {o.height * 1000:.0f} mm{on}")
    return "\n".join(lines)


def run(args) -> int:
    from lgmcts.perception.io import atomic_write_text, write_debug
    from lgmcts.scene.io import scene_to_dict

    result = perceive_args(args)
    for w in result.warnings:
        print(f"warning: {w}", file=sys.stderr)
    doc = json.dumps(scene_to_dict(result.scene), indent=1) + "\n"
    written = []
    if args.out:
        written.append(atomic_write_text(args.out, doc))
    if args.debug_dir:
        written.extend(write_debug(result, args.debug_dir))
    if args.json:
        print(doc, end="")
    else:
        print(describe(result))
        if written:
            print("wrote: " + ", ".join(written))
    return 0
