"""``lgmcts show-prior SCENE --goal G [--index N] [--placed K] [--seed S] [--out prior.png]``.

Draws, for goal ``N`` (counting from 0) of the goal file, the paper's Fig. 4-style picture
for its next member after ``K`` members have been placed (drawn one by one from
``f_prior x f_free`` with seed ``S``): the scene, ``f_prior``, ``f_free`` and their product;
and the Fig. 3-style sequence of the prior for ``K = 0..3``. Outputs: ``--out`` (default
``<scene stem>-prior.png``) and the same name with ``-sequence`` added.
Exit codes: 0 written, 2 bad input.
"""

from __future__ import annotations

import sys

from lgmcts.cli import argtypes


def register(sub) -> None:
    p = sub.add_parser("show-prior", help="draw the prior, f_free and their product for a goal's next object "
                                          "(and a -sequence picture of the prior as members are placed)",
                       description="Draw the pattern prior f_prior, the free space f_free and their product for "
                                   "the next object of a goal (like the paper's Fig. 4), and the prior as the "
                                   "goal's members are placed one by one (like Fig. 3).")
    p.add_argument("scene", metavar="SCENE", help="scene file (lgmcts.scene/1 JSON)")
    p.add_argument("--goal", required=True, metavar="G", help="goal file (lgmcts.goal/1 JSON)")
    p.add_argument("--index", type=argtypes.index, default=0, metavar="N",
                   help="which goal of the file, counting from 0 (default 0)")
    p.add_argument("--placed", type=argtypes.index, default=None, metavar="K",
                   help="members placed before the pictured one (default: 2, at most n - 1)")
    p.add_argument("--seed", type=argtypes.seed, default=0, metavar="S",
                   help="seed for placing the members (default 0)")
    p.add_argument("--out", metavar="FILE",
                   help="picture to write (default: <scene stem>-prior.png); the sequence picture goes next to it, "
                        "named with -sequence added (FILE-sequence.png)")
    p.add_argument("--force", action="store_true", help="replace existing pictures (never an input)")
    p.set_defaults(func=run)


def run(args) -> int:
    import numpy as np

    from lgmcts.cli.show import load_scene_and_goals, output_path, write_figure
    from lgmcts.errors import GoalError
    from lgmcts.viz.prior_plot import prior_panels, sample_members, save_prior_png, save_prior_sequence_png

    from lgmcts.outputs import check_writable

    out = output_path(args.out, args.scene, "-prior.png", inputs=(args.goal,), force=args.force)
    seq_out = check_writable(out.with_name(f"{out.stem}-sequence{out.suffix}"), inputs=(args.scene, args.goal),
                             force=args.force)
    scene, goals = load_scene_and_goals(args.scene, args.goal)
    n_goals = len(goals.goals)
    if not 0 <= args.index < n_goals:
        raise GoalError(f"{args.goal}: --index {args.index} is out of range; the file has {n_goals} goal(s).",
                        remedy=f"Give --index between 0 and {n_goals - 1}.")
    if goals.goals[args.index].anchors:  # a choice of anchors: draw the one the planner tries first
        from lgmcts.planner.anchors import anchor_resolutions

        goals = next(anchor_resolutions(goals, scene))
        print(f"note: goal {args.index} lists anchors; drawn with anchor {goals.goals[args.index].anchor}, "
              "the planner's first choice")
    goal = goals.goals[args.index]
    n = len(goal.objects)
    k = min(2, n - 1) if args.placed is None else args.placed
    if not 0 <= k <= n - 1:
        raise GoalError(f"--placed {k} does not fit goal {args.index} ({goal.describe()}), which has {n} members.",
                        remedy=f"Give --placed between 0 and {n - 1}.")
    rng = np.random.default_rng(args.seed)
    after, placed = sample_members(scene, goals, args.index, k, rng=rng)
    next_id = goal.objects[k]
    written = write_figure(lambda p: save_prior_png(after, goals, args.index, next_id, p, placed=placed), out)
    print(f"wrote {written} (goal {args.index}: {goal.describe()}; object {next_id} after {k} placed)")
    if not prior_panels(after, goals, args.index, next_id, placed=placed).product.any():
        print(f"note: f_prior x f_free is empty for object {next_id} after these {k} placements (seed {args.seed}): "
              "no free position; try another --seed or a smaller --placed", file=sys.stderr)
    seq_rng = np.random.default_rng(args.seed)
    written = write_figure(lambda p: save_prior_sequence_png(scene, goals, args.index, p, rng=seq_rng), seq_out)
    print(f"wrote {written} (prior for K = 0..{min(3, n - 1)} members placed)")
    return 0
