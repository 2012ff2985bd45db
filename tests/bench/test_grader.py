"""The grader graded: plans whose verdict we know, end to end through ``evaluate``.

Every SR_ep and failure class in the reports comes from ``evaluate`` -> ``judge`` ->
``truth_holds`` (and ``goals_match`` for parsed suites). These tests hand the evaluator plans
that are right, plans that parse wrong, plans that fail execution, plans that leave one goal
unmet, crashing methods and well-formed but wrong LFSP answers, and check that each is graded
as what it is. ``benchmarks/mutate_grader.py`` breaks each grading function in a scratch copy
of the package and checks that this module then fails.
"""

from __future__ import annotations

import dataclasses
import json

import pytest

from lgmcts.bench import get_suite
from lgmcts.bench.lfsp import plan_from_answer, reference_answer
from lgmcts.bench.methods import MethodOutcome, RunConfig, evaluate, register_method
from lgmcts.bench.report import failure_table
from lgmcts.bench.judge import truth_holds
from lgmcts.bench.results import failure_class
from lgmcts.goals import GoalSet
from lgmcts.planner import Plan
from lgmcts.scene import Pose2D

FAST = RunConfig(execute="fast", max_iter=1500)
GEOMETRIC = RunConfig(execute="none", max_iter=1500)
SPATIAL_TASK = 36  # "Set the orange hexagon to the right of the cyan pentagon. Also put all pentagons into a circle."
SIMPLE_TASK = 19   # two spatial goals, 5 objects, no stack


def _task(index: int):
    return get_suite("elgr-v1").generate(index)


def _reference_plan(task) -> Plan:
    return plan_from_answer(reference_answer(task), task.scene)


def _given(name: str, outcome_fn) -> str:
    """Register a method that returns ``outcome_fn(task)``; returns its name."""
    register_method(name, lambda task, config: outcome_fn(task))
    return name


def _grade(task, outcome_fn, config=FAST, name=None) -> dict:
    name = name or f"grader-{outcome_fn.__name__}"
    return evaluate(task, _given(name, outcome_fn), config).record


# --- truth_holds on arrangements whose truth we know --------------------------------------------

@pytest.mark.parametrize("index", [3, 9, SIMPLE_TASK, SPATIAL_TASK])
def test_truth_holds_on_the_target_and_not_on_the_start(index):
    task = _task(index)
    ok, problems = truth_holds(task, task.target)
    assert ok and problems == []
    ok, problems = truth_holds(task, task.scene)
    assert not ok and any(p.startswith("goal ") for p in problems)


def test_truth_holds_names_the_one_goal_that_is_broken():
    task = _task(SPATIAL_TASK)
    mover = task.goals.goals[0].objects[0]  # the hexagon of the spatial goal
    anchor = task.goals.goals[0].anchor
    a = task.target.pose(anchor)
    m = task.target.pose(mover)
    mirrored = Pose2D(m.x, 2 * a.y - m.y, m.yaw)  # the same distance, on the anchor's other side
    broken = task.target.with_pose(mover, mirrored)
    ok, problems = truth_holds(task, broken)
    if any("overlap" in p for p in problems):
        pytest.skip("the mirrored pose overlaps another object in this target")
    assert not ok
    assert len(problems) == 1 and problems[0].startswith("goal 1 (")


def test_truth_holds_refuses_an_overlap_even_when_every_goal_holds():
    task = _task(SIMPLE_TASK)
    free = next(o.id for o in task.target.objects if o.id not in task.goals.moved_objects
                and o.id not in {g.anchor for g in task.goals.goals})
    onto = task.goals.goals[0].anchor
    overlapped = task.target.with_pose(free, task.target.pose(onto))
    ok, problems = truth_holds(task, overlapped)
    assert not ok and problems


# --- evaluate: each kind of plan graded as what it is ------------------------------------------

def test_the_reference_plan_is_a_success_in_both_execution_modes():
    task = _task(SIMPLE_TASK)

    def reference(t):
        return MethodOutcome(t.goals, _reference_plan(t), True)

    for config in (FAST, GEOMETRIC):
        rec = _grade(task, reference, config)
        assert rec["plan_ok"] is True and rec["failure"] is None
        assert rec["exec_ok"] is (True if config.execute != "none" else None)
        assert rec["n_actions"] == len(reference_answer(task)["actions"])


def test_a_plan_that_leaves_one_goal_unmet_fails_with_the_goal_named():
    task = _task(SIMPLE_TASK)
    last_goal_object = task.goals.goals[-1].objects[0]

    def short(t):  # the reference plan without the move of the last goal's object
        plan = _reference_plan(t)
        kept = tuple(a for a in plan.actions if a.object != last_goal_object)
        return MethodOutcome(GoalSet(), Plan("solved", kept, {}), True)

    for config in (FAST, GEOMETRIC):
        rec = _grade(task, short, config)
        assert rec["plan_ok"] is True
        assert rec["exec_ok"] is (False if config.execute != "none" else None)
        assert failure_class(rec["failure"]) == "semantic"
        assert f"goal {len(task.goals)} (" in rec["failure"]


def test_the_executors_own_goal_check_fails_the_same_short_plan():
    task = _task(SIMPLE_TASK)
    last_goal_object = task.goals.goals[-1].objects[0]

    def short_with_goals(t):  # the executor is told the goals and checks them itself
        plan = _reference_plan(t)
        kept = tuple(a for a in plan.actions if a.object != last_goal_object)
        return MethodOutcome(t.goals, Plan("solved", kept, {}), True)

    rec = _grade(task, short_with_goals)
    assert rec["plan_ok"] is True and rec["exec_ok"] is False
    assert failure_class(rec["failure"]) == "exec goals_not_met"


def test_a_plan_that_collides_fails_execution_with_its_action_number():
    task = _task(SIMPLE_TASK)

    def colliding(t):  # the last action puts its object where the first one put another
        plan = _reference_plan(t)
        first, last = plan.actions[0], plan.actions[-1]
        assert first.object != last.object
        bad = dataclasses.replace(last, to_pose=first.to_pose)
        return MethodOutcome(t.goals, Plan("solved", plan.actions[:-1] + (bad,), {}), True)

    rec = _grade(task, colliding)
    assert rec["plan_ok"] is True and rec["exec_ok"] is False
    assert failure_class(rec["failure"]).startswith("exec ")
    assert failure_class(rec["failure"]) != "exec goals_not_met"
    assert f"action {len(reference_answer(task)['actions'])}" in rec["failure"]
    geo = _grade(task, colliding, GEOMETRIC, name="grader-colliding-geo")
    assert failure_class(geo["failure"]) == "invalid plan"
    assert geo["failure"].startswith(f"invalid plan: action {len(reference_answer(task)['actions'])}:")


def test_a_plan_for_a_misread_instruction_is_a_wrong_goal():
    task = _task(SPATIAL_TASK)
    assert "to the right of" in task.instruction
    misread = dataclasses.replace(task, instruction=task.instruction.replace("to the right of", "to the left of"))
    rec = evaluate(misread, "lgmcts", FAST).record
    assert rec["parse_ok"] is True and rec["goal_match"] is False
    assert rec["plan_ok"] is True and rec["exec_ok"] is False
    assert failure_class(rec["failure"]) == "wrong goal"
    right = evaluate(task, "lgmcts", FAST).record
    assert right["goal_match"] is True and right["exec_ok"] is True and right["failure"] is None
    assert right["embedding_goals"] == 0  # elgr-v1's words are exact keys


def test_the_record_counts_goals_decided_by_sentence_bert():
    task = _task(SPATIAL_TASK)
    assert "into a circle" in task.instruction
    reworded = dataclasses.replace(task, instruction=task.instruction.replace("into a circle",
                                                                              "into a circular loop"))
    rec = evaluate(reworded, "lgmcts", FAST).record
    assert rec["goal_match"] is True and rec["embedding_goals"] == 1 and rec["failure"] is None


def test_a_method_that_crashes_and_a_plan_that_crashes_the_judge_are_crashes():
    task = _task(SIMPLE_TASK)

    def raising(t):
        raise RuntimeError("deliberate")

    rec = _grade(task, raising)
    assert rec["plan_ok"] is False and rec["exec_ok"] is False
    assert failure_class(rec["failure"]) == "crash"

    def not_a_plan(t):  # a method bug: plan_ok with something that is not a Plan
        return MethodOutcome(t.goals, object(), True)

    rec = _grade(task, not_a_plan)
    assert rec["plan_ok"] is False and rec["exec_ok"] is False
    assert failure_class(rec["failure"]) == "crash" and "not a Plan" in rec["failure"]

    def unknown_object(t):  # a well-formed plan that moves an object the scene does not have
        plan = _reference_plan(t)
        ghost = dataclasses.replace(plan.actions[0], object=99)
        return MethodOutcome(t.goals, Plan("solved", (ghost,) + plan.actions[1:], {}), True)

    for config in (FAST, GEOMETRIC):
        rec = _grade(task, unknown_object, config)
        assert rec["plan_ok"] is True and rec["exec_ok"] is (False if config.execute != "none" else None)
        assert failure_class(rec["failure"]) == ("exec error" if config.execute != "none" else "invalid plan")
        assert "99" in rec["failure"]


def test_an_unsolved_search_is_not_executed():
    task = _task(SIMPLE_TASK)

    def unsolved(t):
        return MethodOutcome(t.goals, None, False, failure="unsolved: budget")

    rec = _grade(task, unsolved)
    assert rec["plan_ok"] is False and rec["exec_ok"] is False and rec["exec_time_s"] is None
    assert failure_class(rec["failure"]) == "unsolved"


# --- the baselines: a fair verdict in each direction -------------------------------------------

def test_sequential_succeeds_on_an_easy_start_and_fails_on_a_stacked_one():
    easy = evaluate(_task(SIMPLE_TASK), "sequential", FAST).record
    assert easy["plan_ok"] is True and easy["exec_ok"] is True and easy["failure"] is None
    stacked_task = _task(9)  # a goal member lies under another object: sequential cannot unstack
    assert any(o.on is not None for o in stacked_task.scene.objects)
    stacked = evaluate(stacked_task, "sequential", FAST).record
    assert stacked["plan_ok"] is False and stacked["exec_ok"] is False and stacked["failure"]


def test_pmcts_succeeds_on_its_ground_truth_poses():
    rec = evaluate(_task(SIMPLE_TASK), "pmcts", FAST).record
    assert rec["plan_ok"] is True and rec["exec_ok"] is True and rec["failure"] is None


def test_lfsp_answers_that_are_well_formed_but_wrong(chat_server, monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", "test-key")
    url = f"http://127.0.0.1:{chat_server.server_address[1]}/v1"
    config = RunConfig(execute="fast", llm="test-model", base_url=url)
    task = _task(SIMPLE_TASK)
    answer = reference_answer(task)

    chat_server.answer = json.dumps({"actions": answer["actions"][:-1]})  # forgets the last move
    rec = evaluate(task, "lfsp", config).record
    assert rec["plan_ok"] is True and rec["exec_ok"] is False
    assert failure_class(rec["failure"]) in ("semantic", "exec goals_not_met")

    ws = task.scene.workspace
    outside = [dict(a, to=[ws.x[1] + 0.2, a["to"][1], a["to"][2]]) for a in answer["actions"]]
    chat_server.answer = json.dumps({"actions": outside})  # every pose off the table
    rec = evaluate(task, "lfsp", config).record
    assert rec["plan_ok"] is True and rec["exec_ok"] is False
    assert failure_class(rec["failure"]).startswith("exec ")

    chat_server.answer = json.dumps(answer)
    rec = evaluate(task, "lfsp", config).record
    assert rec["plan_ok"] is True and rec["exec_ok"] is True and rec["failure"] is None


# --- the report counts the classes it is given --------------------------------------------------

def test_failure_table_counts_each_class():
    records = [{"suite": "elgr-v1", "method": "m", "task": f"t{k}", "plan_ok": f is None, "failure": f}
               for k, f in enumerate(
               (None, None, "semantic: goal 1", "exec collision: action 2", "exec collision: action 4",
                "wrong goal: goal 2", "crash: RuntimeError: x"))]
    header, rows = failure_table(records)
    counts = {row[header.index("class")]: row[header.index("count")] for row in rows}
    assert counts == {"semantic": 1, "exec collision": 2, "wrong goal": 1, "crash": 1}


def test_sequential_restarts_within_the_search_budget():
    from lgmcts.bench.sequential import sequential_plan

    task = _task(805)  # the first attempt finds no free pose for a member; later attempts do
    once = sequential_plan(task.scene, task.goals, seed=0)
    assert not once.ok and once.attempts == 1 and once.failure.startswith("no pose")
    again = sequential_plan(task.scene, task.goals, seed=0, budget_draws=10_000)
    assert again.ok and again.attempts > 1 and again.draws <= 10_000
    assert truth_holds(task, again.final_scene)[0]
    small = sequential_plan(task.scene, task.goals, seed=0, budget_draws=once.draws + 1)
    assert small.draws <= once.draws + 1 + len(task.goals.moved_objects)
    covered = _task(802)  # a goal member under another object: no attempt can change that
    res = sequential_plan(covered.scene, covered.goals, seed=0, budget_draws=10_000)
    assert not res.ok and res.attempts == 1 and res.failure.startswith("covered")
    rec = evaluate(task, "sequential", FAST).record
    assert rec["plan_ok"] is True and rec["iterations"] == again.draws


def test_tables_separate_our_rows_given_poses_ablation_and_quoted_rows():
    from lgmcts.bench.report import GIVEN_POSES, QUOTED, TABLE2_NOTE, table1, table2

    recs = [{"task": f"elgr-v1-{k:06d}", "suite": "elgr-v1", "method": m, "plan_ok": True, "exec_ok": True,
             "failure": None, "goal_match": None, "n_actions": 3, "n_relocations": 0, "n_unstack": 0,
             "plan_time_s": 0.01, "exec_time_s": 0.1} for k in range(2) for m in ("sequential", "pmcts", "lgmcts")]
    recs += [dict(r, task="elgr-v1-001500", exec_ok=False, failure="semantic: x") for r in recs[:3]]  # test split
    header, rows = table2(recs)
    kinds = [(row[0], row[2], row[3]) for row in rows]
    assert kinds[:6] == [("ours", "lgmcts", "test"), ("ours", "lgmcts", "dev"), (GIVEN_POSES, "pmcts", "test"),
                         (GIVEN_POSES, "pmcts", "dev"), ("ablation", "sequential", "test"),
                         ("ablation", "sequential", "dev")]
    sr_ep = {(row[2], row[3]): row[header.index("SR_ep")] for row in rows[:6]}
    assert sr_ep[("lgmcts", "dev")] == "100.00%" and sr_ep[("lgmcts", "test")] == "0.00%"
    assert all(kind == QUOTED and "(paper)" in name for kind, name, _ in kinds[6:]) and len(kinds) == 9
    assert "ablation" in TABLE2_NOTE and "quoted from the paper" in TABLE2_NOTE
    sf = [dict(r, suite="structformer-v1", task=f"structformer-v1-{k:06d}") for k, r in enumerate(recs)]
    tasks = {r["task"]: {"family": "line"} for r in sf}
    header, rows = table1(sf, tasks)
    assert [row[0] for row in rows] == ["ours", GIVEN_POSES, "ablation", QUOTED, QUOTED]
    assert [row[2] for row in rows] == ["dev", "dev", "dev", "-", "-"]


def test_table2_gives_plan_length_against_the_lower_bound_and_runs_record_it(tmp_path):
    from lgmcts.bench.report import table2
    from lgmcts.bench.results import read_jsonl
    from lgmcts.bench.runner import run_suite
    from lgmcts.planner.bounds import plan_lower_bound

    run_suite("elgr-v1", methods=("pmcts",), out_dir=tmp_path, indices=[SIMPLE_TASK], config=FAST, progress=False)
    (info,) = read_jsonl(tmp_path / "tasks.jsonl")
    task = _task(SIMPLE_TASK)
    assert info["lower_bound"] == plan_lower_bound(task.scene, task.goals) > 0
    rec = {"task": task.id, "suite": "elgr-v1", "method": "m", "plan_ok": True, "exec_ok": True, "failure": None,
           "goal_match": None, "n_actions": 3 * info["lower_bound"], "n_relocations": 0, "n_unstack": 0,
           "plan_time_s": 0.01, "exec_time_s": 0.1}
    header, rows = table2([rec], tasks={task.id: info})
    assert rows[0][header.index("actions / lower bound")] == "3.00"


def test_a_damaged_results_file_is_refused_and_a_torn_tail_is_not(tmp_path):
    from lgmcts.bench.results import read_jsonl
    from lgmcts.errors import BenchmarkError

    good = '{"task": "a"}\n{"task": "b"}\n'
    (tmp_path / "torn.jsonl").write_text(good + '{"task": "c", "fail')
    assert [r["task"] for r in read_jsonl(tmp_path / "torn.jsonl")] == ["a", "b"]
    (tmp_path / "damaged.jsonl").write_text('{"task": "a"}\nnot json\n{"task": "b"}\n')
    with pytest.raises(BenchmarkError) as exc:
        read_jsonl(tmp_path / "damaged.jsonl")
    assert "line 2" in exc.value.message and exc.value.remedy
