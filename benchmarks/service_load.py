"""Load on ``lgmcts serve`` over loopback: concurrent plan requests, and warm parse latency.

    .venv/bin/python benchmarks/service_load.py [--requests 200] [--clients 20] [--workers 2]
                                                [--parses 100] [--url http://127.0.0.1:PORT --token T]

Without ``--url`` it starts ``lgmcts serve`` on 127.0.0.1 (a free port) and stops it at the end.
Tasks: the first elgr-v1 tasks with exactly 10 objects (ground-truth goals, seed 0), cycled.
``--clients`` threads, each with its own HTTP connection, send ``--requests`` POST /v1/plan in
total; then ``--parses`` sequential POST /v1/parse of the tasks' instructions (model warm).
Prints text and one JSON line (fixed names, times in ms): ``plan_p50_ms``, ``plan_p95_ms``,
``plan_max_ms``, ``plan_rps``, ``plan_errors``, ``plan_statuses``, ``parse_p50_ms``,
``parse_p95_ms``, ``parse_errors``. Every request goes to 127.0.0.1 only and the loops are bounded.

Targets (issue #16): no error; a warm parse request under 20 ms.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import threading
import time
from collections import Counter
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "service"))
from servicekit import free_port, wait_ready  # noqa: E402


def tasks(n_objects: int = 10, count: int = 20):
    from lgmcts.bench.registry import get_suite
    from lgmcts.goals import goals_to_dict
    from lgmcts.scene import scene_to_dict

    suite, out, i = get_suite("elgr-v1"), [], 0
    while len(out) < count and i < suite.size:
        t = suite.generate(i)
        if len(t.scene.objects) == n_objects:
            out.append({"scene": scene_to_dict(t.scene), "goal": goals_to_dict(t.goals), "instruction": t.instruction})
        i += 1
    return out


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=200)
    ap.add_argument("--clients", type=int, default=20)
    ap.add_argument("--workers", type=int, default=2, help="planning workers of the started server")
    ap.add_argument("--parses", type=int, default=100)
    ap.add_argument("--url", help="use a running service instead of starting one")
    ap.add_argument("--token", help="its bearer token")
    args = ap.parse_args()

    proc = None
    url, headers = args.url, ({"Authorization": f"Bearer {args.token}"} if args.token else {})
    if url is None:
        port = free_port()
        url = f"http://127.0.0.1:{port}"
        env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
        proc = subprocess.Popen([sys.executable, "-m", "lgmcts.cli", "serve", "--port", str(port), "--workers",
                                 str(args.workers)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        t0 = time.perf_counter()
        wait_ready(url, headers=headers, proc=proc)
        ready_s = time.perf_counter() - t0
        work = tasks()
        jobs = list(range(args.requests))
        lock = threading.Lock()
        lat, statuses, errors = [], Counter(), []

        def client():
            with httpx.Client(base_url=url, headers=headers, timeout=300) as http:
                while True:
                    with lock:
                        if not jobs:
                            return
                        k = jobs.pop()
                    task = work[k % len(work)]
                    t = time.perf_counter()
                    try:
                        r = http.post("/v1/plan", json={"scene": task["scene"], "goal": task["goal"]})
                        ok = r.status_code == 200
                        body = r.json()
                    except httpx.HTTPError as exc:
                        ok, body = False, {"error": repr(exc)}
                    dt = time.perf_counter() - t
                    with lock:
                        if ok:
                            lat.append(dt)
                            statuses[body["status"]] += 1
                        else:
                            errors.append(body)

        threads = [threading.Thread(target=client) for _ in range(args.clients)]
        t0 = time.perf_counter()
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        wall = time.perf_counter() - t0

        parse_lat, parse_errors = [], 0
        with httpx.Client(base_url=url, headers=headers, timeout=60) as http:
            for k in range(args.parses):
                task = work[k % len(work)]
                t = time.perf_counter()
                r = http.post("/v1/parse", json={"scene": task["scene"], "instruction": task["instruction"]})
                parse_lat.append(time.perf_counter() - t)
                parse_errors += r.status_code != 200
        parse_lat = parse_lat[len(work):] or parse_lat  # the first pass embeds each new phrase once
    finally:
        if proc is not None:
            proc.terminate()
            proc.wait(timeout=30)

    ms = [x * 1e3 for x in lat]
    pms = [x * 1e3 for x in parse_lat]
    out = {"requests": args.requests, "clients": args.clients, "workers": args.workers, "ready_s": round(ready_s, 1),
           "plan_p50_ms": round(statistics.median(ms), 1) if ms else None,
           "plan_p95_ms": round(pct(ms, 0.95), 1) if ms else None, "plan_max_ms": round(max(ms), 1) if ms else None,
           "plan_rps": round(len(lat) / wall, 2), "plan_errors": len(errors), "plan_statuses": dict(statuses),
           "parse_p50_ms": round(statistics.median(pms), 2), "parse_p95_ms": round(pct(pms, 0.95), 2),
           "parse_errors": parse_errors}
    print(f"plan: {len(lat)} ok, {len(errors)} errors in {wall:.1f} s ({out['plan_rps']} req/s); latency p50 "
          f"{out['plan_p50_ms']} ms, p95 {out['plan_p95_ms']} ms, max {out['plan_max_ms']} ms; statuses {dict(statuses)}")
    print(f"parse (warm): p50 {out['parse_p50_ms']} ms, p95 {out['parse_p95_ms']} ms, {parse_errors} errors")
    for e in errors[:5]:
        print("  error:", e)
    print(json.dumps(out))
    return 0 if not errors and not parse_errors else 1


if __name__ == "__main__":
    sys.exit(main())
