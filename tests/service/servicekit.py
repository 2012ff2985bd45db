"""Test kit of the service tests: the real server on loopback, started two ways.

* :func:`start_cli_server`: ``lgmcts serve`` as a subprocess (the command users run), with
  the models warm, waited for until ``/v1/health`` says ready.
* :class:`ThreadServer`: uvicorn in a thread of the test process, for apps built with small
  limits (:class:`lgmcts.service.ServiceConfig`).

Both bind 127.0.0.1 on a free port; nothing leaves the machine.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "src" / "lgmcts" / "service" / "static" / "examples"
READY_TIMEOUT_S = 180.0  # s: model load and worker warm-up on a loaded 2-core machine


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def example(name: str) -> dict:
    return json.loads((EXAMPLES / f"{name}.json").read_text())


def wait_ready(url: str, *, headers=None, proc=None, timeout_s: float = READY_TIMEOUT_S) -> dict:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        if proc is not None and proc.poll() is not None:
            raise RuntimeError(f"server exited with {proc.returncode}: {proc.stdout.read() if proc.stdout else ''}")
        try:
            r = httpx.get(url + "/v1/health", headers=headers, timeout=2.0)
            if r.status_code == 200 and r.json().get("ready"):
                return r.json()
        except httpx.HTTPError:
            pass
        time.sleep(0.25)
    raise RuntimeError(f"server at {url} not ready after {timeout_s} s")


class CliServer:
    def __init__(self, args: list[str], *, token: str | None, log_path: Path) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.token = token
        env = {**os.environ, "PYTHONPATH": str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", "")}
        self.log = open(log_path, "w")
        self.proc = subprocess.Popen([sys.executable, "-m", "lgmcts.cli", "serve", "--port", str(self.port), *args],
                                     stdout=self.log, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
        self.headers = {"Authorization": f"Bearer {token}"} if token else {}
        try:
            self.health = wait_ready(self.url, headers=self.headers, proc=self.proc)
        except Exception:
            self.close()
            raise

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


class ThreadServer:
    """uvicorn serving ``app`` on 127.0.0.1 from a thread of this process."""

    def __init__(self, app, *, wait_for_ready: bool = True) -> None:
        import uvicorn

        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="warning",
                                                    timeout_graceful_shutdown=2))
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        if wait_for_ready:
            wait_ready(self.url)

    def close(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=20)


def grid_scene(rows: int = 4, cols: int = 6) -> dict:
    """``rows x cols`` blocks on a regular grid (24 by default): three lines of 8 take the planner seconds."""
    colors = ["red", "blue", "green", "yellow"]
    objs = [{"id": k, "name": "block", "color": colors[k % 4], "shape": {"type": "box", "size": [0.045, 0.045, 0.045]},
             "pose": [0.35 + 0.1 * (k // cols), -0.3 + 0.12 * (k % cols), 0.0]} for k in range(rows * cols)]
    return {"format": "lgmcts.scene/1", "workspace": {"x": [0.3, 0.7], "y": [-0.4, 0.4]}, "objects": objs}


def three_lines_goal() -> dict:
    """Three lines of 8 on :func:`grid_scene`: unsolved after several seconds of search."""
    return {"format": "lgmcts.goal/1", "goals": [{"pattern": "line", "objects": list(range(8 * k, 8 * k + 8))}
                                                 for k in range(3)]}
