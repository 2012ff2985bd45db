"""Planner configuration and result values.

>>> PlannerConfig(samples=3).search_config(max_depth=12).max_depth
12
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from lgmcts.errors import ConfigError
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


SEARCH_DEFAULTS = SearchConfig(  # the planner's search knobs (the core's own defaults differ)
    max_iter=DEFAULT_MAX_ITER, time_budget_s=DEFAULT_TIME_BUDGET_S, ucb_c=0.3, pw_c=1.0, pw_alpha=0.3, dead_after=8,
    refine=False, refine_iter=2_000, refine_time_s=None,
)
SEARCH_KNOBS = ("max_iter", "time_budget_s", "ucb_c", "pw_c", "pw_alpha", "dead_after", "refine", "refine_iter",
                "refine_time_s")  # SearchConfig fields that PlannerConfig(...) also takes as keywords


@dataclass(frozen=True, init=False)
class PlannerConfig:
    """Knobs of :func:`lgmcts.planner.plan`; keyword-only, immutable.

    The search knobs live in one embedded :class:`lgmcts.search.SearchConfig` (``search``,
    default ``SEARCH_DEFAULTS``); each of them (``SEARCH_KNOBS``) is also a constructor keyword
    and a read-only attribute, so ``PlannerConfig(max_iter=500).max_iter`` and
    ``dataclasses.replace(config, max_iter=500)`` work. A keyword given next to ``search``
    overrides that field of it. ``max_depth`` is set per problem (:meth:`search_config`).

    Attributes:
        search: the search core's knobs: ``max_iter`` (iterations before giving up; paper
            10,000), ``time_budget_s`` (wall-clock cap (s) on the search, default
            ``DEFAULT_TIME_BUDGET_S``, or None; a search stopped by it returns its best partial
            plan with the reason; results are reproducible whenever the cap is not reached),
            ``ucb_c`` (UCB exploration constant, rewards in [0, 1], natural log; 0.3),
            ``pw_c``, ``pw_alpha``, ``dead_after`` (progressive widening and dead-end detection;
            the defaults C = 1.0, alpha = 0.3: the k-th child of a node after about k^3.3
            visits, were tuned on the seeded catalogue of ``tests/planner``: every sibling of a
            node has the same reward, the fraction of requirements met, so a wide, exploratory
            tree only delays the first solution), ``refine`` (after the first solution keep
            searching for a shorter plan), ``refine_iter`` and ``refine_time_s`` (extra
            iterations and wall-clock (s, or None) for refining).
        samples: K, children sampled per goal that can be worked on now.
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
        restart_iter: iterations of the first search run; a run that finds no solution is
            followed by a fresh one (new tree, next random stream) with twice the iterations,
            within ``max_iter`` in all (None: one run of ``max_iter``). Default
            ``DEFAULT_RESTART_ITER``.
        max_actions: longest plan considered (None: ``2 * (requirements + objects) + 4``).
        reach: optional arm reachability (None: any pose can be reached, as before), an object
            with ``mask(scene, grid, obj, yaw, on) -> bool (ny, nx)`` (f_reach, multiplied into
            prior x f_free) and ``check(scene, obj, pose, on) -> str | None`` (exact check of
            each chosen pick and place: None when reachable, else why not), e.g.
            :class:`lgmcts.robot.reach.ArmReach`.

    Raises:
        ConfigError: a knob is out of range (the message names it and its range).

    >>> c = PlannerConfig(max_iter=500, samples=3)
    >>> c.max_iter, c.search.max_iter, c.ucb_c, c.samples
    (500, 500, 0.3, 3)
    """

    search: SearchConfig = SEARCH_DEFAULTS
    samples: int = DEFAULT_SAMPLES
    cell_m: float = DEFAULT_CELL_M
    clearance_m: float = PLACEMENT_CLEARANCE_M
    rejection_tries: int = 8
    relocate_prob: float = 0.5
    keep_prob: float = DEFAULT_KEEP_PROB
    restart_iter: int | None = DEFAULT_RESTART_ITER
    max_actions: int | None = None
    reach: object | None = None

    def __init__(self, *, search: SearchConfig | None = None, samples: int = DEFAULT_SAMPLES,
                 cell_m: float = DEFAULT_CELL_M, clearance_m: float = PLACEMENT_CLEARANCE_M,
                 rejection_tries: int = 8, relocate_prob: float = 0.5, keep_prob: float = DEFAULT_KEEP_PROB,
                 restart_iter: int | None = DEFAULT_RESTART_ITER, max_actions: int | None = None,
                 reach: object | None = None, **search_knobs) -> None:
        unknown = sorted(set(search_knobs) - set(SEARCH_KNOBS))
        if unknown:
            raise TypeError(f"PlannerConfig() got unexpected keyword argument(s) {unknown}; "
                            f"search knobs are {list(SEARCH_KNOBS)}")
        base = SEARCH_DEFAULTS if search is None else search
        sc = replace(base, **search_knobs) if search_knobs else base
        for name, value in (("search", sc), ("samples", samples), ("cell_m", cell_m), ("clearance_m", clearance_m),
                            ("rejection_tries", rejection_tries), ("relocate_prob", relocate_prob),
                            ("keep_prob", keep_prob), ("restart_iter", restart_iter), ("max_actions", max_actions),
                            ("reach", reach)):
            object.__setattr__(self, name, value)
        self._check()

    def _check(self) -> None:
        def bad(what: str, got, remedy: str):
            raise ConfigError(f"{what}, got {got!r}.", remedy=remedy)

        if self.samples < 1:
            bad("samples (K) must be >= 1", self.samples, "Pass samples=5 (the paper's K) or another positive count.")
        if not self.cell_m > 0:
            bad("cell_m must be > 0 (m)", self.cell_m, "Pass a grid cell in metres, e.g. cell_m=0.005.")
        if self.clearance_m < 0:
            bad("clearance_m must be >= 0 (m)", self.clearance_m, "Pass a gap in metres, e.g. clearance_m=0.003.")
        if not 0.0 <= self.relocate_prob <= 1.0:
            bad("relocate_prob must be in [0, 1]", self.relocate_prob, "Pass a probability, e.g. relocate_prob=0.5.")
        if not 0.0 <= self.keep_prob <= 1.0:
            bad("keep_prob must be in [0, 1]", self.keep_prob, "Pass a probability, e.g. keep_prob=0.25 (0 disables it).")
        if self.restart_iter is not None and self.restart_iter < 1:
            bad("restart_iter must be >= 1 or None", self.restart_iter,
                "Pass the iterations of the first run (default 200), or None for one run of max_iter.")
        if self.rejection_tries < 0:
            bad("rejection_tries must be >= 0", self.rejection_tries, "Pass a count of prior draws, e.g. 8.")

    max_iter = property(lambda self: self.search.max_iter, doc="Search iterations (``search.max_iter``).")
    time_budget_s = property(lambda self: self.search.time_budget_s, doc="Wall-clock cap (s) (``search.time_budget_s``).")
    ucb_c = property(lambda self: self.search.ucb_c, doc="UCB constant (``search.ucb_c``).")
    pw_c = property(lambda self: self.search.pw_c, doc="Progressive widening C (``search.pw_c``).")
    pw_alpha = property(lambda self: self.search.pw_alpha, doc="Progressive widening alpha (``search.pw_alpha``).")
    dead_after = property(lambda self: self.search.dead_after, doc="Failed samples before a node is dead.")
    refine = property(lambda self: self.search.refine, doc="Refine for shorter plans (``search.refine``).")
    refine_iter = property(lambda self: self.search.refine_iter, doc="Extra iterations when refining.")
    refine_time_s = property(lambda self: self.search.refine_time_s, doc="Extra wall-clock (s) when refining.")

    def search_config(self, *, max_depth: int | None) -> SearchConfig:
        """The :class:`SearchConfig` of the core for a problem whose plans have ``max_depth`` actions at most."""
        return replace(self.search, max_depth=max_depth)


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
