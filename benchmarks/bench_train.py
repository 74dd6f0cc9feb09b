"""Training throughput: our DDPG against Stable-Baselines3's DDPG, same hyperparameters, same env, same ratio.

Run by hand: ``.venv/bin/python benchmarks/bench_train.py``; writes results/benchmarks/bench_train.json.
Each side learns with the paper's DDPG (400-300 nets, batch 64, Adam 1e-3, gamma 0.95, tau 0.005,
Gaussian noise 0.25) on LC2 with the range reward, at two update-to-data ratios: 0.25 updates
per env step (the shipped recipe's ``updates_per_step``; SB3 ``train_freq=4``) and 1 (SB3
``train_freq=1``). Each is timed over TIMED env steps after the same WARMUP random steps (and
two learning episodes, so that the actor process has started), so only the learning loop differs.

The sides:

- ``ours``: the default, chunks of 1000 transitions (Sec. 2.3), then their updates;
- ``ours_chunk_size_1``: the default with an update whenever one is owed;
- ``ours_actor_process``: ``actor_process=True``, chunk 1: an actor process flies the next
  episode while the learner updates on this one (two cores; see ``glider_rl.collector``);
- ``sb3``: Stable-Baselines3's DDPG.

The sides are timed in interleaved rounds (each side once per ratio, then again), and each side's
best round is kept, so machine noise does not land on one side. Each round also splits our step
into its two halves: collection (the actor's action, the env step, the features) and one update.
Overlapping them can at best hide the shorter half: ``overlap_bound`` is
``(collect + r update) / max(collect, r update)`` at ``r`` updates per step, over ``ours_chunk_size_1``.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
import torch
from common import save

from glider_rl.ddpg import features
from glider_rl.env import GliderEnv
from glider_rl.train import TrainConfig, Trainer, configure_torch

WARMUP = 1000  # random steps before learning
TIMED = 4000  # learning steps timed
THREADS = 1  # per process: the actor process takes the second core
ROUNDS = 3
UPDATES = 1000  # updates timed in the breakdown
RATIOS = (0.25, 1.0)  # updates per env step
OURS = {"ours": {"chunk_size": 1000}, "ours_chunk_size_1": {"chunk_size": 1},
        "ours_actor_process": {"chunk_size": 1, "actor_process": True}}


def warmed_up(out: Path, ratio: float, chunk_size: int = 1000, actor_process: bool = False) -> Trainer:
    """A trainer past its WARMUP random steps and two learning episodes, on THREADS threads."""
    config = TrainConfig(launch="LC2", reward="range", steps=10**9, exploration_steps=WARMUP, chunk_size=chunk_size,
                         updates_per_step=ratio, actor_process=actor_process, torch_threads=THREADS)
    configure_torch(THREADS)
    trainer = Trainer(config, out)
    while trainer.env_steps < WARMUP:
        trainer._train_episode()
    for _ in range(2):  # the first is the actor process's first: its start (imports, trims) is not timed
        trainer._train_episode()
    return trainer


def ours(ratio: float, **options: object) -> float:
    with tempfile.TemporaryDirectory() as out:
        trainer = warmed_up(Path(out), ratio, **options)
        try:
            first = trainer.env_steps
            start = time.perf_counter()
            while trainer.env_steps < first + TIMED:
                trainer._train_episode()
            return (trainer.env_steps - first) / (time.perf_counter() - start)
        finally:
            trainer.close()


def breakdown() -> tuple[float, float]:
    """Seconds per collected step (act, env step, features) and per update, after the warm-up, 1 thread."""
    with tempfile.TemporaryDirectory() as out:
        trainer = warmed_up(Path(out), 1.0)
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


def sb3(ratio: float) -> float:
    from stable_baselines3 import DDPG
    from stable_baselines3.common.noise import NormalActionNoise

    torch.set_num_threads(THREADS)
    model = DDPG("MlpPolicy", GliderEnv(launch="LC2", reward="range"), learning_rate=1e-3, buffer_size=1_000_000,
                 learning_starts=WARMUP, batch_size=64, tau=0.005, gamma=0.95, train_freq=round(1 / ratio),
                 gradient_steps=1, action_noise=NormalActionNoise(np.zeros(2), np.full(2, 0.25)),
                 policy_kwargs={"net_arch": [400, 300]}, seed=0, device="cpu")
    model.learn(WARMUP)
    start = time.perf_counter()
    model.learn(TIMED, reset_num_timesteps=False)
    return TIMED / (time.perf_counter() - start)


def main() -> None:
    sides = [*OURS, "sb3"]
    rounds = {f"{side}@{ratio}": [] for ratio in RATIOS for side in sides}
    collect_s, update_s = [], []
    for _ in range(ROUNDS):
        for ratio in RATIOS:
            for side in sides:
                rate = sb3(ratio) if side == "sb3" else ours(ratio, **OURS[side])
                rounds[f"{side}@{ratio}"].append(rate)
        collect, update = breakdown()
        collect_s.append(collect)
        update_s.append(update)
    best = {name: max(values) for name, values in rounds.items()}
    collect, update = min(collect_s), min(update_s)
    result = {"collect_ms_per_step": 1e3 * collect, "update_ms": 1e3 * update}
    for ratio in RATIOS:
        key = f"updates_per_step_{ratio:g}"
        steps = {side: best[f"{side}@{ratio}"] for side in sides}
        learn = ratio * update
        result[key] = {"steps_per_s": steps,
                       "ratio_over_sb3": {side: steps[side] / steps["sb3"] for side in OURS},
                       "actor_process_over_chunk_size_1": steps["ours_actor_process"] / steps["ours_chunk_size_1"],
                       "overlap_bound": (collect + learn) / max(collect, learn)}
    save("bench_train", {**result, "rounds_steps_per_s": rounds, "timed_steps": TIMED, "warmup_steps": WARMUP,
                         "torch_threads_per_process": THREADS, "batch_size": 64})


if __name__ == "__main__":
    main()
