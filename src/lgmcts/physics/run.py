"""``execute_plan``: run a plan in MuJoCo and judge every step and the end result.

>>> from lgmcts.scene import Box, Pose2D, Scene, SceneObject, Workspace
>>> from lgmcts.planner.plan import Action, Plan
>>> s = Scene(Workspace(), (SceneObject(0, "block", "red", Box((0.04, 0.04, 0.04)), Pose2D(0.4, 0.0)),))
>>> p = Plan("solved", (Action(0, Pose2D(0.4, 0.0), Pose2D(0.6, 0.2, 0.5), None, "goal"),))
>>> execute_plan(s, p, mode="fast").success
True
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lgmcts.errors import ExecutionError, PlanFileError
from lgmcts.patterns import check_goals
from lgmcts.physics.base import MODES, MoveOutcome
from lgmcts.physics.checks import check_action
from lgmcts.physics.fast import FastExecutor
from lgmcts.physics.gripper import GripperExecutor
from lgmcts.physics.model import build_model
from lgmcts.physics.result import ActionReport, ExecutionResult
from lgmcts.physics.settle import settle, settle_start
from lgmcts.physics.sim import Simulation
from lgmcts.physics.state import all_states, deepest_penetration, infer_supports, read_scene
from lgmcts.scene.model import Scene


@dataclass(frozen=True)
class ExecutionConfig:
    """Options of an execution.

    Attributes:
        place_noise_m: standard deviation (m) of Gaussian noise on the gripper's target x and y
            (0: exact placement). Drawn from ``numpy.random.default_rng(seed)``.
        robot: arm mode: name of the arm (:func:`lgmcts.robot.get_robot`).
        robot_base: arm mode: its base pose in the world frame (None: the default,
            :data:`lgmcts.robot.DEFAULT_BASE`).
    """

    place_noise_m: float = 0.0
    robot: str = "ur5e"
    robot_base: object | None = None

    def __post_init__(self) -> None:
        if not (self.place_noise_m >= 0.0):
            raise ExecutionError(f"place_noise_m is {self.place_noise_m!r}.",
                                 remedy="Give a standard deviation >= 0 in metres (0 for exact placement).")


def _check_inputs(scene: Scene, plan, mode: str):
    """The plan to run (a ``PlanResult`` gives its ``.plan``), after checking ids and mode."""
    if not hasattr(plan, "actions") and hasattr(plan, "plan"):
        plan = plan.plan
    if not hasattr(plan, "actions"):
        raise PlanFileError(f"expected a Plan, got {type(plan).__name__}.",
                            remedy="Pass lgmcts.planner.plan.Plan (e.g. PlanResult.plan or load_plan(path)).")
    if mode not in MODES:
        raise ExecutionError(f"unknown execution mode {mode!r}.", remedy=f"Use one of {list(MODES)}.")
    for k, a in enumerate(plan.actions, start=1):
        if not scene.has(a.object):
            raise PlanFileError(f"action {k} moves object {a.object}, which is not in the scene.",
                                remedy=f"Use one of the scene's ids {list(scene.ids)}.")
        if a.on is not None and not scene.has(a.on):
            raise PlanFileError(f"action {k} puts object {a.object} on object {a.on}, which is not in the scene.",
                                remedy=f"Use one of the scene's ids {list(scene.ids)} or null for the table.")
        if a.on == a.object:
            raise PlanFileError(f"action {k} puts object {a.object} on itself.", remedy="Name another support.")
    return plan


def _executor(mode: str, seed: int, config: ExecutionConfig):
    if mode == "fast":
        return FastExecutor()
    if mode == "arm":
        # deferred: arm mode only (the arm executor imports the robot package)
        from lgmcts.physics.arm import ArmExecutor
        from lgmcts.robot import DEFAULT_BASE, get_robot

        return ArmExecutor(np.random.default_rng(seed), get_robot(config.robot), config.robot_base or DEFAULT_BASE,
                           place_noise_m=config.place_noise_m)
    return GripperExecutor(np.random.default_rng(seed), place_noise_m=config.place_noise_m)


def execute_plan(scene: Scene, plan, *, goals=None, mode: str = "gripper", video=None, images_dir=None,
                 seed: int = 0, config: ExecutionConfig | None = None) -> ExecutionResult:
    """Execute ``plan`` on ``scene`` in MuJoCo and check the outcome.

    Args:
        scene: the start (validated ``lgmcts.scene/1`` scene; world frame, metres).
        plan: a :class:`lgmcts.planner.plan.Plan` (or a ``PlanResult``, whose ``.plan`` is
            used); actions run in order. Objects are picked where they actually are in the
            simulation; the actions' ``from_pose`` is not used.
        goals: optional :class:`lgmcts.goals.GoalSet`; the settled end goes through
            :func:`lgmcts.patterns.check_goals`.
        mode: ``"gripper"`` (suction gripper, physical pick and place), ``"fast"``
            (kinematic placement and settling, for large benchmark runs) or ``"arm"`` (the
            arm of ``config.robot`` at ``config.robot_base`` with its suction tool, see
            :mod:`lgmcts.physics.arm`).
        video: path of an ``.mp4`` or ``.gif`` to write (None: no video).
        images_dir: directory for ``start.png`` and ``end.png`` (None: no pictures).
        seed: seeds the optional placement noise; execution is otherwise deterministic.
        config: :class:`ExecutionConfig` (None: defaults).

    Returns:
        An :class:`ExecutionResult`; execution stops at the first failing action.

    Raises:
        ExecutionError: the scene cannot stand as described, or the mode is unknown.
        PlanFileError: an action names an object that is not in the scene.
    """
    config = config or ExecutionConfig()
    plan = _check_inputs(scene, plan, mode)
    wall0 = time.perf_counter()
    if mode == "arm":
        # deferred: arm mode only (the arm executor imports the robot package)
        from lgmcts.physics.arm import ArmSimulation
        from lgmcts.robot import DEFAULT_BASE, get_robot

        robot, base = get_robot(config.robot), config.robot_base or DEFAULT_BASE
        sm = build_model(scene, robot=robot, base=base)
        sim = ArmSimulation(sm, robot, base)
    else:
        sm = build_model(scene)
        sim = Simulation(sm)
    recorder = None
    if video is not None:
        from lgmcts.physics.render import VideoRecorder  # deferred: rendering and imageio only for --video

        recorder = VideoRecorder(sim)
        sim.recorder = recorder
    start = settle_start(sim, scene)
    pictures: list[str] = []
    notes: list[str] = []
    camera = None
    if images_dir is not None:
        from lgmcts.physics.render import Camera, save_image  # deferred: rendering and imageio only for pictures

        camera = Camera(sim)
        img = camera.image(sim)
        if img is not None:
            pictures.append(save_image(img, Path(images_dir) / "start.png"))

    executor = _executor(mode, seed, config)
    reports: list[ActionReport] = []
    failed_action, code, reason = None, None, ""
    for k, action in enumerate(plan.actions, start=1):
        t_sim, t_wall = sim.time_s, time.perf_counter()
        before = all_states(sim)
        children = infer_supports(sim, before).children(action.object)
        if children:
            names = ", ".join(scene.obj(c).describe() for c in children)
            outcome = MoveOutcome("covered_pick", f"cannot pick {scene.obj(action.object).describe()}: "
                                                  f"{names} rest{'s' if len(children) == 1 else ''} on it.")
        else:
            outcome = executor.move(sim, action, before)
        settled = settle(sim)
        after = all_states(sim)
        supports = infer_supports(sim, after)
        check = check_action(scene, action, before, after, supports, deepest_penetration(sim))
        a_code, a_reason = (outcome.code, outcome.reason) if outcome.code else (check.code, check.reason)
        if a_code is None and not settled.converged:
            a_code, a_reason = "unsettled", (f"the world was still moving {settled.max_speed:.3f} m/s after "
                                             f"{settled.steps * sim.dt:.2f} s of settling.")
        m = check.metrics
        reports.append(ActionReport(k, action.object, action.purpose, a_code is None, a_code, a_reason,
                                    m["position_error_m"], m["yaw_error_rad"], m["max_tilt_rad"],
                                    m["max_disturbance_m"], m["max_penetration_m"], m["landed_on"], m["supported"],
                                    settled.converged, sim.time_s - t_sim, time.perf_counter() - t_wall))
        if a_code is not None:
            failed_action, code, reason = k, a_code, f"action {k}: {a_reason}"
            break

    final_scene = read_scene(sim)
    goal_problems: tuple[str, ...] = ()
    goals_checked = False
    if goals is not None and failed_action is None:
        report = check_goals(goals, final_scene, start=scene)  # keep goals: kept objects did not move
        goals_checked = True
        if not report.ok:
            goal_problems = tuple(report.failure_lines(goals))
            code, reason = "goals_not_met", "the settled end fails the goal check: " + "; ".join(goal_problems)

    if camera is not None:
        sim.park_gripper()  # out of the way of the end picture
        sim.forward()
        img = camera.image(sim)
        if img is not None:
            pictures.append(save_image(img, Path(images_dir) / "end.png"))
        if camera.note:
            notes.append(f"no picture was made: {camera.note}")
        camera.close()
    video_path = None
    if recorder is not None:
        video_path = recorder.write(video)
        if video_path is None:
            notes.append(f"no video was made: {recorder.note or 'no frames were recorded'}")
    return ExecutionResult(success=code is None, failed_action=failed_action, code=code, reason=reason,
                           actions=tuple(reports), final_scene=final_scene, goal_problems=goal_problems,
                           goals_checked=goals_checked, sim_time_s=sim.time_s,
                           wall_time_s=time.perf_counter() - wall0, mode=mode, seed=seed,
                           pictures=tuple(pictures), video=video_path,
                           render_note="; ".join(notes),
                           stats={"start_settle_s": start.steps * sim.dt, "timestep_s": sim.dt,
                                  "steps": int(round(sim.time_s / sim.dt)), "bodies": int(sm.model.nbody),
                                  "geoms": int(sm.model.ngeom)})
