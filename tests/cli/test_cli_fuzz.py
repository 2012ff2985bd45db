"""CLI fuzz suite (issue 10): mutated scene, goal and plan files and flags never make an internal error.

Each case runs a real command through ``lgmcts.cli.main`` in an empty working folder and asserts:
exit 0, 1 or 2 (never 3), no traceback, a bounded time, and no file written except those asked for.
The number of examples is kept small so that the suite adds well under 30 s.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import tempfile
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lgmcts.cli import main

from fuzzkit import mutated as fuzz_mutated

ROOT = Path(__file__).resolve().parents[2]
SCENE = json.loads((ROOT / "examples/scenes/demo-unstack-relocate.json").read_text())
GOAL = json.loads((ROOT / "examples/goals/demo-unstack-relocate.json").read_text())
CASE_TIME_LIMIT_S = 15.0  # generous for a loaded 2-core machine; typical cases take well under 1 s

WEIRD = [math.nan, math.inf, -math.inf, 1e308, -1e308, 1e-12, -1e-12, 0, -1, 2**70, 0.5, 3, "0", "", "é✓",
         "x" * 5000, None, True, False, [], {}, [0, 0], [[0.0, 0.0]] * 3, {"type": "box"}, "box", "line"]
FLAG_VALUES = ["-1", "0", "1", "nan", "inf", "-inf", "1e308", "abc", "", "18446744073709551616", "0.001", "7"]


def _plan_doc() -> dict:
    from lgmcts.goals import goals_from_dict
    from lgmcts.planner import plan, plan_to_dict
    from lgmcts.scene import scene_from_dict

    result = plan(scene_from_dict(SCENE), goals_from_dict(GOAL), seed=0)
    return json.loads(json.dumps(plan_to_dict(result.plan)))


PLAN = _plan_doc()


def mutated(base: dict):
    """``base`` with one to three mutations: a value replaced, a key deleted, or an extra key."""
    return fuzz_mutated(base, weird=WEIRD, extra_keys=["extra", "ID", "é"],
                        values=st.sampled_from(WEIRD) | st.floats() | st.integers() | st.text(max_size=20),
                        max_mutations=3)


def run_case(argv_for, files: dict[str, object], allowed: set[str]) -> tuple[int, str]:
    """Write ``files`` into a fresh folder, run ``main(argv_for(folder))`` there, check the rules."""
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        for name, doc in files.items():
            (d / name).write_text(doc if isinstance(doc, str) else json.dumps(doc))
        before = set(os.listdir(d))
        out, err = io.StringIO(), io.StringIO()
        cwd = os.getcwd()
        os.chdir(d)
        t0 = time.monotonic()
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                code = main([str(a) for a in argv_for(d)])
        finally:
            os.chdir(cwd)
        took = time.monotonic() - t0
        text = out.getvalue() + err.getvalue()
        assert code in (0, 1, 2), (code, text[-2000:])
        assert "Traceback" not in text and "internal error" not in text, text[-2000:]
        assert took < CASE_TIME_LIMIT_S, took
        extra = set(os.listdir(d)) - before - allowed
        assert not extra, (extra, text[-500:])
        if code == 2:
            assert "error:" in err.getvalue() and "fix:" in err.getvalue(), err.getvalue()
        return code, text


FUZZ = settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
FUZZ_SLOW = settings(max_examples=12, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))


@FUZZ
@given(scene=mutated(SCENE), goal=st.just(GOAL) | mutated(GOAL), plan=st.just(PLAN) | mutated(PLAN))
def test_validate_survives_mutated_files(scene, goal, plan):
    run_case(lambda d: ["validate", d / "s.json", d / "g.json", d / "p.json"],
             {"s.json": scene, "g.json": goal, "p.json": plan}, set())


@FUZZ
@given(plan=mutated(PLAN))
def test_validate_survives_mutated_plans(plan):
    run_case(lambda d: ["validate", d / "s.json", d / "g.json", d / "p.json", "--json"],
             {"s.json": SCENE, "g.json": GOAL, "p.json": plan}, set())


@FUZZ_SLOW
@given(scene=mutated(SCENE), goal=st.just(GOAL) | mutated(GOAL), seed=st.sampled_from(FLAG_VALUES),
       max_iter=st.sampled_from(FLAG_VALUES))
def test_plan_survives_mutated_files_and_flags(scene, goal, seed, max_iter):
    code, _ = run_case(lambda d: ["plan", "--scene", d / "s.json", "--goal", d / "g.json", "--seed", seed,
                                  "--max-iter", max_iter, "--plan-file", d / "out.json"],
                       {"s.json": scene, "g.json": goal}, {"out.json"})


@FUZZ_SLOW
@given(plan=mutated(PLAN), noise=st.sampled_from(FLAG_VALUES + ["0.01"]))
def test_execute_survives_mutated_plans_and_flags(plan, noise):
    run_case(lambda d: ["execute", "--scene", d / "s.json", "--plan", d / "p.json", "--mode", "fast",
                        "--place-noise", noise], {"s.json": SCENE, "p.json": plan}, set())


@FUZZ_SLOW
@given(scene=mutated(SCENE), index=st.sampled_from(FLAG_VALUES), placed=st.sampled_from(FLAG_VALUES))
def test_show_and_show_prior_survive_mutated_scenes_and_flags(scene, index, placed):
    run_case(lambda d: ["show", d / "s.json", "--goal", d / "g.json", "--out", d / "x.png"],
             {"s.json": scene, "g.json": GOAL}, {"x.png"})
    run_case(lambda d: ["show-prior", d / "s.json", "--goal", d / "g.json", "--index", index, "--placed", placed,
                        "--out", d / "p.png"], {"s.json": SCENE, "g.json": GOAL}, {"p.png", "p-sequence.png"})


@FUZZ_SLOW
@given(flag=st.sampled_from(["--limit", "--every", "--max-iter", "--seed", "--workers"]),
       value=st.sampled_from(FLAG_VALUES))
def test_bench_run_survives_odd_flags(flag, value):
    argv = lambda d: ["bench", "run", "structformer-v1", "--method", "sequential", "--workers", "1", "--limit", "1",
                      "--no-progress", "--out", d / "run", flag, value]  # noqa: E731 - the last flag wins
    run_case(argv, {}, {"run"})


@pytest.mark.parametrize("text", ["", "{", "[]", "null", "1e999", '{"format": "lgmcts.scene/1"}', "\ufeff{}",
                                  '{"format": "lgmcts.scene/1", "workspace": ' + "[" * 5000 + "]" * 5000 + "}"])
def test_garbage_files_are_exit_2(text):
    for argv in (lambda d: ["validate", d / "x.json", d / "x.json", d / "x.json"],
                 lambda d: ["show", d / "x.json", "--out", d / "x.png"],
                 lambda d: ["execute", "--scene", d / "x.json", "--plan", d / "x.json", "--mode", "fast"]):
        code, _ = run_case(argv, {"x.json": text}, set())
        assert code == 2
