"""Comparison throughput: glides per second with 1 and 2 worker processes, same scenarios.

Run by hand: ``.venv/bin/python benchmarks/bench_compare.py``; writes results/benchmarks/bench_compare.json.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from common import save

from glider_rl.evaluation.runner import run_all
from glider_rl.evaluation.scenarios import grid

RUNS = 4  # per launch and condition: 2 controllers x 2 launches x (4 + nominal) = 20 glides


def glides_per_s(jobs: int) -> tuple[float, int]:
    todo = grid(["lqr", "lqr-decoupled"], ["LC1", "LC2"], ["turbulence"], RUNS, seed=0)
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        run_all(todo, None, Path(out), jobs)
        return len(todo) / (time.perf_counter() - start), len(todo)


def main() -> None:
    one, glides = glides_per_s(1)
    two, _ = glides_per_s(2)
    save("bench_compare", {"glides": glides, "glides_per_s_1_job": one, "glides_per_s_2_jobs": two,
                           "speedup_2_over_1": two / one})


if __name__ == "__main__":
    main()
