"""A DAgger round's wall time: its glides flown in the training process (``--jobs 1``) against two worker processes.

Run by hand: ``.venv/bin/python benchmarks/bench_dagger.py RUN`` with RUN a finished ``glider-train`` run with
DAgger rounds (e.g. ``--config configs/robust-dagger.json``); writes results/benchmarks/bench_dagger.json. Each side
extends its own copy of RUN by one more round (``dagger_episodes`` glides, the refit, the final evaluation), in
interleaved rounds (best of each); ``glides_s`` is the part before the refit. The two sides must end with the
same actor, bit for bit, or the benchmark fails.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import pandas as pd
import torch
from common import save

from glider_rl.common.records import read_json
from glider_rl.rl.ddpg import load_checkpoint
from glider_rl.training.config import TrainConfig
from glider_rl.training.trainer import Trainer, configure_torch

JOBS = (1, 2)


def extend(run: Path, scratch: Path, jobs: int) -> tuple[float, float, dict[str, torch.Tensor]]:
    """One more round on a fresh copy of ``run``: the wall time, its glides' part, and the final actor."""
    copy = scratch / f"jobs{jobs}"
    shutil.rmtree(copy, ignore_errors=True)
    shutil.copytree(run, copy, ignore=shutil.ignore_patterns(".lock"))
    config = TrainConfig.from_dict(read_json(copy / "config.json", "the run's config")["train"])
    ended_s = float(pd.read_csv(copy / "progress.csv").wall_s.iloc[-1])
    start = time.perf_counter()
    trainer = Trainer(replace(config, dagger_rounds=config.dagger_rounds + 1), copy, jobs=jobs)
    trainer.resume()
    trainer.run(progress=False)
    wall_s = time.perf_counter() - start
    rows = pd.read_csv(copy / "progress.csv")
    glides_s = float(rows[rows.kind == "dagger"].wall_s.iloc[-1]) - ended_s
    return wall_s, glides_s, load_checkpoint(copy / "last.pt")["agent"]["actor"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run", type=Path, help="a finished glider-train run with dagger_rounds")
    parser.add_argument("--rounds", type=int, default=2, help="interleaved rounds (each side once per round)")
    args = parser.parse_args()
    configure_torch(TrainConfig.from_dict(read_json(args.run / "config.json", "the run's config")["train"])
                    .torch_threads)
    best = {jobs: (float("inf"), float("inf")) for jobs in JOBS}
    with tempfile.TemporaryDirectory() as scratch:
        for _ in range(args.rounds):
            actors = {}
            for jobs in JOBS:
                wall_s, glides_s, actors[jobs] = extend(args.run, Path(scratch), jobs)
                best[jobs] = (min(best[jobs][0], wall_s), min(best[jobs][1], glides_s))
            if not all(torch.equal(actors[1][key], actors[2][key]) for key in actors[1]):
                raise SystemExit("bench_dagger: jobs 1 and jobs 2 ended with different actors")
    save("bench_dagger", {"run": str(args.run), "round_s_1_job": best[1][0], "round_s_2_jobs": best[2][0],
                          "glides_s_1_job": best[1][1], "glides_s_2_jobs": best[2][1],
                          "round_speedup_2_over_1": best[1][0] / best[2][0],
                          "glides_speedup_2_over_1": best[1][1] / best[2][1], "same_actor": True})


if __name__ == "__main__":
    main()
