"""What each endpoint does, as plain functions of JSON documents: the service's only link to the library.

Every job takes decoded JSON (the project's formats, unchanged) and returns JSON-ready values;
bad input raises the typed errors of :mod:`lgmcts.errors`, with the same messages and remedies
as the command line (documents are named ``scene``, ``goal``, ``plan`` where the CLI names the
file). Jobs run in the service's worker processes or threads (see :mod:`lgmcts.service.pool`);
they read and write no file except, for :func:`execute_job` and :func:`prior_png_job`, the run
directory the service itself chose.

>>> doc = {"format": "lgmcts.scene/1", "workspace": {"x": [0.3, 0.7], "y": [-0.4, 0.4]}, "objects": []}
>>> scene_of(doc, max_objects=64).objects
()
"""

from __future__ import annotations

import base64
import binascii
import os
import tempfile
from pathlib import Path

import numpy as np

from lgmcts.errors import ExecutionError, GoalError, LgmctsError, PerceptionError, PlanFileError, SceneError
from lgmcts.goals import Goal, GoalSet, goals_from_dict, goals_to_dict
from lgmcts.patterns import validate_goals
from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace, scene_from_dict, scene_to_dict
from lgmcts.scene.grid import Grid

VIDEO_KINDS = ("mp4", "gif")


# -- documents ---------------------------------------------------------------------------------
def scene_of(doc, *, max_objects: int):
    """The validated scene of a ``lgmcts.scene/1`` document, refusing scenes above ``max_objects``."""
    objects = doc.get("objects") if isinstance(doc, dict) else None
    if isinstance(objects, list) and len(objects) > max_objects:
        raise SceneError(f"scene: {len(objects)} objects; this service accepts at most {max_objects}.",
                         remedy="Send a smaller scene, or start the service with a larger --max-objects.")
    return scene_from_dict(doc, source="scene")


def goals_of(doc, scene):
    """The goal set of a ``lgmcts.goal/1`` document, checked against ``scene``."""
    goals = goals_from_dict(doc, source="goal")
    validate_goals(goals, scene)
    return goals


def plan_of(doc, scene, *, max_actions: int):
    """The plan of a ``lgmcts.plan/1`` document with ids checked against ``scene``."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.planner import plan_from_dict

    plan = plan_from_dict(doc, source="plan", scene=scene)
    if len(plan.actions) > max_actions:
        raise PlanFileError(f"plan: {len(plan.actions)} actions; this service accepts at most {max_actions}.",
                            remedy="Send a shorter plan, or start the service with a larger limit.")
    return plan


# -- language (main process: the warm model lives there) ---------------------------------------
def parse_job(parser, scene_doc, instruction: str, *, max_objects: int) -> dict:
    """``{"goals": lgmcts.goal/1, "backend", "notes", "evidence"}`` for ``instruction``."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.language import parse

    scene = scene_of(scene_doc, max_objects=max_objects)
    result = parse(instruction, scene, parser=parser)
    return {"goals": goals_to_dict(result.goals), **result.evidence_dict(), "explanation": result.explain(scene)}


def parser_for(llm: str | None, offline):
    """The warm offline parser, or an LLM backend configured from the server's environment."""
    if not llm:
        return offline
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.language.llm import LLMConfig, LLMParser

    return LLMParser(LLMConfig.from_env(model=llm))


WARM_PHRASE = "in a horizontal row formation"  # no exact key: matching it loads Sentence-BERT and embeds every key


def warm_parser():
    """An offline parser whose first request is as fast as the rest: the model loaded, the keys embedded."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.language.offline import OfflineParser
    from lgmcts.language.priors_db import prior_database

    try:
        prior_database().match(WARM_PHRASE)
    except LgmctsError:
        pass  # no match is fine: the embeddings are made either way
    return OfflineParser()


# -- planning, validation, execution, priors (worker processes) --------------------------------
def plan_job(scene_doc, goal_doc, config, seed: int, *, max_objects: int) -> tuple[dict, str]:
    """``(the lgmcts.plan/1 document as `lgmcts plan --json` prints it, the result's message)``."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.planner import plan

    scene = scene_of(scene_doc, max_objects=max_objects)
    goals = goals_of(goal_doc, scene)
    result = plan(scene, goals, config, seed=seed)
    return result.to_plan_dict(), result.message


def validate_job(scene_doc, goal_doc, plan_doc, *, max_objects: int, max_actions: int) -> dict:
    """``{"ok", "action", "message"}`` as ``lgmcts validate --json`` prints it."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.planner import validate_plan

    scene = scene_of(scene_doc, max_objects=max_objects)
    goals = goals_of(goal_doc, scene) if goal_doc is not None else None
    report = validate_plan(scene, goals, plan_of(plan_doc, scene, max_actions=max_actions))
    return {"ok": report.ok, "action": report.action_index, "message": report.message}


def execute_job(scene_doc, plan_doc, goal_doc, *, mode: str, seed: int, place_noise_m: float,
                video: str | None, run_dir: str, max_objects: int, max_actions: int) -> dict:
    """The ``lgmcts.execution/1`` document; pictures and video are written into ``run_dir`` only."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.physics import ExecutionConfig, execute_plan

    scene = scene_of(scene_doc, max_objects=max_objects)
    plan = plan_of(plan_doc, scene, max_actions=max_actions)
    goals = goals_of(goal_doc, scene) if goal_doc is not None else None
    if not place_noise_m >= 0:
        raise GoalError(f"place_noise_m must be >= 0, got {place_noise_m}.", remedy="Give metres >= 0 (0: exact).")
    video_path = str(Path(run_dir) / f"execution.{video}") if video else None
    result = execute_plan(scene, plan, goals=goals, mode=mode, video=video_path, images_dir=run_dir, seed=seed,
                          config=ExecutionConfig(place_noise_m=place_noise_m))
    return result.to_dict()


def _prior_inputs(scene_doc, goal_doc, index: int, placed: int | None, seed: int, max_objects: int):
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.viz.prior_plot import sample_members

    scene = scene_of(scene_doc, max_objects=max_objects)
    goals = goals_of(goal_doc, scene)
    n_goals = len(goals.goals)
    if not 0 <= index < n_goals:
        raise GoalError(f"goal: index {index} is out of range; the document has {n_goals} goal(s).",
                        remedy=f"Give an index between 0 and {n_goals - 1}.")
    goal = goals.goals[index]
    n = len(goal.objects)
    k = min(2, n - 1) if placed is None else placed
    if not 0 <= k <= n - 1:
        raise GoalError(f"placed {k} does not fit goal {index} ({goal.describe()}), which has {n} members.",
                        remedy=f"Give placed between 0 and {n - 1}.")
    after, members = sample_members(scene, goals, index, k, rng=np.random.default_rng(seed))
    return after, goals, goal, members, goal.objects[k], k


def prior_job(scene_doc, goal_doc, *, index: int, placed: int | None, seed: int, max_objects: int) -> dict:
    """The prior, f_free and their product for goal ``index``'s next member, as data.

    Returns ``{"object", "placed_count", "placed": [[id, [x, y, yaw]], ...], "scene": the scene with
    the placed members moved, "grid": {"x0", "y0", "cell_m", "nx", "ny"}, "prior", "free", "product":
    rows of cells (ny rows of nx values in [0, 1], each panel divided by its maximum), "yaw",
    "support"}``. Cell ``(i, j)`` is centred at ``(x0 + j * cell_m, y0 + i * cell_m)``.
    """
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.viz.prior_plot import prior_panels

    after, goals, _goal, members, next_id, k = _prior_inputs(scene_doc, goal_doc, index, placed, seed, max_objects)
    grid = Grid(after.workspace)
    panels = prior_panels(after, goals, index, next_id, placed=members, grid=grid)

    def rows(a):
        a = np.asarray(a, dtype=float)
        top = float(a.max()) if a.size and a.max() > 0 else 1.0
        return np.round(a / top, 3).tolist()

    return {"goal": index, "object": next_id, "placed_count": k,
            "placed": [[oid, pose.as_list()] for oid, pose in members], "scene": scene_to_dict(after),
            "grid": {"x0": float(grid.xs[0]), "y0": float(grid.ys[0]), "cell_m": float(grid.xs[1] - grid.xs[0]),
                     "nx": int(grid.shape[1]), "ny": int(grid.shape[0])},
            "prior": rows(panels.prior), "free": rows(panels.free), "product": rows(panels.product),
            "yaw": float(panels.yaw), "support": panels.support}


def prior_png_job(scene_doc, goal_doc, *, index: int, placed: int | None, seed: int, max_objects: int) -> bytes:
    """The same panels as the picture of ``lgmcts show-prior`` (PNG bytes)."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.viz.prior_plot import save_prior_png

    after, goals, _goal, members, next_id, _k = _prior_inputs(scene_doc, goal_doc, index, placed, seed, max_objects)
    fd, path = tempfile.mkstemp(suffix=".png", prefix="lgmcts-prior-")
    os.close(fd)
    try:
        save_prior_png(after, goals, index, next_id, path, placed=members)
        return Path(path).read_bytes()
    finally:
        os.unlink(path)


def warm_worker() -> None:
    """Import and exercise the planner once so that a worker's first request is as fast as the rest."""
    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ.setdefault("MUJOCO_GL", "egl")
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.planner import plan

    blk = Box((0.04, 0.04, 0.04))
    scene = Scene(Workspace(), tuple(SceneObject(i, "block", "red", blk, Pose2D(0.4 + 0.1 * i, 0.2 * i))
                                     for i in range(3)))
    plan(scene, GoalSet((Goal("line", (0, 1, 2)),)), seed=0)


# -- robot export and perception (worker processes) --------------------------------------------
EXPORT_FORMATS = ("json", "urscript")


def export_job(scene_doc, plan_doc, *, robot: str, robot_base: str | None, fmt: str, max_objects: int,
               max_actions: int) -> dict:
    """``lgmcts export`` as a document: the ``lgmcts.robot-plan/1`` JSON, or ``{"format":
    "urscript", "program": text}``; the arm's waypoints of every action of the plan."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.robot import BasePose, get_robot
    from lgmcts.robot.export import robot_plan, urscript

    if fmt not in EXPORT_FORMATS:
        raise ExecutionError(f"export format {fmt!r} is unknown.", remedy='Give "format": "json" or "urscript".')
    scene = scene_of(scene_doc, max_objects=max_objects)
    plan = plan_of(plan_doc, scene, max_actions=max_actions)
    base = BasePose.parse(robot_base) if robot_base is not None else BasePose()
    doc = robot_plan(scene, plan, get_robot(robot), base)
    return doc if fmt == "json" else {"format": "urscript", "program": urscript(doc)}


def _b64(data: str | None, field: str) -> bytes | None:
    if data is None:
        return None
    try:
        return base64.b64decode(data, validate=True)
    except (binascii.Error, ValueError):
        raise PerceptionError(f"{field}: not valid base64.",
                              remedy=f"Send the bytes of the file base64-encoded in '{field}'.") from None


def perceive_job(rgb_b64: str, depth_b64: str, camera_doc, *, depth_format: str, masks_b64: str | None,
                 labels, workspace, seed: int) -> dict:
    """``lgmcts perceive`` as a document: ``{"scene": lgmcts.scene/1, "warnings": [...], "objects":
    [...], "time_s"}`` from the bytes of the colour image, the depth file and optional masks."""
    # deferred: imported in the worker that runs the job (the server process stays light)
    from lgmcts.perception import default_camera
    from lgmcts.perception.camera import camera_from_dict
    from lgmcts.perception.io import decode_depth, decode_masks, decode_rgb, perception_report
    from lgmcts.perception.perceive import perceive

    if depth_format not in ("npy", "png"):
        raise PerceptionError(f"depth_format {depth_format!r} is unknown.",
                              remedy='Give "depth_format": "npy" (metres) or "png" (16-bit, camera units).')
    cam = camera_from_dict(camera_doc, source="camera") if camera_doc is not None else default_camera()
    rgb = decode_rgb(_b64(rgb_b64, "rgb"), "'rgb'")
    depth = decode_depth(_b64(depth_b64, "depth"), cam.depth_unit_m, "'depth'", npy=depth_format == "npy")
    masks = decode_masks(_b64(masks_b64, "masks"), "'masks'") if masks_b64 is not None else None
    if labels is not None and not (isinstance(labels, dict) and all(isinstance(v, str) for v in labels.values())):
        raise PerceptionError("labels must map mask ids to names, e.g. {\"1\": \"bowl\"}.",
                              remedy="Send a JSON object with string keys (mask ids) and string values.")
    ws = None
    if workspace is not None:
        if len(workspace) != 4:
            raise PerceptionError(f"workspace must be [x0, x1, y0, y1], got {workspace!r}.",
                                  remedy="Give four numbers in metres, or leave it out (the table top's extent).")
        ws = Workspace((float(workspace[0]), float(workspace[1])), (float(workspace[2]), float(workspace[3])))
    result = perceive(rgb, depth, cam, masks=masks, labels=labels, workspace=ws, seed=seed)
    return {"scene": scene_to_dict(result.scene), **perception_report(result)}
