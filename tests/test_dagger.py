"""A DAgger round's glides: the frozen actor's noise-free actions, each state labelled, the same on workers."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from glider_rl.rl.ddpg import DDPG
from glider_rl.training.collector import Collector
from glider_rl.training.config import TrainConfig
from glider_rl.training.dagger import fly_round

# dispersed launches, turbulence and a moderate uncertainty draw per glide: scenarios that differ from glide to glide
CONFIG = TrainConfig(launch="LC2", condition="turbulence", uncertainty="moderate", reward="range", steps=1_000,
                     exploration_steps=0, exploration="lqr", demonstrator="lqr-glide", demonstrator_labels=True,
                     max_flight_time_s=4.0, agent=replace(TrainConfig().agent, n_step=3, hidden=(32, 32)))


def round_of(episodes: range, jobs: int) -> tuple[list, int]:
    """The round flown with a fresh agent of CONFIG's seed; and how often the stop check ran in this process."""
    checks = []
    agent = DDPG(len(CONFIG.feature_names()), 2, CONFIG.agent, seed=CONFIG.seed)
    glides = fly_round(Collector(CONFIG), agent, episodes, CONFIG.steps, lambda: checks.append(1), jobs)
    return glides, len(checks)


def test_a_round_on_two_workers_is_the_round_flown_here() -> None:
    """Episode order, the ends and every labelled transition equal, bit for bit; the glides differ from each other
    (so a worker that flew the wrong episode would be seen)."""
    here, checked = round_of(range(5, 8), jobs=1)
    there, _ = round_of(range(5, 8), jobs=2)
    assert [glide.episode for glide in there] == [5, 6, 7]
    assert checked == sum(len(glide.transitions) for glide in here) > 3  # one check a step, all here
    assert len({glide.end.total_return for glide in here}) == 3
    for mine, theirs in zip(here, there, strict=True):
        assert mine.end.total_return == theirs.end.total_return and mine.end.info == theirs.end.info
        for a, b in zip(mine.transitions, theirs.transitions, strict=True):
            for x, y in zip(a, b, strict=True):
                np.testing.assert_array_equal(x, y)
    agent = DDPG(len(CONFIG.feature_names()), 2, CONFIG.agent, seed=CONFIG.seed)
    first = here[0].transitions[0]
    np.testing.assert_array_equal(first.action, agent.act(first.obs, explore=False))  # its own action, no noise
    assert not np.array_equal(first.advice, first.action)  # the demonstrator's label beside it


def test_one_glide_is_flown_here_whatever_the_jobs() -> None:
    """A round of one glide starts no pool: the stop check (Ctrl-C) runs at each of its steps in this process."""
    glides, checked = round_of(range(2, 3), jobs=4)
    assert len(glides) == 1 and checked == len(glides[0].transitions) > 0
