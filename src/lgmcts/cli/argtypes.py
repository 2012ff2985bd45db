"""Checked argparse types for numeric flags: finite, integral where needed, inside a named range.

Every numeric flag of every command goes through one of these, so that ``--seed -1``,
``--max-iter 0`` or ``--time-limit nan`` stop with exit 2 before any work starts and the
message gives the allowed range.

>>> seed("7")
7
>>> try:
...     seed("-1")
... except Exception as e:
...     print(e)
must be an integer from 0 to 4294967295, got '-1'
"""

from __future__ import annotations

import argparse
import math

MAX_SEED = 2**32 - 1  # seeds are numpy SeedSequence entropy; one 32-bit word keeps them portable
MAX_ITER = 10_000_000  # search iterations
MAX_SAMPLES = 1_000  # samples per goal and node
MAX_TIME_LIMIT_S = 86_400.0  # s: a day
MAX_PLACE_NOISE_M = 0.05  # m: placement noise std. dev.; more lands off the table
MAX_WORKERS = 256
MAX_TIMEOUT_S = 3_600.0  # s


def int_in(lo: int, hi: int):
    """An argparse type: an integer ``lo <= n <= hi``."""

    def parse(text: str) -> int:
        try:
            value = int(text, 10)
        except (TypeError, ValueError):
            value = None
        if value is None or not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"must be an integer from {lo} to {hi}, got {text!r}")
        return value

    parse.__name__ = f"integer {lo}..{hi}"
    return parse


def float_in(lo: float, hi: float, *, lo_open: bool = False):
    """An argparse type: a finite number in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except (TypeError, ValueError):
            value = math.nan
        ok = math.isfinite(value) and (value > lo if lo_open else value >= lo) and value <= hi
        if not ok:
            low = f"more than {lo:g}" if lo_open else f"from {lo:g}"
            raise argparse.ArgumentTypeError(f"must be a finite number {low} to {hi:g}, got {text!r}")
        return value

    parse.__name__ = f"number {lo:g}..{hi:g}"
    return parse


seed = int_in(0, MAX_SEED)
iterations = int_in(1, MAX_ITER)
samples = int_in(1, MAX_SAMPLES)
count = int_in(1, 10**9)  # --limit, --every: at least one
index = int_in(0, 10**9)  # --index, --placed: counting from 0
workers = int_in(1, MAX_WORKERS)
time_limit_s = float_in(0.0, MAX_TIME_LIMIT_S, lo_open=True)
timeout_s = float_in(0.0, MAX_TIMEOUT_S, lo_open=True)
place_noise_m = float_in(0.0, MAX_PLACE_NOISE_M)
