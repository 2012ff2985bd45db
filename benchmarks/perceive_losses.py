"""Why tasks fail when the planner sees the perceived scene: one line per failed task, with its cause.

    MUJOCO_GL=egl python benchmarks/perceive_losses.py RUN_DIR [--true TRUE_RUN_DIR] [--json]
    MUJOCO_GL=egl python benchmarks/perceive_losses.py --outline N [--split dev]

RUN_DIR is a ``lgmcts bench run ... --perceive clean|realistic|labelled`` directory. For every
failed record, the task is generated again and seen again exactly as the run saw it
(:func:`lgmcts.bench.perceived.perceive_task`, same seed), and the failure is put in one of
the causes of :data:`CAUSES`:

* ``parse: missed``: an object the ground-truth goal names (member or anchor) was not perceived;
* ``parse: misnamed``: such an object was perceived under another name or colour;
* ``parse: other``: the parse failed although every goal object was perceived as it is;
* ``wrong goal``: the parse succeeded but differs from the ground truth;
* ``collision``: execution met another object (the fit error of the two footprints is printed:
  how far the true outline reaches beyond the perceived one, in mm);
* ``misfit pose``: the right goal, executed, but the true end misses it (the pose error of
  the goal objects is printed);
* ``unsettled``, ``other exec``, ``unsolved``, ``crash``: as the record says.

A record whose first look left the instruction ungrounded, or named objects whose names the
camera could not settle (:func:`lgmcts.bench.perceived.names_in_doubt`), is classified on the
second look (:func:`lgmcts.bench.perceived.look_again`), as the run made it.

``--outline N`` measures instead the outline error behind
:data:`lgmcts.perception.margins.OUTLINE_ERROR_M`: over the first N tasks of the split, seen
as ``realistic`` runs see them, how far each true footprint reaches outside its perceived one
(objects seen whole: nothing above them, and named), as median, p90, p95, p99 and maximum.

With ``--true`` a run of the same tasks on true scenes is read too, and tasks that fail there
as well are marked ``(fails on true scenes too)``. The counts per cause close the output.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from collections import Counter

os.environ.setdefault("MUJOCO_GL", "egl")

from lgmcts.bench import get_suite  # noqa: E402
from lgmcts.bench.perceived import UNNAMED, look_again, names_in_doubt, perceive_task  # noqa: E402
from lgmcts.perception.margins import outline_excess_m  # noqa: E402
from lgmcts.errors import LgmctsError  # noqa: E402
from lgmcts.language import parse  # noqa: E402
from lgmcts.scene.geometry import arrangement_problems, object_footprint_at  # noqa: E402

CAUSES = ("parse: missed", "parse: misnamed", "parse: other", "wrong goal", "collision", "misfit pose",
          "unsettled", "other exec", "unsolved", "crash")


def goal_objects(task) -> set[int]:
    """Ids the ground-truth goal names: members, anchors and every acceptable "one X" anchor."""
    ids = set()
    for k, g in enumerate(task.goals.goals):
        ids |= set(g.objects)
        if g.anchor is not None:
            ids |= set(task.anchor_choices.get(k, (g.anchor,)))
    return ids


def reach_beyond_mm(true_obj, seen_obj) -> float:
    """How far (mm) the true outline reaches outside the perceived one (0 when inside)."""
    t = object_footprint_at(true_obj, true_obj.pose)
    s = object_footprint_at(seen_obj, seen_obj.pose)
    return 1000.0 * outline_excess_m(t, s)


def pose_error(true_obj, seen_obj) -> str:
    d = math.hypot(true_obj.pose.x - seen_obj.pose.x, true_obj.pose.y - seen_obj.pose.y)
    return f"{true_obj.id}:{d * 1000:.1f}mm"


def grounded(task, seen) -> bool:
    """Whether the instruction parses on the perceived scene and that scene is a valid arrangement
    (otherwise :func:`lgmcts.bench.methods.evaluate` looks a second time)."""
    try:
        parse(task.instruction, seen)
    except LgmctsError:
        return False
    return not arrangement_problems(seen)


def outline_errors(split: str, n: int) -> list[float]:
    """Outline errors (m) of the objects seen whole on the first ``n`` tasks of ``split``."""
    suite = get_suite("elgr-v1")
    out = []
    for index in suite.split(split)[:n]:
        task = suite.generate(index)
        look = perceive_task(task, "realistic", seed=index)
        seen, truth = look.task.scene, look.truth
        for o in truth.objects:
            if not seen.has(o.id) or truth.above(o.id) or seen.obj(o.id).name == UNNAMED:
                continue
            q = seen.obj(o.id)
            out.append(outline_excess_m(object_footprint_at(o, o.pose), object_footprint_at(q, q.pose)))
    return out


def classify(task, rec: dict, config: dict, *, second_look: bool = True) -> tuple[str, str]:
    """(cause, detail) of one failed record (``second_look`` False: of a run made before the
    benchmark looked a second time)."""
    failure = rec["failure"] or ""
    kind = failure.split(":", 1)[0]
    if kind == "crash":
        return "crash", failure
    if kind in ("unsolved", "goal", "budget", "infeasible"):
        return "unsolved", failure
    seed = config["seed"] * 100_003 + task.index
    look = perceive_task(task, config["perceive"], seed=seed)
    if second_look and not grounded(task, look.task.scene):  # the run looked again, as evaluate() does
        look = look_again(task, look, config["perceive"], seed=seed) or look
    elif second_look and (doubts := names_in_doubt(look, task.instruction)):  # ... at names in doubt too
        again = look_again(task, look, config["perceive"], seed=seed, ids=doubts)
        look = again if again is not None and grounded(task, again.task.scene) else look
    seen, truth = look.task.scene, look.truth
    wanted = goal_objects(task)
    missed = sorted(i for i in wanted if not seen.has(i))
    misnamed = [(i, f"{truth.obj(i).color} {truth.obj(i).name}", f"{seen.obj(i).color} {seen.obj(i).name}")
                for i in sorted(wanted) if seen.has(i) and (seen.obj(i).name, seen.obj(i).color)
                != (truth.obj(i).name, truth.obj(i).color)]
    invented = sorted(set(seen.ids) - set(truth.ids))
    about = (f"missed {missed} " if missed else "") + \
            (f"misnamed {['%d %s -> %s' % m for m in misnamed]} " if misnamed else "") + \
            (f"invented {invented} " if invented else "")
    if kind == "parse":
        cause = "parse: missed" if missed else "parse: misnamed" if misnamed else "parse: other"
        return cause, about + failure
    if rec.get("goal_match") is False:
        return "wrong goal", about + failure
    if "collision" in failure:
        named = [int(i) for i in re.findall(r"\(id (\d+)\)", failure)]
        reach = [f"{i}:{reach_beyond_mm(truth.obj(i), seen.obj(i)):.2f}mm" for i in named
                 if truth.has(i) and seen.has(i)]
        return "collision", f"{failure} | true outline beyond perceived: {reach}"
    if "unsettled" in failure:
        return "unsettled", failure
    if kind == "semantic" or "goals_not_met" in failure:  # the right goal; the true end misses it
        errs = [pose_error(truth.obj(i), seen.obj(i)) for i in sorted(wanted) if seen.has(i) and truth.has(i)]
        return "misfit pose", f"{failure} | start pose error {errs}"
    return "other exec", failure


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", nargs="?")
    ap.add_argument("--outline", type=int, metavar="N", help="measure the outline error on N tasks instead")
    ap.add_argument("--split", default="dev", choices=["dev", "test"])
    ap.add_argument("--true", dest="true_dir", help="a run of the same tasks on true scenes")
    ap.add_argument("--json", action="store_true", help="one JSON line per failed task")
    ap.add_argument("--one-look", action="store_true", help="the run was made before the second look existed")
    args = ap.parse_args(argv)
    if args.outline:
        import numpy as np

        errs = np.array([e for e in outline_errors(args.split, args.outline) if math.isfinite(e)]) * 1000.0
        q = np.percentile(errs, [50, 90, 95, 99, 100])
        print(json.dumps({"split": args.split, "tasks": args.outline, "objects": len(errs),
                          **{k: round(float(v), 2) for k, v in zip(("median_mm", "p90_mm", "p95_mm", "p99_mm", "max_mm"), q)}}))
        return 0
    if not args.run_dir:
        ap.error("give RUN_DIR or --outline N")
    history = json.load(open(os.path.join(args.run_dir, "run.json"), encoding="utf-8"))
    config = (history[-1] if isinstance(history, list) else history)["config"]
    if config.get("perceive", "none") == "none":
        print("error: the run did not perceive (--perceive none)", file=sys.stderr)
        return 2
    recs = [json.loads(line) for line in open(os.path.join(args.run_dir, "results.jsonl"), encoding="utf-8")]
    true_fail = set()
    if args.true_dir:
        for line in open(os.path.join(args.true_dir, "results.jsonl"), encoding="utf-8"):
            r = json.loads(line)
            if r["failure"]:
                true_fail.add(r["task"])
    counts = Counter()
    for rec in recs:
        if not rec["failure"]:
            continue
        suite = get_suite(rec["suite"])
        task = suite.generate(int(rec["task"].rsplit("-", 1)[1]))
        cause, detail = classify(task, rec, config, second_look=not args.one_look)
        counts[cause] += 1
        both = " (fails on true scenes too)" if rec["task"] in true_fail else ""
        if args.json:
            print(json.dumps({"task": rec["task"], "cause": cause, "detail": detail, "true_fails": bool(both)}))
        else:
            print(f"{rec['task']}  [{cause}]{both}  {task.instruction!r}\n    {detail[:400]}")
    done = len(recs)
    print(f"{done} tasks, {done - sum(counts.values())} succeeded; failures by cause: "
          + ", ".join(f"{c} {counts[c]}" for c in CAUSES if counts[c]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
