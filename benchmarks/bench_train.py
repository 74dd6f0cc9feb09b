"""Training throughput: our DDPG against Stable-Baselines3's DDPG, same hyperparameters, same env, same ratio.

Run by hand: ``.venv/bin/python benchmarks/bench_train.py``; writes results/benchmarks/bench_train.json.
Each side learns with the paper's DDPG (400-300 nets, batch 64, Adam 1e-3, gamma 0.95, tau 0.005,
Gaussian noise 0.25) on LC2 with the range reward, at two update-to-data ratios: 0.25 updates
per env step (the shipped recipe's ``updates_per_step``; SB3 ``train_freq=4``) and 1 (SB3
``train_freq=1``). Each is timed over TIMED env steps after the same WARMUP random steps (and
two learning episodes), so only the learning loop differs. The sides: ``ours`` (the default,
chunks of 1000 transitions, Sec. 2.3, then their updates), ``ours_chunk_size_1`` (an update
whenever one is owed), ``ours_fused_adam`` (the default with ``fused_adam``) and ``sb3``.

The sides are timed in interleaved rounds (each side once per ratio, then again), and each side's
best round is kept, so machine noise does not land on one side. Each round also splits our step
into its two halves: collection (the actor's action, the env step, the features) and one update.
Overlapping them (an actor process flying while the learner updates) can at best hide the
shorter half: ``overlap_bound`` is ``(collect + r update) / max(collect, r update)`` at ``r``
updates per step. Such a mode was built and measured here (commit c99182f) and removed. Against
``ours_chunk_size_1`` it gave 0.79-1.33x round by round (no consistent gain) in this benchmark,
whose episodes last about 20 steps, and 0.92-1.06x on the shipped recipe's glides, where the
bound is about 1.1: a quarter of its 12 ms TD3 update of batch 256 per step dwarfs the
collection. The learner's updates also ran about a quarter slower while the other core flew.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
import torch
from common import save

from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.observations import features
from glider_rl.rl.ddpg import DDPGConfig
from glider_rl.training.config import TrainConfig
from glider_rl.training.trainer import Trainer, configure_torch

WARMUP = 1000  # random steps before learning
TIMED = 4000  # learning steps timed
THREADS = 1
ROUNDS = 3
UPDATES = 1000  # updates timed in the breakdown
RATIOS = (0.25, 1.0)  # updates per env step
OURS = {"ours": (1000, False), "ours_chunk_size_1": (1, False), "ours_fused_adam": (1000, True)}  # chunk, fused


def warmed_up(out: Path, ratio: float, chunk_size: int = 1000, fused_adam: bool = False) -> Trainer:
    """A trainer past its WARMUP random steps and two learning episodes, on THREADS threads."""
    config = TrainConfig(launch="LC2", reward="range", steps=10**9, exploration_steps=WARMUP, chunk_size=chunk_size,
                         updates_per_step=ratio, torch_threads=THREADS, agent=DDPGConfig(fused_adam=fused_adam))
    configure_torch(THREADS)
    trainer = Trainer(config, out)
    while trainer.env_steps < WARMUP:
        trainer._train_episode()
    for _ in range(2):
        trainer._train_episode()
    return trainer


def ours(ratio: float, chunk_size: int, fused_adam: bool) -> float:
    with tempfile.TemporaryDirectory() as out:
        trainer = warmed_up(Path(out), ratio, chunk_size, fused_adam)
        first = trainer.env_steps
        start = time.perf_counter()
        while trainer.env_steps < first + TIMED:
            trainer._train_episode()
        return (trainer.env_steps - first) / (time.perf_counter() - start)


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
                rate = sb3(ratio) if side == "sb3" else ours(ratio, *OURS[side])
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
                       "overlap_bound": (collect + learn) / max(collect, learn)}
    save("bench_train", {**result, "rounds_steps_per_s": rounds, "timed_steps": TIMED, "warmup_steps": WARMUP,
                         "torch_threads": THREADS, "batch_size": 64})


if __name__ == "__main__":
    main()
