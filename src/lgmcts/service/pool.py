"""Running jobs off the event loop: a bounded pool of warm worker processes, and a thread lane.

Planning, execution and prior maps are CPU-bound: they run in ``workers`` processes (started
with ``spawn``, each importing and exercising the planner once), so the event loop stays free
for health checks and the other requests. Parsing runs on threads of the main process, where
the language model is loaded once. Both lanes are bounded: past ``workers + max_queued`` jobs
a new one is refused at once (:class:`ServiceBusy`, HTTP 503) rather than queued without end.

A job's typed error crosses the process boundary as data (``LgmctsError`` subclasses are
rebuilt with their message and remedy); anything else is reported as a bug.

>>> _call(int, ("7",))
('ok', 7)
>>> _call(int, ("x",))[0]
'bug'
"""

from __future__ import annotations

import asyncio
import json
import multiprocessing
import threading
import traceback
from concurrent.futures import Executor, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool

import lgmcts.errors as errors_module
from lgmcts.errors import LgmctsError


class ServiceBusy(Exception):
    """Every worker is busy and the queue is full."""


class ServiceTimeout(Exception):
    """A job ran past its hard deadline."""


class JobFailed(Exception):
    """A job raised something other than a typed lgmcts error (a bug), or its worker died."""


def _call(fn, args, kwargs=None):
    """Run ``fn`` and return its outcome as picklable data: ``("ok", value)``, ``("error", ...)`` or ``("bug", ...)``."""
    try:
        return "ok", fn(*args, **(kwargs or {}))
    except LgmctsError as exc:
        return "error", type(exc).__name__, exc.message, exc.remedy, error_detail(exc)
    except Exception as exc:  # noqa: BLE001 - reported to the client as an internal error
        return "bug", f"{type(exc).__name__}: {exc}", traceback.format_exc()


def error_detail(exc: LgmctsError) -> dict:
    """Extra JSON-ready attributes of a typed error (e.g. a ParseError's readings), for the answer's ``detail``."""
    out = {}
    for key, value in vars(exc).items():
        if key in ("message", "remedy", "type_name") or key.startswith("_"):
            continue
        try:
            json.dumps(value)
        except (TypeError, ValueError):
            continue
        out[key] = value
    return out


def _rebuild(name: str, message: str, remedy: str, detail: dict) -> LgmctsError:
    cls = getattr(errors_module, name, None)
    if not (isinstance(cls, type) and issubclass(cls, LgmctsError)):
        cls = LgmctsError
    exc = cls(message, remedy=remedy)
    exc.type_name = name  # the original class name, also for classes this process does not know
    exc.detail = detail
    return exc


class Lane:
    """One bounded executor. ``await lane.run(fn, *args, timeout_s=..., **kwargs)`` returns ``fn``'s value."""

    def __init__(self, name: str, make_executor, *, slots: int, capacity: int) -> None:
        self.name, self._make, self.slots, self.capacity = name, make_executor, slots, capacity
        self._executor: Executor = make_executor()
        self._lock = threading.Lock()
        self.in_flight = 0
        self.completed = 0

    def _release(self, _future) -> None:
        with self._lock:
            self.in_flight -= 1
            self.completed += 1

    async def run(self, fn, *args, timeout_s: float, **kwargs):
        with self._lock:
            if self.in_flight >= self.capacity:
                raise ServiceBusy(f"{self.in_flight} jobs are running or waiting in the {self.name} lane "
                                  f"(capacity {self.capacity}).")
            self.in_flight += 1
        try:
            future = self._executor.submit(_call, fn, args, kwargs)
        except (BrokenProcessPool, RuntimeError):
            self._executor = self._make()  # a worker died: start a fresh pool for the next jobs
            future = self._executor.submit(_call, fn, args, kwargs)
        future.add_done_callback(self._release)
        try:
            outcome = await asyncio.wait_for(asyncio.shield(asyncio.wrap_future(future)), timeout_s)
        except asyncio.TimeoutError:
            raise ServiceTimeout(f"the job ran longer than {timeout_s:.0f} s.") from None
        except BrokenProcessPool:
            self._executor = self._make()
            raise JobFailed("a worker process died while running the job.") from None
        if outcome[0] == "ok":
            return outcome[1]
        if outcome[0] == "error":
            raise _rebuild(*outcome[1:])
        raise JobFailed(outcome[1])

    def shutdown(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)


def process_lane(*, workers: int, max_queued: int, initializer=None) -> Lane:
    """``workers`` spawned processes, each running ``initializer`` once."""
    ctx = multiprocessing.get_context("spawn")
    return Lane("planning", lambda: ProcessPoolExecutor(workers, mp_context=ctx, initializer=initializer),
                slots=workers, capacity=workers + max_queued)


def thread_lane(*, threads: int, max_queued: int) -> Lane:
    return Lane("language", lambda: ThreadPoolExecutor(threads, thread_name_prefix="lgmcts-lang"),
                slots=threads, capacity=threads + max_queued)
