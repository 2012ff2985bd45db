"""The service's knobs and limits: one frozen value, keyword-only, units in the names.

>>> ServiceConfig().host
'127.0.0.1'
>>> ServiceConfig(workers=0)
Traceback (most recent call last):
...
ValueError: workers must be >= 1, got 0
"""

from __future__ import annotations

import os
from dataclasses import dataclass

DEFAULT_HOST = "127.0.0.1"  # loopback only: exposing the service is an explicit choice
DEFAULT_PORT = 8765
MAX_BODY_BYTES = 2 * 1024 * 1024  # bytes of one request body
MAX_OBJECTS = 64  # objects in one scene
MAX_PLAN_ACTIONS = 200  # actions in a plan sent to /v1/validate or /v1/execute
REQUEST_TIME_LIMIT_S = 60.0  # s: a search is cut here and answers with its best partial plan
HARD_TIME_GRACE_S = 30.0  # s past the limit after which a request is answered 504 (a job that overran)
MAX_QUEUED = 64  # jobs waiting for a worker before new ones are refused with 503
KEEP_RUNS = 32  # execution runs whose pictures and video stay downloadable


def default_workers() -> int:
    """One planning process per core, at most 4."""
    return max(1, min(4, os.cpu_count() or 1))


@dataclass(frozen=True, kw_only=True)
class ServiceConfig:
    """How ``lgmcts serve`` runs.

    Attributes:
        host, port: where to listen (default loopback 127.0.0.1:8765).
        workers: planning processes (plan, execute and prior jobs run there, off the event loop).
        token: when set, every ``/v1`` request needs ``Authorization: Bearer <token>``.
        max_body_bytes: largest request body (HTTP 413 above it).
        max_objects: largest scene (HTTP 422 above it).
        max_plan_actions: longest plan accepted by validate and execute.
        time_limit_s: per-request wall-clock limit; a search stops at it (or at the client's
            smaller ``time_limit``) and answers with its best partial plan.
        hard_grace_s: a job still running ``time_limit_s + hard_grace_s`` after it started is
            answered 504 (its worker finishes it in the background).
        max_queued: jobs waiting for a worker before new ones get HTTP 503.
        keep_runs: execution runs whose files stay downloadable (oldest deleted first).
        warm: load the language model at start-up (tests of other parts may skip it).
    """

    host: str = DEFAULT_HOST
    port: int = DEFAULT_PORT
    workers: int = 1
    token: str | None = None
    max_body_bytes: int = MAX_BODY_BYTES
    max_objects: int = MAX_OBJECTS
    max_plan_actions: int = MAX_PLAN_ACTIONS
    time_limit_s: float = REQUEST_TIME_LIMIT_S
    hard_grace_s: float = HARD_TIME_GRACE_S
    max_queued: int = MAX_QUEUED
    keep_runs: int = KEEP_RUNS
    warm: bool = True

    def __post_init__(self) -> None:
        if self.workers < 1:
            raise ValueError(f"workers must be >= 1, got {self.workers}")
        if not self.time_limit_s > 0:
            raise ValueError(f"time_limit_s must be > 0, got {self.time_limit_s}")
        for name in ("max_body_bytes", "max_objects", "max_plan_actions", "keep_runs"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.max_queued < 0:
            raise ValueError(f"max_queued must be >= 0, got {self.max_queued}")
        if self.token is not None and not self.token:
            raise ValueError("token must not be empty")
