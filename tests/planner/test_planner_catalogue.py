"""Invariants over a catalogue of 200 seeded random scenes (crowded and stacked ones included).

Every solved plan passes the independent validator and the success checks; every partial
plan is still geometrically executable; the planner solves most of the catalogue (the rest
is infeasible or hard, and must say so).
"""

from __future__ import annotations

import collections

import pytest

from lgmcts.errors import GoalError
from lgmcts.patterns import check_goals
from lgmcts.planner import PlannerConfig, plan, validate_plan
from planner_scenes import random_case

SEEDS = range(200)
CONFIG = PlannerConfig(max_iter=600, time_budget_s=None)  # iteration-bound: reproducible under any load


@pytest.fixture(scope="module")
def outcomes():
    out = []
    for seed in SEEDS:
        scene, goals, tag = random_case(seed)
        try:
            res = plan(scene, goals, CONFIG, seed=seed)
        except GoalError as exc:  # the generator can draw goals validation rejects
            out.append((tag, scene, goals, None, exc))
            continue
        out.append((tag, scene, goals, res, None))
    return out


def test_catalogue_covers_the_intended_variety(outcomes):
    tags = " ".join(t for t, *_ in outcomes)
    for word in ("crowded", "stacked", "line", "circle", "rectangle", "tower", "spatial", "+"):
        assert word in tags
    sizes = {len(s.objects) for _, s, *_ in outcomes}
    assert min(sizes) == 4 and max(sizes) == 12


def test_every_solved_plan_validates(outcomes):
    solved = 0
    for tag, scene, goals, res, _ in outcomes:
        if res is None or res.status != "solved":
            continue
        solved += 1
        rep = validate_plan(scene, goals, res.plan)
        assert rep.ok, f"{tag}: {rep.describe()}"
        assert check_goals(goals, res.final_scene).ok, tag
        assert res.plan.status == "solved" and res.remaining_goals == ()
    assert solved >= 140, f"only {solved} of {len(outcomes)} solved"


def test_unsolved_results_explain_themselves_and_stay_executable(outcomes):
    for tag, scene, goals, res, _ in outcomes:
        if res is None or res.status == "solved":
            continue
        assert res.status in ("unsolved", "infeasible"), tag
        assert res.message.startswith(res.status), tag
        assert res.remaining_goals, tag
        assert validate_plan(scene, None, res.plan).ok, tag
        if res.status == "unsolved":
            assert res.iterations == CONFIG.max_iter, tag


def test_statuses_are_mostly_solved(outcomes):
    counts = collections.Counter("goal-error" if r is None else r.status for _, _, _, r, _ in outcomes)
    assert counts["unsolved"] <= 15, counts
    assert counts["goal-error"] <= 20, counts
