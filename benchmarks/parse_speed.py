"""Speed of the offline parser and cold start of ``lgmcts parse``.

    .venv/bin/python benchmarks/parse_speed.py [--repeats 50] [--cold 3]

Measures, and prints as text and one JSON line (fixed metric names, times in ms):

* ``warm_exact_ms``: offline parse of typical instructions whose pattern words are exact
  keys (the embedding model already loaded), median and p95 over instructions x repeats;
* ``warm_embedding_ms``: the same for instructions that need a Sentence-BERT match (the
  phrase embedding is cached after its first use);
* ``new_phrase_ms``: instructions whose phrase was never embedded before (one model call
  each), median and max over ten;
* ``warm_cases_ms``: every shipped parse case (``tests/data/parse_cases*.jsonl``, refusals
  included), median and p95, the model loaded;
* ``model_load_ms``: loading all-MiniLM-L6-v2 in this process (imports included);
* ``cold_exact_ms`` / ``cold_embedding_ms``: wall time of a fresh ``lgmcts parse`` process
  that does not / does need the embedding model (median of ``--cold`` runs).

Target: warm parses well under 50 ms.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE_FILE = ROOT / "examples" / "scenes" / "format-example.json"
CASE_SCENES = ROOT / "tests" / "data" / "parse_scenes" / "mixed.json"

EXACT = [
    "Move all blocks into a circle; while put the white bottle behind one block;",
    "Put the bowls in a line, the phones in a row, and the cups in a ring.",
    "Put everything that has the same color as the star in a line.",
    "Put all blocks except the red one in a line.",
    "Move the red heart behind and to the right of the blue bowl.",
    "Put the red block on top of the blue block.",
    "Put the cups in a circle; put the bowls in a line; then put the bottle behind the yellow cup.",
    "Put two of the cups in a line.",
]
EMBEDDING = [
    "Put the cups in a lengthwise queue.",
    "Arrange the blocks in a horizontal row formation.",
    "Put the blocks vertically stacked up.",
]
# Each needs a Sentence-BERT match of a phrase not embedded before (timed once each).
NEW_PHRASES = [
    "Put the cups in a sideways queue.", "Put the cups in a sideways row.", "Put the cups in a wide circle.",
    "Put the blocks in a tall stack.", "Put the cups in a tight circle.", "Put the cups in a long queue.",
    "Put the blocks in a neat rectangle frame.", "Put the cups in an even row.",
    "Put the cups in an orderly row.", "Put the cups in a single straight file.",
]


def _time_cases(parser) -> list[float]:
    """ms per parse of every shipped case, after one warm-up pass (refusals timed too)."""
    from lgmcts.errors import ParseError
    from lgmcts.scene import load_scene

    data = ROOT / "tests" / "data"
    scenes = {p.stem: load_scene(p) for p in (data / "parse_scenes").glob("*.json")}
    cases = [json.loads(line) for f in sorted(data.glob("parse_cases*.jsonl")) for line in f.read_text().splitlines()
             if line.strip()]
    out: list[float] = []
    for rep in range(2):
        for c in cases:
            t0 = time.perf_counter()
            try:
                parser.parse(c["text"], scenes[c["scene"]])
            except ParseError:
                pass
            if rep:
                out.append((time.perf_counter() - t0) * 1e3)
    return out


def _percentile(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def _time_parses(parser, scene, texts, repeats):
    out = []
    for _ in range(repeats):
        for t in texts:
            t0 = time.perf_counter()
            parser.parse(t, scene)
            out.append((time.perf_counter() - t0) * 1e3)
    return out


def _cold(args_list, runs):
    env = dict(os.environ, HF_HUB_OFFLINE="1", TRANSFORMERS_OFFLINE="1")
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "lgmcts.cli", "parse", "--scene", str(SCENE_FILE), *args_list],
                              capture_output=True, text=True, env=env, cwd=ROOT)
        times.append((time.perf_counter() - t0) * 1e3)
        if proc.returncode != 0:
            raise SystemExit(f"lgmcts parse failed: {proc.stderr}")
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=50)
    ap.add_argument("--cold", type=int, default=3)
    args = ap.parse_args()
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

    from lgmcts.errors import ParseError
    from lgmcts.language.offline import OfflineParser
    from lgmcts.language.priors_db import default_embedder, prior_database
    from lgmcts.scene import scene_from_dict

    scene = scene_from_dict(json.loads(CASE_SCENES.read_text()))
    parser = OfflineParser()
    t0 = time.perf_counter()
    default_embedder().encode(tuple(k.phrase for k in prior_database().keys))
    model_load_ms = (time.perf_counter() - t0) * 1e3
    new = []
    for t in NEW_PHRASES:
        t0 = time.perf_counter()
        try:
            parser.parse(t, scene)
        except ParseError:  # a refused match costs the same model call
            pass
        new.append((time.perf_counter() - t0) * 1e3)
    cases = _time_cases(parser)
    exact = _time_parses(parser, scene, EXACT, args.repeats)
    emb = _time_parses(parser, scene, EMBEDDING, args.repeats)
    cold_exact = _cold(["put the block to the left of the bowl"], args.cold)
    cold_emb = _cold(["put the block and the letter L in a lengthwise queue"], args.cold)
    result = {
        "benchmark": "parse_speed/1",
        "warm_exact_ms": {"median": round(statistics.median(exact), 2), "p95": round(_percentile(exact, 0.95), 2)},
        "warm_embedding_ms": {"median": round(statistics.median(emb), 2), "p95": round(_percentile(emb, 0.95), 2)},
        "new_phrase_ms": {"median": round(statistics.median(new), 1), "max": round(max(new), 1)},
        "warm_cases_ms": {"median": round(statistics.median(cases), 2), "p95": round(_percentile(cases, 0.95), 2),
                          "n": len(cases)},
        "model_load_ms": round(model_load_ms, 0),
        "cold_exact_ms": round(cold_exact, 0),
        "cold_embedding_ms": round(cold_emb, 0),
    }
    print(f"offline parse, model loaded: exact keys median {result['warm_exact_ms']['median']} ms "
          f"(p95 {result['warm_exact_ms']['p95']}), Sentence-BERT phrases median "
          f"{result['warm_embedding_ms']['median']} ms (p95 {result['warm_embedding_ms']['p95']}), "
          f"never-seen phrase median {result['new_phrase_ms']['median']} ms (max {result['new_phrase_ms']['max']})")
    print(f"shipped parse cases ({len(cases)}): median {result['warm_cases_ms']['median']} ms "
          f"(p95 {result['warm_cases_ms']['p95']})")
    print(f"model load in process: {result['model_load_ms']:.0f} ms")
    print(f"cold `lgmcts parse`: without embedding {result['cold_exact_ms']:.0f} ms, "
          f"with embedding {result['cold_embedding_ms']:.0f} ms")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
