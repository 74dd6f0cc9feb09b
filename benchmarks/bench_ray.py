"""Ray's overhead on one machine: the same 40 glides with ``glider-compare --jobs 2`` and ``--backend ray``.

Run by hand: ``.venv/bin/python benchmarks/bench_ray.py``; writes results/benchmarks/bench_ray.json.
Each side is the whole command, as a user runs it, in alternating rounds, best and median of
each kept (this machine is noisy): ``--jobs 2``; ``--backend ray`` starting its own Ray instance
(start-up and shutdown included); and ``--backend ray --address`` of a Ray head started once
beforehand with ``ray start --head`` (how a cluster is used). Then a two-node cluster from the
stock CLI (``ray start --head``, ``ray start --address``, one CPU each) flies the same glides
through ``--address``, and ``ray_nodes.json`` says which node flew what.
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
ROUNDS = 3  # of each side, alternating
# 13 dispersed runs x 3 conditions + the nominal glide = 40 full LC2 glides
GLIDES = ["--controllers", "lqr", "--launch", "LC2", "--condition", "calm", "turbulence", "gusts", "--runs", "13",
          "--limit", "none", "--quiet"]
PORT = "6390"
HEAD_PORT = "6391"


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
    import statistics

    work = Path(tempfile.mkdtemp(prefix="bench_ray_"))
    ray = str(BIN / "ray")
    subprocess.run([ray, "start", "--head", f"--port={HEAD_PORT}", "--num-cpus=2", "--include-dashboard=false"],
                   check=True, capture_output=True)
    sides = {"pool": ["--jobs", "2"], "ray": ["--backend", "ray"],
             "ray_address": ["--backend", "ray", "--address", f"127.0.0.1:{HEAD_PORT}"]}
    times: dict[str, list[float]] = {side: [] for side in sides}
    try:
        for round_ in range(ROUNDS):
            for side in sides if round_ % 2 == 0 else reversed(list(sides)):
                if side == "ray":  # its own instance: the running head must not be joined instead
                    subprocess.run([ray, "stop", "--force"], capture_output=True)
                wall = timed(sides[side], work / side)
                times[side].append(wall)
                print(f"round {round_} {side:<12} {wall:6.1f} s")
                if side == "ray":
                    subprocess.run([ray, "start", "--head", f"--port={HEAD_PORT}", "--num-cpus=2",
                                    "--include-dashboard=false"], check=True, capture_output=True)
    finally:
        subprocess.run([ray, "stop", "--force"], capture_output=True)
    same = all((work / side / "summary.csv").read_text() == (work / "pool" / "summary.csv").read_text()
               for side in sides)
    best = {side: min(t) for side, t in times.items()}
    median = {side: statistics.median(t) for side, t in times.items()}
    ratios = {side: {"best": best["pool"] / best[side], "median": median["pool"] / median[side]}
              for side in ("ray", "ray_address")}
    nodes = two_nodes(work)
    for side, r in ratios.items():
        print(f"40 glides, throughput {side} / pool: {r['best']:.2f} (best rounds), {r['median']:.2f} (medians)")
    print(f"identical summary.csv: {same}; two-node cluster glides per node: {list(nodes.values())}")
    save("bench_ray", {"glides": 40, "rounds_per_side": ROUNDS, "times_s": times, "throughput_ratio_over_pool": ratios,
                       "identical_summaries": same, "two_node_glides_per_node": nodes})
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
