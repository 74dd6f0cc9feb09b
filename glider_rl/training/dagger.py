"""A DAgger round's glides (``TrainConfig.dagger_rounds``): the frozen actor's own noise-free glides, every state
labelled by the demonstrator, flown in this process or ``jobs`` at a time in worker processes.

The glides of a round are independent of one another: the actor does not learn while they are
flown, and each glide's scenario is its episode's seed (``collector.episode_seed``). So a round
can fly them in ``parallel.workers`` processes, each holding its own
:class:`~glider_rl.training.collector.Collector` and a copy of the actor, and use the second core
that a one-thread training process leaves idle. The steps come back per glide and are taken in
episode order: the same steps the training process flies itself (the actor acts on one thread
in both, and a glide does not depend on what its env flew before), so the run does not depend
on ``jobs``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, NoReturn

import numpy as np
import torch

from glider_rl.common.pause import pause_point
from glider_rl.parallel.workers import WorkerLost, run_tasks
from glider_rl.rl.buffer import NStep, Step, Transition
from glider_rl.rl.ddpg import DDPG
from glider_rl.training.collector import Collector, EpisodeEnd
from glider_rl.training.config import TrainConfig


class LabelledGlide(NamedTuple):
    """One glide of a round: its episode, how it ended, and its labelled n-step transitions in the order flown."""

    episode: int
    end: EpisodeEnd
    transitions: list[Transition]


class _Task(NamedTuple):
    """What a worker needs to fly one glide of a round."""

    config: TrainConfig
    actor: dict[str, torch.Tensor]
    episode: int
    env_steps: int


_worker_parts: list[tuple[TrainConfig, Collector, DDPG]] = []  # in a worker: its collector and agent, built once


def fly_labelled(collector: Collector, agent: DDPG, episode: int, env_steps: int,
                 check: Callable[[], None]) -> LabelledGlide:
    """Fly ``episode`` with ``agent``'s noise-free actions; the demonstrator labels each state (``Step.advice``)."""
    cfg = collector.config
    nstep, transitions = NStep(cfg.agent.n_step, cfg.agent.gamma), []

    def own(x: np.ndarray, advice: np.ndarray | None, exploring: bool) -> np.ndarray:
        return agent.act(x, explore=False)

    def label(step: Step, reward_terms: dict[str, float]) -> None:
        pause_point("train.dagger")
        transitions.extend(nstep.push(*step))

    end = collector.fly(episode, env_steps, own, label, check)
    return LabelledGlide(episode, end, transitions)


def fly_round(collector: Collector, agent: DDPG, episodes: range, env_steps: int, check: Callable[[], None],
              jobs: int) -> list[LabelledGlide]:
    """The round's glides in episode order; with ``jobs`` > 1 (capped at the glides) in worker processes.

    In workers, Ctrl-C and SIGTERM end the pool with ``KeyboardInterrupt`` (``workers.run_tasks``); a glide whose
    worker died twice raises :class:`~glider_rl.parallel.workers.WorkerLost`.
    """
    jobs = min(jobs, len(episodes))
    if jobs <= 1:
        return [fly_labelled(collector, agent, episode, env_steps, check) for episode in episodes]
    actor = {name: tensor.clone() for name, tensor in agent.actor.state_dict().items()}
    tasks = [_Task(collector.config, actor, episode, env_steps) for episode in episodes]
    glides = run_tasks(_fly_task, tasks, jobs, on_lost=_lost, preload=("torch",))
    return sorted(glides, key=lambda glide: glide.episode)


def _fly_task(task: _Task) -> LabelledGlide:
    """In a worker: one glide of the round with the actor's weights of the task."""
    if not _worker_parts or _worker_parts[0][0] != task.config:
        inputs = len(task.config.feature_names())
        _worker_parts[:] = [(task.config, Collector(task.config), DDPG(inputs, 2, task.config.agent,
                                                                         seed=task.config.seed))]
    _, collector, agent = _worker_parts[0]
    agent.actor.load_state_dict(task.actor)
    return fly_labelled(collector, agent, task.episode, task.env_steps, check=lambda: None)


def _lost(task: _Task, error: Exception) -> NoReturn:
    raise WorkerLost(f"DAgger glide {task.episode}: {error}; --resume flies the round again")
