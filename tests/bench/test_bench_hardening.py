"""`lgmcts bench` cannot corrupt its results (issue 10): a locked run folder, resume with the same
settings only, torn tails repaired, duplicate records refused, SIGTERM stops the workers, and bench
arguments validated. Each case is bounded in time."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from clikit import assert_bad_input, run
from lgmcts.cli import main

ROOT = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
QUICK = ["bench", "run", "structformer-v1", "--method", "sequential", "--workers", "1", "--no-progress"]




def records(run_dir: Path) -> list[dict]:
    return [json.loads(line) for line in (run_dir / "results.jsonl").read_text().splitlines()]


def spawn(*argv) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "lgmcts.cli", *map(str, argv)], env=ENV, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)


def wait_for_records(run_dir: Path, n: int, proc: subprocess.Popen, timeout_s: float = 90.0) -> None:
    t0 = time.monotonic()
    path = run_dir / "results.jsonl"
    while time.monotonic() - t0 < timeout_s:
        if path.exists() and len(path.read_text().splitlines()) >= n:
            return
        if proc.poll() is not None:
            raise AssertionError(f"run ended early: {proc.stderr.read()}")
        time.sleep(0.05)
    raise AssertionError("no records in time")


def children_of(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    stat = Path(f"/proc/{pid}/stat")
    return not (stat.exists() and stat.read_text().split()[2] == "Z")


# ---------------------------------------------------------------- arguments


@pytest.mark.parametrize("argv,flag", [
    (["--max-iter", "0"], "--max-iter"), (["--max-iter", "-1"], "--max-iter"), (["--seed", "-1"], "--seed"),
    (["--every", "0"], "--every"), (["--limit", "-1"], "--limit"), (["--limit", "0"], "--limit"),
    (["--start", "-1"], "--start"),
    (["--workers", "0"], "--workers"), (["--method", "nope"], "nope"), (["--dask-timeout-s", "nan"], "--dask"),
])
def test_bench_run_arguments_are_validated(tmp_path, capsys, argv, flag):
    code, _, err = run(capsys, *QUICK, "--out", tmp_path / "r", *argv)
    assert_bad_input(code, err, flag)
    assert not (tmp_path / "r").exists()


def test_bench_run_start_skips_the_first_tasks_of_the_split(tmp_path, capsys):
    from lgmcts.bench import get_suite
    from lgmcts.bench.suite import task_id

    test = get_suite("structformer-v1").split("test")
    code, _, err = run(capsys, *QUICK, "--split", "test", "--start", "5", "--limit", "2", "--out", tmp_path / "r")
    assert code == 0, err
    assert sorted({r["task"] for r in records(tmp_path / "r")}) == sorted(task_id("structformer-v1", i)
                                                                          for i in test[5:7])


def test_bench_generate_limit_is_validated(tmp_path, capsys):
    for bad in ("-1", "0"):
        code, out, err = run(capsys, "bench", "generate", "elgr-v1", "--limit", bad, "--out", tmp_path / "t")
        assert_bad_input(code, err, "--limit")
    assert not (tmp_path / "t").exists()
    code, _, err = run(capsys, "bench", "generate", "nope-v9", "--limit", "1", "--out", tmp_path / "t")
    assert_bad_input(code, err, "nope-v9")


def test_run_json_records_the_limit_and_no_carriage_returns_off_a_terminal(tmp_path):
    argv = ["bench", "run", "structformer-v1", "--method", "sequential", "--workers", "1", "--limit", "2",
            "--out", tmp_path / "r"]
    r = subprocess.run([sys.executable, "-m", "lgmcts.cli", *map(str, argv)], env=ENV, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode in (0, 1), r.stderr
    assert "\r" not in r.stderr + r.stdout  # no progress bar when stderr is not a terminal
    run_json = json.loads((tmp_path / "r" / "run.json").read_text())
    assert run_json[-1]["limit"] == 2


# ---------------------------------------------------------------- one run per folder


@pytest.mark.timeout(180)
def test_a_second_run_on_the_same_folder_is_refused_naming_the_holder(tmp_path):
    out = tmp_path / "r"
    first = spawn("bench", "run", "elgr-v1", "--method", "lgmcts", "--workers", "1", "--no-progress",
                  "--out", out)  # the whole suite: still running when the second starts; stopped below
    try:
        wait_for_records(out, 1, first)
        second = subprocess.run([sys.executable, "-m", "lgmcts.cli", "bench", "run", "elgr-v1", "--method",
                                 "lgmcts", "--workers", "1", "--no-progress", "--out", str(out), "--resume"],
                                env=ENV, capture_output=True, text=True, timeout=60)
        assert second.returncode == 2, second.stderr
        assert str(first.pid) in second.stderr and "error:" in second.stderr and "fix:" in second.stderr
    finally:
        first.send_signal(signal.SIGINT)
        first.wait(timeout=60)
    recs = records(out)
    assert len({r["task"] for r in recs}) == len(recs)  # no duplicated record
    # the lock goes with its holder: a resume afterwards works
    code = subprocess.run([sys.executable, "-m", "lgmcts.cli", "bench", "run", "elgr-v1", "--method", "lgmcts",
                           "--workers", "1", "--no-progress", "--limit", str(len(recs) + 1), "--out", str(out),
                           "--resume"], env=ENV, capture_output=True, text=True, timeout=120)
    assert code.returncode in (0, 1), code.stderr


def test_a_stale_lock_of_a_dead_process_is_taken_over(tmp_path, capsys):
    out = tmp_path / "r"
    out.mkdir()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (out / ".lock").write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname()}))
    code, _, err = run(capsys, *QUICK, "--limit", "1", "--out", out)
    assert code in (0, 1), err
    assert not (out / ".lock").exists()
    (out / ".lock").write_text("")  # left empty by a crash (e.g. a full disk) long ago
    os.utime(out / ".lock", (time.time() - 60, time.time() - 60))
    code, _, err = run(capsys, *QUICK, "--limit", "2", "--out", out, "--resume")
    assert code in (0, 1), err
    (out / ".lock").write_text("")  # ... but a fresh one may be a holder still writing it
    code, _, err = run(capsys, *QUICK, "--limit", "3", "--out", out, "--resume")
    assert_bad_input(code, err, "in use")


# ---------------------------------------------------------------- resume


def test_resume_with_other_settings_is_refused_naming_them(tmp_path, capsys):
    out = tmp_path / "r"
    code, _, err = run(capsys, *QUICK, "--limit", "2", "--out", out)
    assert code in (0, 1), err
    before = (out / "results.jsonl").read_bytes()
    for argv, word in ((["--max-iter", "500"], "max_iter"), (["--execute", "fast"], "execute"),
                       (["--seed", "3"], "seed")):
        code, _, err = run(capsys, *QUICK, "--limit", "3", "--out", out, "--resume", *argv)
        assert_bad_input(code, err, word)
    code, _, err = run(capsys, "bench", "run", "elgr-v1", "--method", "sequential", "--workers", "1",
                       "--no-progress", "--limit", "3", "--out", out, "--resume")
    assert_bad_input(code, err, "suite", "elgr-v1", "structformer-v1")
    assert (out / "results.jsonl").read_bytes() == before
    code, _, err = run(capsys, *QUICK, "--limit", "3", "--out", out, "--resume")
    assert code in (0, 1), err
    assert len(records(out)) == 3


def test_a_torn_last_line_is_repaired_before_appending(tmp_path, capsys):
    out = tmp_path / "r"
    code, _, err = run(capsys, *QUICK, "--limit", "3", "--out", out)
    assert code in (0, 1), err
    lines = (out / "results.jsonl").read_text().splitlines(keepends=True)
    torn = lines[2][: len(lines[2]) // 2]
    (out / "results.jsonl").write_text("".join(lines[:2]) + torn)  # killed while writing record 3
    code, out_text, err = run(capsys, *QUICK, "--limit", "4", "--out", out, "--resume")
    assert code in (0, 1), err
    assert "torn" in (out_text + err).lower()
    recs = records(out)  # every line parses again
    assert sorted(r["task"] for r in recs) == sorted({r["task"] for r in recs}) and len(recs) == 4


def test_report_refuses_duplicate_task_records(tmp_path, capsys):
    out = tmp_path / "r"
    code, _, err = run(capsys, *QUICK, "--limit", "2", "--out", out)
    assert code in (0, 1), err
    path = out / "results.jsonl"
    path.write_text(path.read_text() + path.read_text().splitlines(keepends=True)[0])
    code, _, err = run(capsys, "bench", "report", out, "--no-plots", "--out", tmp_path / "rep")
    assert_bad_input(code, err, "duplicate", "structformer-v1-")
    assert not (tmp_path / "rep").exists()


# ---------------------------------------------------------------- signals


@pytest.mark.timeout(180)
def test_sigterm_stops_the_workers_promptly_and_keeps_the_records(tmp_path):
    out = tmp_path / "r"
    proc = spawn("bench", "run", "elgr-v1", "--method", "lgmcts", "--workers", "2", "--no-progress",
                 "--limit", "400", "--out", out)
    try:
        wait_for_records(out, 2, proc)
        workers = children_of(proc.pid)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=30)
        took = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert took < 10.0, took
    assert code != 0 and code != 3
    deadline = time.monotonic() + 5
    while any(alive(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [w for w in workers if alive(w)]
    recs = records(out)  # every line parses: nothing torn
    assert len(recs) >= 2 and len({r["task"] for r in recs}) == len(recs)
    assert not (out / ".lock").exists()


# ---------------------------------------------------------------- dask


@pytest.mark.timeout(60)
def test_unreachable_dask_scheduler_is_exit_2_after_the_timeout(tmp_path, capsys):
    pytest.importorskip("distributed")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # nothing listens there once closed
    t0 = time.monotonic()
    code, _, err = run(capsys, *QUICK, "--limit", "1", "--out", tmp_path / "r", "--dask", f"tcp://127.0.0.1:{port}",
                       "--dask-timeout-s", "2")
    assert time.monotonic() - t0 < 20
    assert_bad_input(code, err, f"127.0.0.1:{port}")


@pytest.mark.timeout(180)
def test_sigterm_does_not_wait_for_long_tasks_in_flight(tmp_path):
    """Gripper execution takes seconds per task: SIGTERM must stop the workers, not wait for them."""
    out = tmp_path / "r"
    proc = spawn("bench", "run", "elgr-v1", "--method", "pmcts", "--execute", "gripper", "--workers", "2",
                 "--no-progress", "--limit", "40", "--out", out)
    try:
        t0 = time.monotonic()
        while len(children_of(proc.pid)) < 2 and time.monotonic() - t0 < 60:
            time.sleep(0.1)
        workers = children_of(proc.pid)
        time.sleep(4.0)  # the workers are inside their first tasks (MuJoCo gripper runs)
        t1 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=60)
        took = time.monotonic() - t1
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert took < 5.0, took
    deadline = time.monotonic() + 5  # (the multiprocessing resource tracker leaves right after its parent)
    while any(alive(w) for w in workers) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [w for w in workers if alive(w)]
    if (out / "results.jsonl").exists():
        records(out)  # whatever was written parses
