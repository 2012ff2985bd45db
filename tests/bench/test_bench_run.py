"""The evaluator end to end: records, resume, crashes, process pool, Dask, LFSP, report."""

import json
import pytest

from lgmcts.bench import get_suite
from lgmcts.bench.methods import RunConfig, evaluate, register_method
from lgmcts.bench.judge import goals_match
from lgmcts.bench.results import RECORD_FIELDS, read_results
from lgmcts.bench.runner import run_suite
from lgmcts.errors import BenchmarkError
from lgmcts.goals import Goal, GoalSet

ELGR_FAST = [9, 19]  # small tasks that plan in well under a second
SF_FAST = [4295, 7711]
FAST = RunConfig(execute="fast", max_iter=1500)


def _check_record(rec):
    assert tuple(rec) == RECORD_FIELDS
    for k in ("parse_ok", "goal_match", "plan_ok", "exec_ok"):
        assert rec[k] in (True, False, None)


def test_end_to_end_both_suites_inline(tmp_path):
    s1 = run_suite("elgr-v1", methods=("lgmcts", "pmcts", "sequential", "lfsp"), out_dir=tmp_path / "e",
                   indices=ELGR_FAST, config=FAST, progress=False)
    s2 = run_suite("structformer-v1", methods=("lgmcts", "pmcts"), out_dir=tmp_path / "s", indices=SF_FAST,
                   config=RunConfig(execute="none", max_iter=1500), progress=False)
    assert s1.done == 8 and s2.done == 4
    recs = read_results(tmp_path / "e")
    for rec in recs + read_results(tmp_path / "s"):
        _check_record(rec)
    lg = [r for r in recs if r["method"] == "lgmcts"]
    assert all(r["parse_ok"] and r["goal_match"] for r in lg)
    assert all(r["plan_ok"] and r["exec_ok"] and r["failure"] is None for r in lg)
    lfsp = [r for r in recs if r["method"] == "lfsp"]
    assert all(r["plan_ok"] is None and r["failure"].startswith("not run") for r in lfsp)
    sf = read_results(tmp_path / "s")
    assert all(r["exec_ok"] is None and r["parse_ok"] is None for r in sf)
    assert all(r["failure"] is None for r in sf if r["method"] == "lgmcts")
    tasks = [json.loads(line) for line in (tmp_path / "e" / "tasks.jsonl").read_text().splitlines()]
    assert [t["task"] for t in tasks] == ["elgr-v1-000009", "elgr-v1-000019"]


def test_resume_skips_done_tasks_and_refuses_to_overwrite(tmp_path):
    run_suite("elgr-v1", methods=("pmcts",), out_dir=tmp_path, indices=[9], config=FAST, progress=False)
    with pytest.raises(BenchmarkError):
        run_suite("elgr-v1", methods=("pmcts",), out_dir=tmp_path, indices=[9, 19], config=FAST, progress=False)
    summary = run_suite("elgr-v1", methods=("pmcts",), out_dir=tmp_path, indices=[9, 19], config=FAST,
                        resume=True, progress=False)
    assert summary.skipped == 1 and summary.done == 1
    assert [r["task"] for r in read_results(tmp_path)] == ["elgr-v1-000009", "elgr-v1-000019"]


def _boom(task, config):
    raise RuntimeError(f"deliberate failure on {task.id}")


def test_a_task_that_raises_is_a_failure_record(tmp_path):
    register_method("boom", _boom)
    summary = run_suite("elgr-v1", methods=("boom", "pmcts"), out_dir=tmp_path, indices=[9], config=FAST,
                        progress=False)
    assert summary.done == 2
    recs = {r["method"]: r for r in read_results(tmp_path)}
    assert recs["boom"]["plan_ok"] is False
    assert recs["boom"]["failure"].startswith("crash: RuntimeError: deliberate failure on elgr-v1-000009")
    assert recs["pmcts"]["failure"] is None


def test_process_pool_and_dask_give_the_same_records(tmp_path):
    pytest.importorskip("distributed")
    inline = run_suite("elgr-v1", methods=("pmcts",), out_dir=tmp_path / "a", indices=ELGR_FAST, config=FAST,
                       progress=False)
    pool = run_suite("elgr-v1", methods=("pmcts",), out_dir=tmp_path / "b", indices=ELGR_FAST, config=FAST,
                     workers=2, progress=False)
    dask = run_suite("elgr-v1", methods=("pmcts",), out_dir=tmp_path / "c", indices=ELGR_FAST, config=FAST,
                     workers=1, dask="local", progress=False)
    assert inline.done == pool.done == dask.done == 2

    def key(d):
        return sorted((r["task"], r["plan_ok"], r["exec_ok"], r["n_actions"], r["iterations"])
                      for r in read_results(d))

    assert key(tmp_path / "a") == key(tmp_path / "b") == key(tmp_path / "c")


def test_lfsp_against_a_loopback_endpoint(chat_server, monkeypatch):
    from lgmcts.bench.lfsp import reference_answer

    monkeypatch.setenv("OPENAI_API_KEY", "test-key")
    url = f"http://127.0.0.1:{chat_server.server_address[1]}/v1"
    task = get_suite("elgr-v1").generate(19)
    config = RunConfig(execute="fast", llm="test-model", base_url=url)
    chat_server.answer = json.dumps(reference_answer(task))
    good = evaluate(task, "lfsp", config).record
    _check_record(good)
    assert good["plan_ok"] is True and good["n_actions"] == len(reference_answer(task)["actions"])
    assert good["exec_ok"] is True and good["failure"] is None
    chat_server.answer = json.dumps({"actions": [{"object": 99, "to": [0.5, 0.0, 0.0]}]})
    bad = evaluate(task, "lfsp", config).record
    assert bad["plan_ok"] is False and "not in the scene" in bad["failure"]
    chat_server.answer = "this is not json"
    worse = evaluate(task, "lfsp", config).record
    assert worse["plan_ok"] is False and worse["failure"].startswith("llm:")


def test_goal_match_semantics():
    truth = GoalSet((Goal("line", (1, 2, 3)), Goal("spatial", (4,), ("left", "front"), 5)))
    same = GoalSet((Goal("spatial", (4,), ("front", "left"), 6), Goal("line", (3, 2, 1))))
    assert goals_match(same, truth, {1: (5, 6)})
    assert not goals_match(same, truth)  # anchor 6 only counts when "one X" allows it
    assert not goals_match(GoalSet((Goal("line", (1, 2)), truth.goals[1])), truth)
    assert not goals_match(GoalSet((Goal("circle", (1, 2, 3)), truth.goals[1])), truth)
    tower = GoalSet((Goal("tower", (1, 2)),))
    assert not goals_match(GoalSet((Goal("tower", (2, 1)),)), tower)


def test_report_writes_tables_and_plots(tmp_path):
    from lgmcts.bench.report import write_report
    from lgmcts.cli import main

    run_suite("elgr-v1", methods=("pmcts", "sequential"), out_dir=tmp_path / "e", indices=ELGR_FAST, config=FAST,
              progress=False)
    run_suite("structformer-v1", methods=("pmcts",), out_dir=tmp_path / "s", indices=SF_FAST,
              config=RunConfig(execute="none"), progress=False)
    md = tmp_path / "docs" / "results.md"
    text = write_report([tmp_path / "e", tmp_path / "s"], out_dir=tmp_path / "rep", markdown_path=md,
                        command="lgmcts bench report ...")
    assert "Table I" in text and "Table II" in text and "SR_ep" in text
    for name in ("table1.csv", "table2.csv", "failures.csv", "success_vs_budget.png", "plan_time.png",
                 "time_vs_objects.png", "gallery.png", "report.md"):
        assert (tmp_path / "rep" / name).exists(), name
    assert "](../rep/gallery.png)" in md.read_text()
    assert main(["bench", "report", str(tmp_path / "e"), "--no-plots"]) == 0
