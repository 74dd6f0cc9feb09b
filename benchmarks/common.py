"""Shared helpers of the hand-run benchmarks: best-of and interleaved timing, and the result file."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from glider_rl.common.records import run_metadata, write_json

RESULTS = Path(__file__).resolve().parents[1] / "results" / "benchmarks"


def best_of(fn: Callable[[], Any], repeats: int = 5) -> float:
    """Fastest of ``repeats`` wall-clock timings, in seconds (the least disturbed run)."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def interleaved(sides: dict[str, Callable[[], Any]], rounds: int = 7) -> dict[str, float]:
    """The fastest wall-clock time (s) of each side over ``rounds`` rounds that run every side once, in turn.

    Interleaving puts the machine's noise on both sides alike; the best of each is its least disturbed run.
    """
    best = dict.fromkeys(sides, float("inf"))
    for _ in range(rounds):
        for name, fn in sides.items():
            start = time.perf_counter()
            fn()
            best[name] = min(best[name], time.perf_counter() - start)
    return best


def save(name: str, result: dict[str, Any]) -> None:
    """Write ``results/benchmarks/<name>.json`` with the run metadata, and print it."""
    record = {**result, **run_metadata(seed=None)}
    write_json(RESULTS / f"{name}.json", record)
    print(json.dumps(record, indent=2))
