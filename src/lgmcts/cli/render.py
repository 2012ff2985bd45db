"""``lgmcts render``: RGB-D images of a scene from a camera, with optional sensor noise.

    lgmcts render SCENE [--camera CAM] [--noise none|realistic] [--seed N] --out DIR

Writes ``DIR/rgb.png``, ``DIR/depth.npy`` (float32 metres, 0 = no reading),
``DIR/segmentation.png`` (16-bit instance ids: object id + 1, 0 for table and background) and
``DIR/camera.json`` (``lgmcts.camera/1``; the documented D455-like default camera unless
``--camera`` is given).
"""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("render", help="render RGB-D images of a scene (MuJoCo) from a camera",
                       description="Render rgb.png, depth.npy, segmentation.png and camera.json of a scene.")
    p.add_argument("scene", metavar="SCENE", help="scene file (lgmcts.scene/1)")
    p.add_argument("--camera", metavar="CAM", help="camera file (lgmcts.camera/1); default: the D455-like camera")
    p.add_argument("--noise", choices=["none", "realistic"], default="none",
                   help="sensor noise: none (default) or realistic (depth noise, dropouts, colour noise)")
    p.add_argument("--seed", type=int, default=0, help="noise seed (default 0)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.set_defaults(func=run)


def run(args) -> int:
    from lgmcts.perception.camera import default_camera, load_camera
    from lgmcts.perception.noise import apply_noise
    from lgmcts.perception.render import render_frame, write_frame
    from lgmcts.scene import load_scene

    scene = load_scene(args.scene)
    cam = load_camera(args.camera) if args.camera else default_camera(scene.workspace)
    frame = apply_noise(render_frame(scene, cam), args.noise, seed=args.seed)
    written = write_frame(frame, args.out)
    print(f"rendered {len(scene.objects)} object(s) with {cam.name} ({cam.width_px}x{cam.height_px}, noise "
          f"{args.noise}): " + ", ".join(written.values()))
    return 0
