"""``lgmcts show SCENE [--goal G] [--out scene.png]``: draw the table from above.

The picture is in the robot view (+x up the page, +y to the left, the robot below the
table): footprints in their colours, ids and names, stacks, and with ``--goal`` each goal
overlaid. The default output is ``<scene file stem>.png`` in the current directory.
Exit codes: 0 written, 2 bad input (unreadable scene or goal file, goals that do not fit).
"""

from __future__ import annotations

from pathlib import Path

IMAGE_SUFFIXES = (".png", ".svg", ".pdf", ".jpg", ".jpeg")


def register(sub) -> None:
    p = sub.add_parser("show", help="draw a scene (and goals) from above as a picture",
                       description="Draw the table from above as the robot sees it: footprints, ids, names, "
                                   "colours, stacks, and optionally the goals of a goal file.")
    p.add_argument("scene", metavar="SCENE", help="scene file (lgmcts.scene/1 JSON)")
    p.add_argument("--goal", metavar="G", help="goal file (lgmcts.goal/1 JSON) to overlay")
    p.add_argument("--out", metavar="FILE", help="picture to write (.png, .svg, .pdf; default: <scene stem>.png)")
    p.add_argument("--title", help="title of the picture (default: the scene file name)")
    p.add_argument("--force", action="store_true", help="replace an existing picture (never an input)")
    p.set_defaults(func=run)


def output_path(out: str | None, source: str, default_suffix: str, *, inputs=(), force: bool = False) -> Path:
    """``out`` (or ``<stem of source><default_suffix>`` in the cwd) checked before any work:
    a known image suffix, writable, not one of ``inputs``, not an existing file unless ``force``."""
    from lgmcts.errors import OutputError
    from lgmcts.outputs import check_writable

    path = Path(out) if out else Path(Path(source).stem + default_suffix)
    check_writable(path, inputs=(source, *inputs), force=force)
    if path.suffix.lower() not in IMAGE_SUFFIXES:
        raise OutputError(f"cannot write a picture to {str(path)!r}: unknown file type {path.suffix or '(none)'!r}.",
                          remedy=f"Name the output with one of {', '.join(IMAGE_SUFFIXES)}.")
    return path


def load_scene_and_goals(scene_path: str, goal_path: str | None):
    """The scene and (if given) the goals, validated against the scene; raises SceneError/GoalError."""
    from lgmcts.scene import load_scene

    scene = load_scene(scene_path)
    goals = None
    if goal_path:
        from lgmcts.goals import load_goals
        from lgmcts.patterns import validate_goals

        goals = load_goals(goal_path)
        validate_goals(goals, scene)
    return scene, goals


def write_figure(save, path: Path) -> Path:
    """``save(tmp)`` then rename to ``path`` (atomic); file-system failures become OutputError."""
    from lgmcts.outputs import save_atomic

    return save_atomic(path, save)


def run(args) -> int:
    out = output_path(args.out, args.scene, ".png", inputs=(args.goal,), force=args.force)
    scene, goals = load_scene_and_goals(args.scene, args.goal)
    from lgmcts.viz.scene_plot import save_scene_png  # matplotlib: only once the inputs are good
    title = args.title or f"{Path(args.scene).name}: {len(scene.objects)} objects"
    written = write_figure(lambda p: save_scene_png(scene, p, goals=goals, title=title), out)
    print(f"wrote {written}")
    return 0
