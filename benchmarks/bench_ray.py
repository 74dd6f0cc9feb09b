"""Ray's overhead on one machine: the same 40 glides with ``glider-compare --jobs 2`` and ``--backend ray``.

Run by hand: ``.venv/bin/python benchmarks/bench_ray.py``; writes results/benchmarks/bench_ray.json.
Each side is the whole command, as a user runs it (start-up, Ray's included), in alternating
rounds, best round of each kept (this machine is noisy). Then a two-node cluster from the stock
CLI (``ray start --head``, ``ray start --address``, one CPU each) flies the same glides through
``--address``, and ``ray_nodes.json`` says which node flew what.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import save

BIN = Path(sys.executable).parent
ROUNDS = 6  # three of each, alternating
# 13 dispersed runs x 3 conditions + the nominal glide = 40 full LC2 glides
GLIDES = ["--controllers", "lqr", "--launch", "LC2", "--condition", "calm", "turbulence", "gusts", "--runs", "13",
          "--limit", "none", "--quiet"]
PORT = "6390"


def timed(args: list[str], out: Path) -> float:
    shutil.rmtree(out, ignore_errors=True)
    start = time.perf_counter()
    subprocess.run([str(BIN / "glider-compare"), *GLIDES, "--out", str(out), *args], check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def two_nodes(work: Path) -> dict[str, int]:
    ray = str(BIN / "ray")
    subprocess.run([ray, "start", "--head", f"--port={PORT}", "--num-cpus=1", "--include-dashboard=false"],
                   check=True, capture_output=True)
    try:
        subprocess.run([ray, "start", f"--address=127.0.0.1:{PORT}", "--num-cpus=1"], check=True, capture_output=True)
        timed(["--backend", "ray", "--address", f"127.0.0.1:{PORT}"], work / "two_nodes")
        return json.loads((work / "two_nodes" / "ray_nodes.json").read_text())
    finally:
        subprocess.run([ray, "stop", "--force"], capture_output=True)


def main() -> None:
    work = Path(tempfile.mkdtemp(prefix="bench_ray_"))
    best = {"pool": float("inf"), "ray": float("inf")}
    sides = {"pool": ["--jobs", "2"], "ray": ["--backend", "ray"]}
    for round_ in range(ROUNDS):
        backend = ("pool", "ray")[round_ % 2]
        wall = timed(sides[backend], work / backend)
        best[backend] = min(best[backend], wall)
        print(f"round {round_} {backend:<4} {wall:6.1f} s")
    same = (work / "pool" / "summary.csv").read_text() == (work / "ray" / "summary.csv").read_text()
    ratio = best["pool"] / best["ray"]
    nodes = two_nodes(work)
    print(f"40 glides: --jobs 2 {best['pool']:.1f} s, --backend ray {best['ray']:.1f} s: throughput ratio ray/pool "
          f"{ratio:.2f}; identical summary.csv: {same}; two-node cluster glides per node: {list(nodes.values())}")
    save("bench_ray", {"glides": 40, "rounds": ROUNDS, "best_pool_s": best["pool"], "best_ray_s": best["ray"],
                       "throughput_ratio_ray_over_pool": ratio, "identical_summaries": same,
                       "two_node_glides_per_node": nodes})
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
