"""A Python client of ``lgmcts serve``, with the library's function names.

>>> from lgmcts.client import Client
>>> c = Client("http://127.0.0.1:8765")  # doctest: +SKIP
>>> goals = c.parse("put the red blocks in a line", scene)["goals"]  # doctest: +SKIP
>>> plan = c.plan(scene, goals, seed=0)  # doctest: +SKIP
>>> c.validate(scene, goals, plan)["ok"], c.execute(scene, plan, goals=goals, mode="fast")["success"]  # doctest: +SKIP
(True, True)

Arguments are library values (:class:`~lgmcts.scene.Scene`, :class:`~lgmcts.goals.GoalSet`,
:class:`~lgmcts.planner.Plan`) or their JSON documents; answers are the service's JSON
documents (``lgmcts.goal/1`` with evidence, ``lgmcts.plan/1``, the validation report,
``lgmcts.execution/1``). Errors are typed: the service's bad-input answers raise the same
class the library would (``SceneError``, ``GoalError``, ``ParseError``, ...) with its
message and remedy; the service's own conditions raise a :class:`ServiceError` subclass.
"""

from __future__ import annotations

import base64
from typing import Any

import lgmcts.errors as _errors
from lgmcts.errors import LgmctsError

DEFAULT_TIMEOUT_S = 120.0  # s: a plan request is cut by the server's own limit well before this


class ServiceError(LgmctsError):
    """The service refused or failed a request for a reason of its own. ``status`` is the HTTP status."""

    status: int = 0


class AuthError(ServiceError):
    """401: the token is missing or wrong."""


class RequestTooLargeError(ServiceError):
    """413: the request body is over the service's limit."""


class RequestError(ServiceError):
    """422: the request envelope is malformed (unknown or missing fields, not JSON)."""


class ServiceBusyError(ServiceError):
    """503: every worker is busy and the queue is full; retry later."""


class ServiceTimeoutError(ServiceError):
    """504: the job overran its hard deadline."""


class ServiceUnavailableError(ServiceError):
    """The service cannot be reached (not running, wrong URL, connection refused)."""


class InternalServiceError(ServiceError):
    """500: a bug in the service or the library."""


_SERVICE_ERRORS = {"AuthError": AuthError, "RequestTooLarge": RequestTooLargeError, "RequestError": RequestError,
                   "ServiceBusy": ServiceBusyError, "ServiceTimeout": ServiceTimeoutError,
                   "InternalError": InternalServiceError}


def _doc(value, kind: str):
    """A JSON document from a library value or a document."""
    if value is None or isinstance(value, dict):
        return value
    if kind == "scene":
        from lgmcts.scene import scene_to_dict  # deferred: the client imports only the converters a call needs

        return scene_to_dict(value)
    if kind == "goal":
        from lgmcts.goals import goals_to_dict  # deferred: as above

        return goals_to_dict(value.goals if hasattr(value, "evidence") else value)  # a ParseResult, or a GoalSet
    from lgmcts.planner import plan_to_dict  # deferred: as above

    return plan_to_dict(getattr(value, "plan", value))


class Client:
    """Talk to ``lgmcts serve`` at ``url`` (e.g. ``http://127.0.0.1:8765``).

    Args:
        url: the service root.
        token: the bearer token, when the service was started with ``--token-file``.
        timeout_s: per-request timeout of the HTTP connection (s).
    """

    def __init__(self, url: str, token: str | None = None, *, timeout_s: float = DEFAULT_TIMEOUT_S) -> None:
        import httpx  # deferred: importing lgmcts.client needs no HTTP stack

        headers = {"Authorization": f"Bearer {token}"} if token else {}
        self.url = url.rstrip("/")
        self._http = httpx.Client(base_url=self.url, headers=headers, timeout=timeout_s)

    def close(self) -> None:
        self._http.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- the library's names -------------------------------------------------------------------
    def parse(self, instruction: str, scene, *, llm: str | None = None) -> dict:
        """``{"goals": lgmcts.goal/1, "evidence": [...], "backend", "notes", "explanation"}`` (arguments as
        :func:`lgmcts.parse`)."""
        return self._post("/v1/parse", {"scene": _doc(scene, "scene"), "instruction": instruction, "llm": llm})

    def plan(self, scene, goals=None, *, instruction: str | None = None, llm: str | None = None, seed: int = 0,
             max_iter: int | None = None, samples: int | None = None, time_limit: float | None = None,
             refine: bool = False) -> dict:
        """The ``lgmcts.plan/1`` document (status solved, unsolved or infeasible)."""
        options = {"seed": seed, "max_iter": max_iter, "samples": samples, "time_limit": time_limit, "refine": refine}
        return self._post("/v1/plan", {"scene": _doc(scene, "scene"), "goal": _doc(goals, "goal"),
                                       "instruction": instruction, "llm": llm, "options": options})

    def validate(self, scene, goals, plan) -> dict:
        """``{"ok", "action", "message"}`` (as ``lgmcts validate --json``)."""
        return self._post("/v1/validate", {"scene": _doc(scene, "scene"), "goal": _doc(goals, "goal"),
                                           "plan": _doc(plan, "plan")})

    def execute(self, scene, plan, *, goals=None, mode: str = "gripper", seed: int = 0, place_noise_m: float = 0.0,
                video: str | None = None) -> dict:
        """The ``lgmcts.execution/1`` document; ``pictures``/``video`` are URLs (see :meth:`download`)."""
        return self._post("/v1/execute", {"scene": _doc(scene, "scene"), "plan": _doc(plan, "plan"),
                                          "goal": _doc(goals, "goal"), "mode": mode, "seed": seed,
                                          "place_noise_m": place_noise_m, "video": video})

    def prior(self, scene, goals, *, index: int = 0, placed: int | None = None, seed: int = 0) -> dict:
        """The prior, f_free and product arrays of goal ``index``'s next member."""
        return self._post("/v1/prior", {"scene": _doc(scene, "scene"), "goal": _doc(goals, "goal"), "index": index,
                                        "placed": placed, "seed": seed})

    def export(self, scene, plan, *, robot: str = "ur5e", robot_base: str | None = None,
               format: str = "json") -> dict:  # noqa: A002 - the CLI's flag name
        """The arm's waypoints (``lgmcts.robot-plan/1``), or ``{"format": "urscript", "program": ...}``."""
        return self._post("/v1/export", {"scene": _doc(scene, "scene"), "plan": _doc(plan, "plan"), "robot": robot,
                                         "robot_base": robot_base, "format": format})

    def perceive(self, rgb: bytes, depth: bytes, *, depth_format: str = "npy", camera=None, masks: bytes | None = None,
                 labels: dict | None = None, workspace=None, seed: int = 0) -> dict:
        """An RGB-D frame to a scene: ``rgb``/``depth``/``masks`` are the bytes of the image files (PNG or
        JPEG; .npy metres or 16-bit PNG; PNG); ``camera`` a ``lgmcts.camera/1`` document or a CameraSpec."""
        if camera is not None and not isinstance(camera, dict):
            from lgmcts.perception.camera import camera_to_dict  # deferred: lgmcts.perception imports MuJoCo

            camera = camera_to_dict(camera)

        def b64(data):
            return base64.b64encode(data).decode("ascii") if data is not None else None

        return self._post("/v1/perceive", {"rgb": b64(rgb), "depth": b64(depth), "depth_format": depth_format,
                                           "camera": camera, "masks": b64(masks), "labels": labels,
                                           "workspace": list(workspace) if workspace is not None else None,
                                           "seed": seed})

    validate_plan = validate  # the library's names of the same calls
    execute_plan = execute

    def health(self) -> dict:
        return self._request("GET", "/v1/health").json()

    def download(self, url: str) -> bytes:
        """The bytes of a picture or video URL from :meth:`execute`."""
        return self._request("GET", url).content

    # -- transport -----------------------------------------------------------------------------
    def _post(self, path: str, body: dict) -> Any:
        return self._request("POST", path, json=body).json()

    def _request(self, method: str, path: str, **kw):
        import httpx  # deferred: importing lgmcts.client needs no HTTP stack

        try:
            resp = self._http.request(method, path, **kw)
        except httpx.TimeoutException as exc:
            raise ServiceTimeoutError(f"no answer from {self.url}{path} in time ({exc}).",
                                      remedy="Give a larger timeout_s, or a smaller problem.") from None
        except httpx.HTTPError as exc:
            raise ServiceUnavailableError(f"cannot reach the lgmcts service at {self.url} ({exc}).",
                                          remedy="Start it with `lgmcts serve`, or check the URL.") from None
        if resp.status_code < 400:
            return resp
        raise _error_of(resp)


def _error_of(resp) -> LgmctsError:
    try:
        body = resp.json()
        kind, message, remedy, detail = body["error"], body["message"], body.get("remedy", ""), body.get("detail", {})
    except (ValueError, KeyError, TypeError):
        kind, message, remedy, detail = "", f"HTTP {resp.status_code}: {resp.text[:200]}", "", {}
    cls = _SERVICE_ERRORS.get(kind) or getattr(_errors, kind, None)
    if not (isinstance(cls, type) and issubclass(cls, LgmctsError)):
        cls = ServiceError
    exc = cls(message, remedy=remedy)
    exc.status = resp.status_code
    exc.detail = detail if isinstance(detail, dict) else {}
    for key, value in exc.detail.items():  # e.g. a ParseError's readings, as the library's error has them
        if not hasattr(exc, key):
            setattr(exc, key, value)
    return exc
