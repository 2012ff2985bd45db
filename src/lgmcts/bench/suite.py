"""Versioned benchmark suites: the task value, the suite spec, task streams, task files (registry: lgmcts.bench.registry).

A suite is a :class:`SuiteSpec` with an id such as ``elgr-v1``; any change to how its tasks
are generated bumps the version. Task ``i`` is a pure function of ``(suite id, i)``: its
random stream is ``task_rng(suite_id, i, attempt)`` and it never depends on tasks ``0..i-1``.
A generator that fails to build a valid task with one attempt's stream moves on to the next
attempt (the attempt number is recorded in the task's meta).

Task directory layout (written by ``lgmcts bench generate``)::

    DIR/<task id>/scene.json          the start, lgmcts.scene/1
    DIR/<task id>/goal.json           the ground-truth goal, lgmcts.goal/1
    DIR/<task id>/instruction.txt     the instruction in words
    DIR/<task id>/target.scene.json   a ground-truth arrangement satisfying the goal
    DIR/<task id>/meta.json           family, flags (crowded, stacked), anchor choices, attempt
"""

from __future__ import annotations

import json
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from lgmcts.errors import BenchmarkError
from lgmcts.goals import GoalSet, goals_from_dict, goals_to_dict
from lgmcts.outputs import write_atomic
from lgmcts.scene import Scene, scene_from_dict, scene_to_dict


@dataclass(frozen=True)
class Task:
    """One benchmark task.

    Attributes:
        suite: suite id, e.g. ``"elgr-v1"``.
        index: position in the suite (0-based).
        family: task family ("line+spatial", or a StructFormer family "circle").
        scene: the start scene.
        goals: the ground-truth goal.
        target: a ground-truth arrangement that passes every goal check.
        instruction: the instruction in words.
        meta: JSON-ready extras: ``crowded``, ``stacked``, ``attempt``, ``anchor_choices``
            (``{goal index: [ids]}``: any of these anchors satisfies a "one X" reference).
    """

    suite: str
    index: int
    family: str
    scene: Scene
    goals: GoalSet
    target: Scene
    instruction: str
    meta: dict = field(default_factory=dict)

    @property
    def id(self) -> str:
        return task_id(self.suite, self.index)

    @property
    def anchor_choices(self) -> dict[int, tuple[int, ...]]:
        raw = self.meta.get("anchor_choices", {})
        return {int(k): tuple(v) for k, v in raw.items()}


@dataclass(frozen=True)
class SuiteSpec:
    """A versioned task family.

    Attributes:
        id: ``<name>-v<version>``.
        size: number of tasks in the default suite.
        generate: ``generate(index) -> Task``, deterministic.
        family_of: ``family_of(index) -> str`` without generating the task.
        families: family names in report order.
        default_execute: execution mode the evaluator uses unless told otherwise.
        parsed: whether methods get the instruction (True) or the goal (False, StructFormer).
        description: one paragraph for reports.
        split_of: ``split_of(name) -> indices`` of the ``dev`` and ``test`` splits, or None for
            the default: ``dev`` is the first half of the indices, ``test`` the second half.
            Tune on ``dev`` only; report ``test``.
    """

    id: str
    size: int
    generate: Callable[[int], Task]
    family_of: Callable[[int], str]
    families: tuple[str, ...]
    default_execute: str
    parsed: bool
    description: str
    split_of: Callable[[str], range | tuple[int, ...]] | None = None

    def split(self, name: str) -> list[int]:
        """The task indices of split ``name`` (``dev`` or ``test``), in increasing order.

        >>> from lgmcts.bench.registry import get_suite
        >>> get_suite("elgr-v1").split("test")[:2]
        [800, 801]
        """
        if name not in SPLITS:
            raise BenchmarkError(f"unknown split {name!r}.", remedy=f"Use one of {list(SPLITS)}.")
        if self.split_of is not None:
            return sorted(self.split_of(name))
        half = self.size // 2
        return list(range(0, half) if name == "dev" else range(half, self.size))


SPLITS = ("dev", "test")
def task_id(suite_id: str, index: int) -> str:
    return f"{suite_id}-{index:06d}"


def index_of_task(task: str) -> int:
    """The index encoded in a task id ``<suite>-<index>``."""
    return int(task.rsplit("-", 1)[1])


def task_rng(suite_id: str, index: int, attempt: int = 0) -> np.random.Generator:
    """The random stream of task ``index`` of ``suite_id`` (attempt ``attempt``)."""
    seq = np.random.SeedSequence(entropy=zlib.crc32(suite_id.encode("utf-8")), spawn_key=(index, attempt))
    return np.random.default_rng(seq)


def write_task(task: Task, out_dir: str | Path) -> Path:
    """Write ``task`` under ``out_dir/<task id>/``; returns that directory."""
    d = Path(out_dir) / task.id
    write_atomic(d / "scene.json", json.dumps(scene_to_dict(task.scene), indent=1) + "\n")
    write_atomic(d / "goal.json", json.dumps(goals_to_dict(task.goals), indent=1) + "\n")
    write_atomic(d / "target.scene.json", json.dumps(scene_to_dict(task.target), indent=1) + "\n")
    write_atomic(d / "instruction.txt", task.instruction + "\n")
    meta = {"suite": task.suite, "index": task.index, "family": task.family, **task.meta}
    write_atomic(d / "meta.json", json.dumps(meta, indent=1) + "\n")
    return d


def read_task(task_dir: str | Path) -> Task:
    """Read a task directory written by :func:`write_task` (full validation)."""
    d = Path(task_dir)
    try:
        meta = json.loads((d / "meta.json").read_text(encoding="utf-8"))
        scene = scene_from_dict(json.loads((d / "scene.json").read_text(encoding="utf-8")), source=str(d / "scene.json"))
        target = scene_from_dict(json.loads((d / "target.scene.json").read_text(encoding="utf-8")),
                                 source=str(d / "target.scene.json"))
        goals = goals_from_dict(json.loads((d / "goal.json").read_text(encoding="utf-8")), source=str(d / "goal.json"))
        instruction = (d / "instruction.txt").read_text(encoding="utf-8").strip()
    except FileNotFoundError as exc:
        raise BenchmarkError(f"task directory {str(d)!r} is incomplete: {exc.filename} is missing.",
                             remedy="Regenerate it with `lgmcts bench generate`.") from None
    suite, index, family = meta.pop("suite"), meta.pop("index"), meta.pop("family")
    return Task(suite, int(index), family, scene, goals, target, instruction, meta)
