"""Results of an execution: one :class:`ActionReport` per executed action and the
:class:`ExecutionResult` of the whole plan. Both are frozen values with a JSON form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from lgmcts.scene.io import scene_to_dict
from lgmcts.scene.model import Scene

RESULT_FORMAT = "lgmcts.execution/1"


def _num(v):
    """JSON-safe float (NaN and infinities become None)."""
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


@dataclass(frozen=True)
class ActionReport:
    """How one action went.

    Attributes:
        index: 1-based position in the plan.
        object: id of the moved object; ``purpose`` as in the plan.
        ok: every check passed.
        code: None when ok, else a failure code of :data:`lgmcts.physics.checks.FAILURE_CODES`.
        reason: empty when ok; what failed otherwise.
        position_error_m, yaw_error_rad: landed pose vs the planned target (yaw modulo symmetry).
        max_tilt_rad: largest tilt of any object after the action.
        max_disturbance_m: largest shift of an object the action did not move.
        max_penetration_m: deepest overlap of two bodies after the action.
        landed_on: id the moved object rests on (None: the table, or unsupported; see ``supported``).
        settled: the world came to rest within the settle cap.
        sim_time_s, wall_time_s: simulated and wall-clock time of this action (s).
    """

    index: int
    object: int
    purpose: str
    ok: bool
    code: str | None
    reason: str
    position_error_m: float
    yaw_error_rad: float
    max_tilt_rad: float
    max_disturbance_m: float
    max_penetration_m: float
    landed_on: int | None
    supported: bool
    settled: bool
    sim_time_s: float
    wall_time_s: float

    def to_dict(self) -> dict:
        return {"index": self.index, "object": self.object, "purpose": self.purpose, "ok": self.ok,
                "code": self.code, "reason": self.reason,
                "position_error_m": _num(self.position_error_m), "yaw_error_rad": _num(self.yaw_error_rad),
                "max_tilt_rad": _num(self.max_tilt_rad), "max_disturbance_m": _num(self.max_disturbance_m),
                "max_penetration_m": _num(self.max_penetration_m), "landed_on": self.landed_on,
                "supported": self.supported, "settled": self.settled,
                "sim_time_s": _num(self.sim_time_s), "wall_time_s": _num(self.wall_time_s)}


@dataclass(frozen=True)
class ExecutionResult:
    """Outcome of :func:`lgmcts.physics.execute_plan`.

    Attributes:
        success: every action passed its checks and (when goals were given) the settled final
            arrangement passes :func:`lgmcts.patterns.check_goals`.
        failed_action: 1-based index of the first failing action, or None (also None when
            only the final goal check failed).
        code: failure code (see :data:`lgmcts.physics.checks.FAILURE_CODES`), None on success.
        reason: why it failed (empty on success).
        actions: reports of the executed actions (execution stops at the first failure).
        final_scene: the settled simulated arrangement read back as a :class:`Scene`
            (``lgmcts.scene.save_scene`` writes it as ``lgmcts.scene/1``).
        goal_problems: what the final goal check found wrong (empty if ok or not run).
        goals_checked: whether the final goal check ran.
        sim_time_s: simulated time including the initial settle (s).
        wall_time_s: wall-clock time of the whole execution (s).
        mode: "gripper", "fast" or "arm".
        seed: the seed given (drives the optional placement noise only).
        pictures: paths of pictures written (start, end).
        video: path of the video written, or None.
        render_note: empty when every requested picture was made; otherwise why not.
    """

    success: bool
    failed_action: int | None
    code: str | None
    reason: str
    actions: tuple[ActionReport, ...]
    final_scene: Scene
    goal_problems: tuple[str, ...] = ()
    goals_checked: bool = False
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    mode: str = "gripper"
    seed: int = 0
    pictures: tuple[str, ...] = ()
    video: str | None = None
    render_note: str = ""
    stats: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-serialisable form; ``success`` is a boolean, ``final_scene`` a ``lgmcts.scene/1`` document."""
        return {"format": RESULT_FORMAT, "success": bool(self.success), "failed_action": self.failed_action,
                "code": self.code, "reason": self.reason, "mode": self.mode, "seed": self.seed,
                "actions": [a.to_dict() for a in self.actions],
                "goals_checked": self.goals_checked, "goal_problems": list(self.goal_problems),
                "sim_time_s": _num(self.sim_time_s), "wall_time_s": _num(self.wall_time_s),
                "pictures": list(self.pictures), "video": self.video, "render_note": self.render_note,
                "final_scene": scene_to_dict(self.final_scene), "stats": dict(self.stats)}

    def summary(self) -> str:
        """One line for humans: verdict, actions, times."""
        verdict = "executed successfully" if self.success else (
            f"FAILED at action {self.failed_action} ({self.code}): {self.reason}" if self.failed_action
            else f"FAILED ({self.code}): {self.reason}")
        return (f"{self.mode} mode: {verdict} [{len(self.actions)} action(s), {self.sim_time_s:.2f} s simulated, "
                f"{self.wall_time_s:.2f} s wall]")
