"""Training throughput: our DDPG against Stable-Baselines3's DDPG, same hyperparameters, same env.

Run by hand: ``.venv/bin/python benchmarks/bench_train.py``; writes results/benchmarks/bench_train.json.
Both learn with one update of batch 64 per env step (the paper's 400-300 nets, Adam 1e-3,
gamma 0.95, tau 0.005, Gaussian noise 0.25) on LC2 with the range reward; each is timed over
the same number of steps after the same warm-up, so only the learning loop differs. Ours
feeds the data in chunks (Sec. 2.3; the default 1000 transitions, then 1000 updates), which
keeps the networks in cache between updates; ``chunk_size=1`` is also timed to show how much
of the gain that is.

The three are timed in interleaved rounds (ours, ours unchunked, SB3; then again), and each
side's best round is kept, so machine noise does not land on one side.

Each round also splits our step into its two halves: collection (the actor's action, the env
step, the features) and one update. Overlapping them (an actor process filling the buffer while
the learner updates) can at best hide the shorter half: ``overlap_bound`` is
``(collect + update) / max(collect, update)``, the most such a mode could gain at one update per
step.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch
from common import save

from glider_rl.env import GliderEnv
from glider_rl.train import TrainConfig, Trainer, configure_torch

WARMUP = 1000  # random steps before learning
TIMED = 3000  # learning steps timed
THREADS = 1


def warmed_up(out: Path, chunk_size: int = 1000) -> Trainer:
    """A trainer past its WARMUP random steps (buffer filled, nothing learned yet), on THREADS threads."""
    config = TrainConfig(launch="LC2", reward="range", steps=WARMUP, exploration_steps=WARMUP, chunk_size=chunk_size,
                         eval_interval=10**9, checkpoint_interval=10**9, torch_threads=THREADS)
    configure_torch(THREADS)
    trainer = Trainer(config, out)
    trainer.run(progress=False)
    return trainer


def ours(chunk_size: int) -> float:
    with tempfile.TemporaryDirectory() as out:
        trainer = warmed_up(Path(out), chunk_size)
        trainer.config = replace(trainer.config, steps=WARMUP + TIMED)
        start = time.perf_counter()
        while trainer.env_steps < WARMUP + TIMED:
            trainer._train_episode()
        return (trainer.env_steps - WARMUP) / (time.perf_counter() - start)


def breakdown() -> tuple[float, float]:
    """Seconds per collected step (act, env step, features) and per update, after the warm-up, 1 thread."""
    from glider_rl.ddpg import features

    with tempfile.TemporaryDirectory() as out:
        trainer = warmed_up(Path(out))
        env, agent, course = trainer.env, trainer.agent, trainer.course_rad
        obs, _ = env.reset(seed=0)
        start = time.perf_counter()
        for _ in range(TIMED):
            action = agent.act(features(obs, course), explore=True)
            obs, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                obs, _ = env.reset()
        collect = (time.perf_counter() - start) / TIMED
        start = time.perf_counter()
        for _ in range(UPDATES):
            agent.update(trainer.buffer.sample(64, agent.rng))
        return collect, (time.perf_counter() - start) / UPDATES


def sb3() -> float:
    from stable_baselines3 import DDPG
    from stable_baselines3.common.noise import NormalActionNoise

    torch.set_num_threads(THREADS)
    model = DDPG("MlpPolicy", GliderEnv(launch="LC2", reward="range"), learning_rate=1e-3, buffer_size=1_000_000,
                 learning_starts=WARMUP, batch_size=64, tau=0.005, gamma=0.95, train_freq=1, gradient_steps=1,
                 action_noise=NormalActionNoise(np.zeros(2), np.full(2, 0.25)),
                 policy_kwargs={"net_arch": [400, 300]}, seed=0, device="cpu")
    model.learn(WARMUP)
    start = time.perf_counter()
    model.learn(TIMED, reset_num_timesteps=False)
    return TIMED / (time.perf_counter() - start)


ROUNDS = 3
UPDATES = 1000  # updates timed in the breakdown


def main() -> None:
    rounds: dict[str, list[float]] = {"ours": [], "ours_chunk_size_1": [], "sb3": []}
    collect_s, update_s = [], []
    for _ in range(ROUNDS):
        rounds["ours"].append(ours(1000))
        rounds["ours_chunk_size_1"].append(ours(1))
        rounds["sb3"].append(sb3())
        collect, update = breakdown()
        collect_s.append(collect)
        update_s.append(update)
    best = {name: max(values) for name, values in rounds.items()}
    collect, update = min(collect_s), min(update_s)
    save("bench_train", {"ours_steps_per_s": best["ours"], "ours_chunk_size_1_steps_per_s": best["ours_chunk_size_1"],
                         "sb3_steps_per_s": best["sb3"], "ratio_ours_over_sb3": best["ours"] / best["sb3"],
                         "ratio_ours_chunk_size_1_over_sb3": best["ours_chunk_size_1"] / best["sb3"],
                         "collect_ms_per_step": 1e3 * collect, "update_ms": 1e3 * update,
                         "collect_share": collect / (collect + update),
                         "overlap_bound": (collect + update) / max(collect, update),
                         "rounds_steps_per_s": rounds, "timed_steps": TIMED, "torch_threads": THREADS,
                         "updates_per_step": 1, "batch_size": 64})


if __name__ == "__main__":
    main()
