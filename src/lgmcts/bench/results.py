"""The fixed per-task result record and the ``results.jsonl`` file (the grader: :mod:`lgmcts.bench.judge`).

One JSON line per (task, method) with exactly the fields of ``RECORD_FIELDS``:

====================  ==========================================================================
task, suite, method   identifiers (``elgr-v1-000123``, ``elgr-v1``, ``lgmcts``)
parse_ok              the instruction was parsed into a valid goal; null when the method is
                      given the goal (PMCTS, sequential, StructFormer suites, LFSP)
goal_match            the parsed goal equals the ground truth (see :func:`~lgmcts.bench.judge.goals_match`); null
                      when nothing was parsed
embedding_goals       how many parsed goals had their pattern decided by the Sentence-BERT
                      match rather than an exact key; null when nothing was parsed
plan_ok               SR_p: the method produced a complete plan within its budget (planners:
                      a solved, validated search; LFSP: a well-formed answer)
exec_ok               SR_ep: the plan was executed and the final scene passes every
                      ground-truth goal check (:func:`~lgmcts.bench.judge.truth_holds`); false when execution was
                      requested but there was no plan; null when execution is off
n_actions, n_relocations, n_unstack   plan length and its relocate / unstack actions
iterations            search iterations (null for methods without a search)
plan_time_s, exec_time_s              wall time (s) of planning and of execution
failure               null on full success, else a short reason "<class>: <detail>"
====================  ==========================================================================
"""

from __future__ import annotations

import json
from pathlib import Path

from lgmcts.bench.judge import goals_match, truth_holds  # noqa: F401  (the grader; also importable from here)
from lgmcts.errors import BenchmarkError, OutputError

RECORD_FIELDS = ("task", "suite", "method", "parse_ok", "goal_match", "embedding_goals", "plan_ok", "exec_ok", "n_actions",
                 "n_relocations", "n_unstack", "iterations", "plan_time_s", "exec_time_s", "failure")
RESULTS_FILE = "results.jsonl"
TASKS_FILE = "tasks.jsonl"  # sidecar: family, n_objects, crowded, stacked per task
FAILURE_MAX_CHARS = 300


def make_record(**fields) -> dict:
    """A record with exactly ``RECORD_FIELDS`` (missing ones null); unknown names are an error."""
    unknown = set(fields) - set(RECORD_FIELDS)
    if unknown:
        raise BenchmarkError(f"unknown result fields {sorted(unknown)}.", remedy=f"Use only {list(RECORD_FIELDS)}.")
    rec = {k: fields.get(k) for k in RECORD_FIELDS}
    if isinstance(rec["failure"], str) and len(rec["failure"]) > FAILURE_MAX_CHARS:
        rec["failure"] = rec["failure"][:FAILURE_MAX_CHARS - 3] + "..."
    for k in ("plan_time_s", "exec_time_s"):
        if rec[k] is not None:
            rec[k] = round(float(rec[k]), 6)
    return rec


def failure_class(failure: str | None) -> str:
    """The class of a failure reason: the text before the first colon ("parse", "unsolved", ...)."""
    if not failure:
        return "ok"
    return failure.split(":", 1)[0].strip() or "other"


def append_record(path: str | Path, record: dict) -> None:
    """Append one record as a JSON line (flushed, so an interrupted run keeps it).

    Raises:
        OutputError: the file cannot be written (disk full, permissions); a line torn by it is
            cut off by :func:`repair_torn_tail` when the run is resumed.
    """
    try:
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(record, sort_keys=False) + "\n")
            fh.flush()
    except OSError as exc:
        raise OutputError(f"cannot append to {str(path)!r}: {exc.strerror or exc}.",
                          remedy="Free some space, then continue the run with --resume.") from None


def repair_torn_tail(path: str | Path) -> str | None:
    """Cut a torn last line (a crash or kill while it was written) off the JSON-lines file ``path``.

    Records are appended whole and flushed, so only the last line can be torn: one without its
    newline, or one that does not parse. Appending after it would glue the next record onto it.
    Returns a note on what was removed, or None when the file was sound (or missing).
    """
    p = Path(path)
    if not p.exists():
        return None
    data = p.read_bytes()
    if not data:
        return None
    body, _, last = data.rstrip(b"\n").rpartition(b"\n")
    keep = len(body) + 1 if body else 0
    try:
        json.loads(last.decode("utf-8"))
        ok = data.endswith(b"\n")
    except (UnicodeDecodeError, json.JSONDecodeError):
        ok = False
    if ok:
        return None
    if not data.endswith(b"\n"):
        try:
            json.loads(last.decode("utf-8"))  # whole record, only its newline missing: keep it
            with open(p, "ab") as fh:
                fh.write(b"\n")
            return f"{p.name}: added the missing newline after the last record"
        except (UnicodeDecodeError, json.JSONDecodeError):
            pass
    with open(p, "r+b") as fh:
        fh.truncate(keep)
    shown = last[:60].decode("utf-8", "replace")
    return f"{p.name}: removed a torn last line ({len(data) - keep} bytes: {shown!r}...); that task runs again"


def read_jsonl(path: str | Path) -> list[dict]:
    """Every record of ``path``; a torn last line (a crash while writing it) is skipped.

    Raises:
        BenchmarkError: a line before the last is not a JSON object (the file was damaged; a
            report or resume built on it would silently drop records).
    """
    p = Path(path)
    if not p.exists():
        return []
    lines = [(k, line.strip()) for k, line in enumerate(p.read_text(encoding="utf-8").splitlines(), start=1)]
    lines = [(k, line) for k, line in lines if line]
    out = []
    for n, (k, line) in enumerate(lines):
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            rec = None
        if isinstance(rec, dict):
            out.append(rec)
        elif n < len(lines) - 1:
            raise BenchmarkError(f"{str(p)!r} line {k} is not a JSON record: {line[:80]!r}.",
                                 remedy="Restore the file from a copy, or delete that line by hand and run "
                                        "again with --resume to redo its task.")
    return out


def read_results(run_dir: str | Path) -> list[dict]:
    """The records of ``run_dir/results.jsonl``; raises if the file is missing."""
    p = Path(run_dir) / RESULTS_FILE
    if not p.exists():
        raise BenchmarkError(f"no {RESULTS_FILE} in {str(run_dir)!r}.",
                             remedy="Run `lgmcts bench run SUITE --out DIR` first, or check the directory.")
    return read_jsonl(p)
