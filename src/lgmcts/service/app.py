"""The HTTP API and the viewer page: :func:`create_app` builds the FastAPI application.

Every route translates HTTP to one job of :mod:`lgmcts.service.jobs` and back, and adds
nothing else: the documents in and out are the project's formats; typed errors become
HTTP 422 with the command line's message and remedy (``{"error": "SceneError", "message":
..., "remedy": ...}``, plus ``"detail"`` with the error's other fields when it has any); an
unsolved plan is an answer (200), not an error.

Adding an endpoint is a request model in :mod:`~lgmcts.service.models`, a job in
:mod:`~lgmcts.service.jobs`, and a route here of a few lines, e.g.::

    @app.post("/v1/perceive", tags=["perception"])
    async def perceive(req: PerceiveRequest):
        return await svc.planning.run(jobs.perceive_job, req.camera, timeout_s=svc.hard_s)

Status codes: 200 answers; 401 missing or wrong token; 404 unknown example or file; 413 body
too large; 422 bad input; 500 a bug; 502 the LLM endpoint failed; 503 busy (retry later);
504 a job overran its hard deadline.
"""

from __future__ import annotations

import asyncio
import atexit
import dataclasses
import hmac
import json
import re
import secrets
import shutil
import tempfile
import threading
import time
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path

from fastapi import FastAPI
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles

from lgmcts import __version__
from lgmcts.errors import ExecutionError, GoalError, LgmctsError
from lgmcts.service import jobs
from lgmcts.service.config import ServiceConfig
from lgmcts.service.models import (
    ExecuteRequest,
    ExportRequest,
    ParseRequest,
    PerceiveRequest,
    PlanRequest,
    PriorRequest,
    ValidateRequest,
)
from lgmcts.service.pool import JobFailed, ServiceBusy, ServiceTimeout, error_detail, process_lane, thread_lane

STATIC = resources.files("lgmcts.service") / "static"
RUN_ID = re.compile(r"^[0-9a-f]{16}$")
RUN_FILES = {"start.png": "image/png", "end.png": "image/png", "execution.mp4": "video/mp4",
             "execution.gif": "image/gif"}
_STATUS = {"LLMError": 502, "MissingDependencyError": 503}  # typed errors that are not the client's input


def error_body(kind: str, message: str, remedy: str = "") -> dict:
    return {"error": kind, "message": message, "remedy": remedy}


def _json_error(status: int, kind: str, message: str, remedy: str = "", headers=None) -> JSONResponse:
    return JSONResponse(error_body(kind, message, remedy), status_code=status, headers=headers)


class _State:
    """What one running service holds: its config, the two lanes, the warm parser, the run directory."""

    def __init__(self, config: ServiceConfig) -> None:
        self.config = config
        self.hard_s = config.time_limit_s + config.hard_grace_s
        self.started = time.time()
        self.runs_root = Path(tempfile.mkdtemp(prefix="lgmcts-serve-"))
        # removed at close, and again at exit: a job cut at its hard deadline may still write there until
        # its worker finishes (the executor's workers are joined before atexit handlers run)
        atexit.register(shutil.rmtree, self.runs_root, ignore_errors=True)
        self.planning = process_lane(workers=config.workers, max_queued=config.max_queued,
                                     initializer=jobs.warm_worker if config.warm else None)
        self.language = thread_lane(threads=2, max_queued=config.max_queued)
        self.parser = None
        self.parser_ready = threading.Event()
        self.workers_ready = False
        self._runs_lock = threading.Lock()

    def warm(self) -> None:
        """Load the language model in this process (the offline parser answers exact keys meanwhile)."""
        # deferred: loaded in the thread that warms the language model
        from lgmcts.language.offline import OfflineParser

        self.parser = OfflineParser()
        try:
            if self.config.warm:
                self.parser = jobs.warm_parser()
        finally:
            self.parser_ready.set()

    def new_run_dir(self) -> tuple[str, Path]:
        run_id = secrets.token_hex(8)
        path = self.runs_root / run_id
        path.mkdir()
        with self._runs_lock:
            runs = sorted((p for p in self.runs_root.iterdir() if p.is_dir()), key=lambda p: p.stat().st_mtime)
            for old in runs[:-self.config.keep_runs]:
                shutil.rmtree(old, ignore_errors=True)
        return run_id, path

    def close(self) -> None:
        self.planning.shutdown()
        self.language.shutdown()
        shutil.rmtree(self.runs_root, ignore_errors=True)


class _Guard:
    """ASGI middleware: the bearer token on ``/v1`` and the body-size limit on every request."""

    def __init__(self, app, *, token: str | None, max_body_bytes: int) -> None:
        self.app, self.max_body = app, max_body_bytes
        self.token = token.encode() if token else None

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        if self.token is not None and scope["path"].startswith("/v1/"):
            given = dict(scope["headers"]).get(b"authorization", b"")
            scheme, _, value = given.partition(b" ")
            if scheme.lower() != b"bearer" or not hmac.compare_digest(value.strip(), self.token):
                what = "no bearer token" if not given else "a wrong bearer token"
                resp = _json_error(401, "AuthError", f"this service needs a token; the request had {what}.",
                                   "Send the header 'Authorization: Bearer <token>' with the token from the "
                                   "server's --token-file.", headers={"WWW-Authenticate": "Bearer"})
                return await resp(scope, receive, send)
        length = dict(scope["headers"]).get(b"content-length")
        if length is not None and length.isdigit() and int(length) > self.max_body:
            return await self._too_large(scope, receive, send, int(length))
        chunks, size = [], 0
        more = scope["method"] not in ("GET", "HEAD", "OPTIONS")
        while more:
            message = await receive()
            if message["type"] == "http.disconnect":
                return
            chunk = message.get("body", b"")
            size += len(chunk)
            if size > self.max_body:
                return await self._too_large(scope, receive, send, size)
            chunks.append(chunk)
            more = message.get("more_body", False)
        body = b"".join(chunks)
        sent = False

        async def replay():
            nonlocal sent
            if not sent:
                sent = True
                return {"type": "http.request", "body": body, "more_body": False}
            return await receive()

        return await self.app(scope, replay, send)

    async def _too_large(self, scope, receive, send, size: int):
        resp = _json_error(413, "RequestTooLarge",
                           f"the request body has {size} bytes or more; this service accepts at most {self.max_body}.",
                           "Send a smaller document, or start the service with a larger --max-body-mb.",
                           headers={"Connection": "close"})
        return await resp(scope, receive, send)


def _field(loc) -> str:
    parts = [str(p) for p in loc if p != "body"]
    return ".".join(parts) or "body"


def create_app(config: ServiceConfig | None = None) -> FastAPI:
    """The FastAPI application of ``lgmcts serve`` (run it with uvicorn).

    The language model is loaded in a background thread at start-up and the planning
    workers are started and warmed; ``GET /v1/health`` says ``"ready": true`` once both are.
    """
    config = config or ServiceConfig()
    svc = _State(config)

    @asynccontextmanager
    async def lifespan(_app):
        threading.Thread(target=svc.warm, name="lgmcts-warm", daemon=True).start()
        warmups = [asyncio.ensure_future(svc.planning.run(int, "0", timeout_s=svc.hard_s * 4))
                   for _ in range(config.workers)]

        async def mark_ready():
            await asyncio.gather(*warmups, return_exceptions=True)
            svc.workers_ready = True

        ready_task = asyncio.ensure_future(mark_ready())
        try:
            yield
        finally:
            ready_task.cancel()
            svc.close()

    app = FastAPI(title="lgmcts", version=__version__, lifespan=lifespan,
                  description="Language-guided rearrangement planning: parse, plan, validate, execute. "
                              "Documents are the lgmcts JSON formats (lgmcts.scene/1, lgmcts.goal/1, "
                              "lgmcts.plan/1, lgmcts.execution/1). Errors: "
                              '{"error": TYPE, "message": ..., "remedy": ...}.')
    app.state.service = svc
    app.add_middleware(_Guard, token=config.token, max_body_bytes=config.max_body_bytes)

    @app.exception_handler(LgmctsError)
    async def _typed(_req, exc: LgmctsError):
        kind = getattr(exc, "type_name", type(exc).__name__)
        body = error_body(kind, exc.message, exc.remedy)
        detail = getattr(exc, "detail", None)
        if detail is None:
            detail = error_detail(exc)
        if detail:
            body["detail"] = detail  # extra fields of the error, e.g. the readings of an ambiguous instruction
        return JSONResponse(body, status_code=_STATUS.get(kind, 422))

    @app.exception_handler(RequestValidationError)
    async def _malformed(_req, exc: RequestValidationError):
        err = exc.errors()[0]
        if err.get("type") == "json_invalid":
            return _json_error(422, "RequestError", f"the request body is not valid JSON ({err.get('msg')}).",
                               "Send a JSON object; /docs shows the request formats.")
        return _json_error(422, "RequestError", f"field '{_field(err.get('loc', ()))}': {err.get('msg')}.",
                           "See /docs for the request formats.")

    @app.exception_handler(ServiceBusy)
    async def _busy(_req, exc):
        return _json_error(503, "ServiceBusy", f"the service is busy: {exc}", "Retry in a few seconds.",
                           headers={"Retry-After": "2"})

    @app.exception_handler(ServiceTimeout)
    async def _timeout(_req, exc):
        return _json_error(504, "ServiceTimeout", f"the request timed out: {exc}",
                           "Send a smaller problem (fewer objects, a shorter plan), or a smaller time_limit.")

    @app.exception_handler(JobFailed)
    async def _bug(_req, exc):
        return _json_error(500, "InternalError", f"internal error: {exc}",
                           "This is a bug in lgmcts; report it with the request that caused it.")

    async def parser():
        if not svc.parser_ready.is_set():
            await asyncio.get_running_loop().run_in_executor(None, svc.parser_ready.wait, svc.hard_s)
        return svc.parser

    async def parse_goals(scene_doc, instruction, llm) -> dict:
        return await svc.language.run(jobs.parse_job, jobs.parser_for(llm, await parser()), scene_doc,
                                      instruction, max_objects=config.max_objects, timeout_s=svc.hard_s)

    # -- pages ---------------------------------------------------------------------------------
    @app.get("/", include_in_schema=False)
    async def index():
        return HTMLResponse((STATIC / "index.html").read_text(encoding="utf-8"))

    app.mount("/static", StaticFiles(directory=str(STATIC)), name="static")

    # -- API -----------------------------------------------------------------------------------
    @app.get("/v1/health", tags=["service"])
    async def health():
        """Liveness and load; ``ready`` once the language model and the planning workers are warm."""
        ready = svc.parser_ready.is_set() and svc.workers_ready
        return {"status": "ok", "ready": ready, "version": __version__,
                "uptime_s": round(time.time() - svc.started, 3),
                "model": "warm" if svc.parser_ready.is_set() else "loading",
                "workers": config.workers,
                "planning": {"in_flight": svc.planning.in_flight, "capacity": svc.planning.capacity},
                "limits": {"max_body_bytes": config.max_body_bytes, "max_objects": config.max_objects,
                           "max_plan_actions": config.max_plan_actions, "time_limit_s": config.time_limit_s}}

    @app.post("/v1/parse", tags=["language"])
    async def parse(req: ParseRequest):
        """Instruction to goals: ``{"goals": lgmcts.goal/1, "evidence": [...], "backend", "notes",
        "explanation"}``; or a 422 ParseError naming the words it could not place."""
        return JSONResponse(await parse_goals(req.scene, req.instruction, req.llm))

    @app.post("/v1/plan", tags=["planning"])
    async def plan(req: PlanRequest):
        """The ``lgmcts.plan/1`` document exactly as ``lgmcts plan --json`` prints it (status solved,
        unsolved with the best partial plan, or infeasible). Header ``X-Lgmcts-Message``: why."""
        # deferred: keeps the planner out of the server process until a plan request
        from lgmcts.cli.plan import check_goal_source, planner_config

        o = req.options
        check_goal_source(has_goal=req.goal is not None, instruction=req.instruction)
        cfg = planner_config(max_iter=o.max_iter, samples=o.samples, time_limit=o.time_limit, refine=o.refine)
        cap = min(o.time_limit or config.time_limit_s, config.time_limit_s)
        cfg = dataclasses.replace(cfg, time_budget_s=cap, refine_time_s=min(cfg.refine_time_s or cap, cap))
        goal = req.goal
        if goal is None:
            jobs.scene_of(req.scene, max_objects=config.max_objects)
            goal = (await parse_goals(req.scene, req.instruction, req.llm))["goals"]
        doc, message = await svc.planning.run(jobs.plan_job, req.scene, goal, cfg, o.seed,
                                              max_objects=config.max_objects, timeout_s=svc.hard_s)
        return JSONResponse(doc, headers={"X-Lgmcts-Message": message.encode("ascii", "replace").decode()})

    @app.post("/v1/validate", tags=["planning"])
    async def validate(req: ValidateRequest):
        """``{"ok", "action", "message"}`` as ``lgmcts validate --json`` prints it."""
        return JSONResponse(await svc.planning.run(jobs.validate_job, req.scene, req.goal, req.plan,
                                                   max_objects=config.max_objects,
                                                   max_actions=config.max_plan_actions, timeout_s=svc.hard_s))

    @app.post("/v1/execute", tags=["physics"])
    async def execute(req: ExecuteRequest):
        """The ``lgmcts.execution/1`` document; ``pictures`` and ``video`` are URLs on this service."""
        if req.video is not None and req.video not in jobs.VIDEO_KINDS:
            raise ExecutionError(f"cannot make a video of kind {req.video!r}: unknown file type.",
                                 remedy='Give "video": "mp4" or "gif" (or null for none).')
        run_id, run_dir = svc.new_run_dir()
        doc = await svc.planning.run(jobs.execute_job, req.scene, req.plan, req.goal, mode=req.mode, seed=req.seed,
                                     place_noise_m=req.place_noise_m, video=req.video, run_dir=str(run_dir),
                                     max_objects=config.max_objects, max_actions=config.max_plan_actions,
                                     timeout_s=svc.hard_s)
        doc["pictures"] = [f"/v1/files/{run_id}/{Path(p).name}" for p in doc["pictures"]]
        doc["video"] = f"/v1/files/{run_id}/{Path(doc['video']).name}" if doc.get("video") else None
        return JSONResponse(doc)

    @app.post("/v1/export", tags=["robot"])
    async def export(req: ExportRequest):
        """The arm's waypoints of every action, as ``lgmcts export`` writes them: the
        ``lgmcts.robot-plan/1`` document, or ``{"format": "urscript", "program": ...}``."""
        return JSONResponse(await svc.planning.run(jobs.export_job, req.scene, req.plan, robot=req.robot,
                                                   robot_base=req.robot_base, fmt=req.format,
                                                   max_objects=config.max_objects,
                                                   max_actions=config.max_plan_actions, timeout_s=svc.hard_s))

    @app.post("/v1/perceive", tags=["perception"])
    async def perceive(req: PerceiveRequest):
        """An RGB-D frame to a scene, as ``lgmcts perceive --json``: ``{"scene": lgmcts.scene/1,
        "objects", "plane", "warnings", "time_s"}``; images travel base64-encoded."""
        return JSONResponse(await svc.planning.run(jobs.perceive_job, req.rgb, req.depth, req.camera,
                                                   depth_format=req.depth_format, masks_b64=req.masks,
                                                   labels=req.labels, workspace=req.workspace, seed=req.seed,
                                                   timeout_s=svc.hard_s))

    @app.post("/v1/prior", tags=["planning"])
    async def prior(req: PriorRequest):
        """The prior, f_free and their product for a goal's next member: JSON arrays (``format``
        ``data``) or the PNG of ``lgmcts show-prior`` (``png``)."""
        if req.format not in ("data", "png"):
            raise GoalError(f"format {req.format!r} is unknown.", remedy='Give "format": "data" or "png".')
        kw = dict(index=req.index, placed=req.placed, seed=req.seed, max_objects=config.max_objects,
                  timeout_s=svc.hard_s)
        if req.format == "png":
            return Response(await svc.planning.run(jobs.prior_png_job, req.scene, req.goal, **kw),
                            media_type="image/png")
        return JSONResponse(await svc.planning.run(jobs.prior_job, req.scene, req.goal, **kw))

    @app.get("/v1/files/{run_id}/{name}", tags=["physics"])
    async def files(run_id: str, name: str):
        """A picture or video of an execution run of this process (URLs come from /v1/execute)."""
        path = svc.runs_root / run_id / name
        if not RUN_ID.match(run_id) or name not in RUN_FILES or not path.is_file():
            return _json_error(404, "NotFound", f"no file {name!r} for run {run_id!r}.",
                               "Use a URL from a /v1/execute answer of this server; old runs are deleted.")
        return FileResponse(path, media_type=RUN_FILES[name])

    examples = _examples()

    @app.get("/v1/examples", tags=["viewer"])
    async def example_list():
        """The bundled example scenes: ``[{"name", "objects", "instruction"}]``."""
        return [{"name": k, "objects": len(v["scene"]["objects"]), "instruction": v.get("instruction", "")}
                for k, v in examples.items()]

    @app.get("/v1/examples/{name}", tags=["viewer"])
    async def example(name: str):
        """One bundled example: ``{"scene": lgmcts.scene/1, "instruction": ...}``."""
        if name not in examples:
            return _json_error(404, "NotFound", f"no example named {name!r}.",
                               f"Use one of {sorted(examples)}.")
        return examples[name]

    return app


def _examples() -> dict:
    """Example scenes shipped in the package, by file stem."""
    out = {}
    for f in sorted((STATIC / "examples").iterdir(), key=lambda f: f.name):
        if f.name.endswith(".json"):
            out[f.name[:-5]] = json.loads(f.read_text(encoding="utf-8"))
    return out
