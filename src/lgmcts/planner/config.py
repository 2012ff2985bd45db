"""Planner configuration and result values.

>>> PlannerConfig(samples=3).search_config(max_depth=12).max_depth
12
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lgmcts.goals.model import GoalSet
from lgmcts.planner.plan import Plan, plan_to_dict
from lgmcts.scene.grid import DEFAULT_CELL_M
from lgmcts.scene.model import Scene
from lgmcts.search.base import SearchConfig

PLACEMENT_CLEARANCE_M = 0.003  # m: gap kept between a placed footprint and every other one (physics margin)
DEFAULT_SAMPLES = 5  # K: children sampled per goal that can be worked on (paper: K = 5)
DEFAULT_MAX_ITER = 10_000  # the paper's budget
DEFAULT_KEEP_PROB = 0.25  # clutter-v1 dev (every 10th): 0 -> 29/30, length/witness 1.00; 0.25 -> 29/30, 0.97; 0.5 -> 28/30, 0.93
DEFAULT_RESTART_ITER = 200  # iterations of the first run before a restart (dev split of clutter-v1: 57 -> 58 of 60)
DEFAULT_TIME_BUDGET_S = 8.0  # s: wall-clock cap of one search, so that no plan call takes more than ~10 s


@dataclass(frozen=True, kw_only=True)
class PlannerConfig:
    """Knobs of :func:`lgmcts.planner.plan`; keyword-only, immutable.

    Attributes:
        max_iter: search iterations before giving up (paper: 10,000).
        samples: K, children sampled per goal that can be worked on now.
        ucb_c: UCB exploration constant (rewards in [0, 1], natural log).
        cell_m: grid cell (m) of the priors and f_free.
        clearance_m: gap (m) kept between a newly placed footprint and every other one.
        rejection_tries: goal poses drawn from the prior and checked exactly before the
            planner computes f_free (cheap when the prior is narrow).
        relocate_prob: when every prior draw collides, probability of relocating one of the
            colliding objects at once (Algorithm 1) rather than first looking for a free
            spot in prior x f_free.
        keep_prob: probability that a sample first tries to count the chosen member as placed
            where it already stands (no action), when that pose is one its goals' prior allows
            and it is clear; 0 disables it (every member is then picked and placed). Default
            ``DEFAULT_KEEP_PROB``.
        pw_c, pw_alpha, dead_after: progressive widening and dead-end detection, see
            :class:`lgmcts.search.SearchConfig`. The defaults (C = 0.3, alpha = 0.3: the k-th
            child of a node after about k^3.3 visits) were tuned on the seeded catalogue of
            ``tests/planner``: every sibling of a node has the same reward (the fraction of
            requirements met), so a wide, exploratory tree only delays the first solution.
        restart_iter: iterations of the first search run; a run that finds no solution is
            followed by a fresh one (new tree, next random stream) with twice the iterations,
            within ``max_iter`` in all (None: one run of ``max_iter``). Default
            ``DEFAULT_RESTART_ITER``.
        max_actions: longest plan considered (None: ``2 * (requirements + objects) + 4``).
        time_budget_s: wall-clock cap (s) on the search (default ``DEFAULT_TIME_BUDGET_S``), or
            None. A search stopped by it returns its best partial plan with the reason; results
            are reproducible (same seed, same plan) whenever the cap is not reached.
        refine: after the first solution, keep searching for a shorter plan.
        refine_iter: extra iterations for refining.
        refine_time_s: extra wall-clock (s) for refining, or None.
        reach: optional arm reachability (None: any pose can be reached, as before), an object
            with ``mask(scene, grid, obj, yaw, on) -> bool (ny, nx)`` (f_reach, multiplied into
            prior x f_free) and ``check(scene, obj, pose, on) -> str | None`` (exact check of
            each chosen pick and place: None when reachable, else why not), e.g.
            :class:`lgmcts.robot.reach.ArmReach`.
    """

    max_iter: int = DEFAULT_MAX_ITER
    samples: int = DEFAULT_SAMPLES
    ucb_c: float = 0.3
    cell_m: float = DEFAULT_CELL_M
    clearance_m: float = PLACEMENT_CLEARANCE_M
    rejection_tries: int = 8
    relocate_prob: float = 0.5
    keep_prob: float = DEFAULT_KEEP_PROB
    pw_c: float = 1.0
    pw_alpha: float = 0.3
    dead_after: int = 8
    restart_iter: int | None = DEFAULT_RESTART_ITER
    max_actions: int | None = None
    time_budget_s: float | None = DEFAULT_TIME_BUDGET_S
    refine: bool = False
    refine_iter: int = 2_000
    refine_time_s: float | None = None
    reach: object | None = None

    def __post_init__(self) -> None:
        if self.samples < 1:
            raise ValueError("samples (K) must be >= 1")
        if not self.cell_m > 0:
            raise ValueError("cell_m must be > 0 (m)")
        if self.clearance_m < 0:
            raise ValueError("clearance_m must be >= 0 (m)")
        if not 0.0 <= self.relocate_prob <= 1.0:
            raise ValueError("relocate_prob must be in [0, 1]")
        if not 0.0 <= self.keep_prob <= 1.0:
            raise ValueError("keep_prob must be in [0, 1]")
        if self.restart_iter is not None and self.restart_iter < 1:
            raise ValueError("restart_iter must be >= 1 or None")
        if self.rejection_tries < 0:
            raise ValueError("rejection_tries must be >= 0")

    def search_config(self, *, max_depth: int | None) -> SearchConfig:
        """The :class:`SearchConfig` of the core for a problem whose plans have ``max_depth`` actions at most."""
        return SearchConfig(
            max_iter=self.max_iter, time_budget_s=self.time_budget_s, ucb_c=self.ucb_c, pw_c=self.pw_c,
            pw_alpha=self.pw_alpha, dead_after=self.dead_after, max_depth=max_depth, refine=self.refine,
            refine_iter=self.refine_iter, refine_time_s=self.refine_time_s,
        )


@dataclass(frozen=True)
class PlanResult:
    """Outcome of :func:`lgmcts.planner.plan`.

    Attributes:
        status: ``solved``; ``unsolved`` (budget ran out); ``infeasible`` (shown impossible
            before the search, or every branch of the search ended in a dead end).
        plan: the solution when solved; otherwise the best partial plan found (the path to
            the node meeting the most requirements), with the same status.
        final_scene: the scene after ``plan``'s actions.
        iterations, nodes: search iterations and tree size; time_s: wall time (s).
        remaining_goals: indices (into the goal set) of goals not met by ``final_scene``.
        goals: the goal set planned for.
        message: one human sentence explaining the status.
    """

    status: str
    plan: Plan
    final_scene: Scene
    iterations: int
    nodes: int
    time_s: float
    remaining_goals: tuple[int, ...] = ()
    goals: GoalSet = field(default_factory=GoalSet)
    message: str = ""

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    @property
    def actions(self):
        return self.plan.actions

    def to_plan_dict(self) -> dict:
        """The ``lgmcts.plan/1`` document of this result (stats include iterations and time)."""
        return plan_to_dict(self.plan)

    def summary(self) -> str:
        """A short human summary: status, actions by purpose, iterations and time."""
        acts = self.plan.actions
        counts = {p: sum(a.purpose == p for a in acts) for p in ("goal", "relocate", "unstack")}
        parts = [f"{n} {p}" for p, n in counts.items() if n]
        kind = "plan" if self.solved else "best partial plan"
        line = (f"{self.status}: {kind} of {len(acts)} action(s)" + (f" ({', '.join(parts)})" if parts else "")
                + f" after {self.iterations} iteration(s), {self.nodes} node(s), {self.time_s * 1e3:.1f} ms")
        if self.remaining_goals:
            line += "; goals not met: " + ", ".join(
                f"#{k + 1} {self.goals.goals[k].describe()}" if k < len(self.goals) else f"#{k + 1}"
                for k in self.remaining_goals)
        if self.message:
            line += f"\n{self.message}"
        return line
