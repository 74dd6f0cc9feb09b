"""The actor process: a learning episode flown there is the one flown here, and a dead process loses nothing."""

from __future__ import annotations

import functools
import os
import signal
import time
from pathlib import Path

import numpy as np
import pytest
import torch

from glider_rl.collector import ActorProcess, EpisodeRequest, actor_weights, fly_learning_episode
from glider_rl.ddpg import DDPG, DDPGConfig
from glider_rl.train import TrainConfig
from glider_rl.workers import WorkerLost

CONFIG = TrainConfig(launch="LC2", reward="range", steps=10_000, exploration_steps=0, max_flight_time_s=3.0,
                     agent=DDPGConfig(hidden=(32, 32), exploration_sigma=0.1, action_scale=0.05))


def _actor() -> DDPG:
    """Weights other than the actor process's own initial ones (seed 0): a constant, unsaturated output."""
    agent = DDPG(11, 2, CONFIG.agent, seed=5)
    with torch.no_grad():
        agent.actor.net[4].weight.zero_()
        agent.actor.net[4].bias.copy_(torch.tensor([0.3, -0.2]))
    return agent


REQUEST = EpisodeRequest(episode=3, env_steps=100, actor=actor_weights(_actor()), reward_weights=None)


def _die(config: TrainConfig, request: EpisodeRequest) -> None:
    """An actor process killed under every request."""
    os.kill(os.getpid(), signal.SIGKILL)


def _die_once(marker: str, config: TrainConfig, request: EpisodeRequest):
    """An actor process killed under its first request only; later ones fly."""
    if not Path(marker).exists():
        Path(marker).touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return fly_learning_episode(config, request)


def stacked(steps: list) -> dict[str, np.ndarray]:
    return {name: np.array([getattr(s, name) for s in steps]) for name in steps[0]._fields}


def test_an_episode_flies_with_the_requests_weights_and_the_episodes_own_noise() -> None:
    """Every action is the request's actor at that state plus noise drawn from default_rng([seed, 3, episode])."""
    collected = fly_learning_episode(CONFIG, REQUEST)
    data = stacked(collected.steps)
    steps = len(collected.steps)
    assert steps == round(collected.end.info["time_s"] * 10) >= 15  # one step per 0.1 s until the alpha limit
    agent = DDPG(11, 2, CONFIG.agent, seed=0)
    agent.actor.load_state_dict({name: torch.from_numpy(array) for name, array in REQUEST.actor.items()})
    agent.rng = np.random.default_rng([CONFIG.seed, 3, REQUEST.episode])
    expected = np.array([agent.act(x, explore=True) for x in data["obs"]])
    np.testing.assert_array_equal(data["action"], expected)
    noise_free = np.array([agent.act(x, explore=False) for x in data["obs"]])
    np.testing.assert_allclose(noise_free, np.tile([np.tanh(0.3), np.tanh(-0.2)], (steps, 1)), rtol=1e-6)
    assert 0.05 < np.abs(data["action"] - noise_free).mean() < 0.11  # sigma 0.1: mean |noise| 0.08


def test_the_actor_process_flies_the_steps_this_process_flies() -> None:
    actors = ActorProcess(CONFIG)
    try:
        remote = actors.collect(REQUEST, check=lambda: None)
    finally:
        actors.close()
    here = fly_learning_episode(CONFIG, REQUEST)
    for name, values in stacked(here.steps).items():
        np.testing.assert_array_equal(stacked(remote.steps)[name], values, err_msg=name)
    assert remote.end.total_return == here.end.total_return


def test_a_killed_actor_process_is_replaced_and_flies_the_same_steps(tmp_path: Path) -> None:
    actors = ActorProcess(CONFIG, task=functools.partial(_die_once, str(tmp_path / "killed")))
    try:
        remote = actors.collect(REQUEST, check=lambda: None)
    finally:
        actors.close()
    assert (tmp_path / "killed").exists()  # the first process did die
    here = fly_learning_episode(CONFIG, REQUEST)
    np.testing.assert_array_equal(stacked(remote.steps)["obs"], stacked(here.steps)["obs"])


def test_an_actor_process_that_dies_twice_is_an_error_not_a_hang() -> None:
    actors = ActorProcess(CONFIG, task=_die)
    started = time.monotonic()
    with pytest.raises(WorkerLost, match=r"^the actor process died twice flying episode 4 \(killed, or crashed\)$"):
        actors.collect(REQUEST, check=lambda: None)
    assert time.monotonic() - started < 30.0
    actors.close()


def test_waiting_for_the_actor_process_runs_the_check() -> None:
    """Ctrl-C while the learner waits: the check raises within a poll, and close() stops the process."""

    class Stop(Exception):
        pass

    calls = []

    def check() -> None:
        calls.append(time.monotonic())
        raise Stop

    actors = ActorProcess(CONFIG, task=functools.partial(_sleep_then_fly, 30.0))
    started = time.monotonic()
    with pytest.raises(Stop):
        actors.collect(REQUEST, check=check)
    actors.close()
    assert len(calls) == 1 and calls[0] - started < 5.0


def _sleep_then_fly(seconds: float, config: TrainConfig, request: EpisodeRequest):
    time.sleep(seconds)
    return fly_learning_episode(config, request)
