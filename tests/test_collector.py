"""The episode loop: each step handed on as it is flown, from the episode's own seed, ended by the step budget."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from glider_rl.controllers.lqr import BrysonLimits, LQRConfig, make_lqr, oracle_tracker
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.observations import features
from glider_rl.rl.buffer import Step
from glider_rl.training.collector import Collector, episode_seed
from glider_rl.training.config import TrainConfig

CONFIG = TrainConfig(launch="LC2", reward="range", steps=10_000, exploration_steps=0, exploration="lqr",
                     demonstrator="lqr-glide", demonstrator_labels=True, max_flight_time_s=3.0)


def fly(config: TrainConfig, episode: int, env_steps: int) -> tuple[list[Step], list[dict], object]:
    """The episode flown with the demonstrator's own actions (its advice), every step and reward terms kept."""
    steps, terms = [], []
    end = Collector(config).fly(episode, env_steps, lambda x, advice, exploring: advice,
                                lambda step, reward_terms: (steps.append(step), terms.append(reward_terms)),
                                check=lambda: None)
    return steps, terms, end


def test_an_episode_is_the_envs_glide_from_the_episodes_seed() -> None:
    """Flown again in a bare env from episode_seed, the same fins give the same states and rewards; the return is
    their sum, each step carries its reward terms, and the time limit truncates the last one."""
    steps, terms, end = fly(CONFIG, episode=3, env_steps=0)
    assert len(steps) == 30  # 3 s at 10 Hz
    env = GliderEnv(launch="LC2", reward="range", max_flight_time_s=3.0)
    obs, _ = env.reset(seed=episode_seed(CONFIG.seed, 3))
    glide = make_lqr("lqr-glide", "LC2")
    for step, reward_terms in zip(steps, terms, strict=True):
        np.testing.assert_array_equal(step.obs, features(obs, 0.0))
        np.testing.assert_allclose(step.advice, np.clip(glide(obs), -1.0, 1.0), atol=1e-6)
        obs, reward, terminated, truncated, info = env.step(step.action)
        assert (step.reward, step.terminated, step.truncated) == (reward, terminated, truncated)
        assert reward_terms == info["reward_terms"]
    assert steps[-1].truncated and not any(s.truncated for s in steps[:-1])
    assert end.total_return == pytest.approx(sum(s.reward for s in steps), rel=1e-12)
    assert end.info["time_s"] == pytest.approx(3.0)


def test_the_step_budget_ends_the_episode_on_its_step() -> None:
    """Begun 9,990 steps into a 10,000-step budget, the episode stops after 10 steps, truncated (bootstrapped)."""
    steps, _, end = fly(CONFIG, episode=0, env_steps=9_990)
    assert len(steps) == 10 and steps[-1].truncated and not steps[-1].terminated
    assert end.info["time_s"] == pytest.approx(1.0)


def test_privileged_labels_read_the_truth_the_student_reads_its_sensors() -> None:
    """Under moderate sensors the student's features come from the sensed observation, the labels from the true
    state: the demonstrator's action at ``info["state"]``, not at the observation."""
    config = TrainConfig(launch="LC2", reward="range", steps=10_000, exploration_steps=10_000, exploration="lqr",
                         demonstrator="lqr-glide", uncertainty="moderate", privileged_labels=True,
                         max_flight_time_s=2.0)
    steps, _, _ = fly(config, episode=1, env_steps=0)
    env = GliderEnv(launch="LC2", reward="range", max_flight_time_s=2.0, uncertainty="moderate")
    obs, info = env.reset(seed=episode_seed(config.seed, 1))
    teacher, naive = make_lqr("lqr-glide", "LC2"), make_lqr("lqr-glide", "LC2")
    gaps = []
    for step in steps:
        np.testing.assert_array_equal(step.obs, features(obs, 0.0))
        np.testing.assert_allclose(step.advice, np.clip(teacher(np.asarray(info["state"])), -1.0, 1.0), atol=1e-6)
        gaps.append(np.abs(step.advice - np.clip(naive(obs), -1.0, 1.0)).max())
        obs, _, _, _, info = env.step(step.action)
    assert max(gaps) > 1e-3  # the observation is not the truth: labels from it would differ


def test_an_alpha_limited_demonstrator_labels_nose_down_above_its_limit() -> None:
    """``demo_alpha_limit_deg``: each label is the demonstrator's fins plus 0.06 per degree of alpha above the limit
    on both fins (nose down); at LC2's launch alpha of 2 deg a limit of 1 deg moves every label."""
    config = replace(CONFIG, demo_alpha_limit_deg=1.0)
    steps, _, _ = fly(config, episode=1, env_steps=0)
    env = GliderEnv(launch="LC2", reward="range", max_flight_time_s=3.0)
    obs, _ = env.reset(seed=episode_seed(config.seed, 1))
    teacher, pushes = make_lqr("lqr-glide", "LC2"), []
    for step in steps:
        push = 0.06 * max(0.0, np.degrees(np.arctan2(obs[2], obs[0])) - 1.0)
        np.testing.assert_allclose(step.advice, np.clip(teacher(obs) + push, -1.0, 1.0), atol=1e-6)
        pushes.append(push)
        obs, _, _, _, _ = env.step(step.action)
    assert min(pushes) > 0.03


def test_the_oracle_demonstrator_is_planned_again_on_each_episodes_truth() -> None:
    """``lqr-optimal-oracle`` labels each episode as ``oracle_tracker`` planned on that episode's drawn aircraft,
    launch and wind does (with the config's gentler fin weight); one collector re-plans between episodes."""
    config = TrainConfig(launch="LC2", reward="range", steps=10_000, exploration_steps=10_000, exploration="lqr",
                         demonstrator="lqr-optimal-oracle", uncertainty="moderate", privileged_labels=True,
                         demo_fin_norm=0.1, max_flight_time_s=1.0)
    collector, design = Collector(config), LQRConfig(flare_clearance_ft=config.demo_flare_clearance_ft,
                                                     limits=BrysonLimits(fin_norm=0.1))
    env = GliderEnv(launch="LC2", reward="range", max_flight_time_s=1.0, uncertainty="moderate")
    first_labels = []
    for episode in (1, 2):
        steps: list[Step] = []
        collector.fly(episode, 0, lambda x, advice, exploring: advice, lambda step, _, kept=steps: kept.append(step),
                      check=lambda: None)
        env.reset(seed=episode_seed(config.seed, episode))
        teacher = oracle_tracker(env, design)
        _, info = env.reset(seed=episode_seed(config.seed, episode))
        for step in steps:
            np.testing.assert_allclose(step.advice, np.clip(teacher(np.asarray(info["state"])), -1.0, 1.0), atol=1e-6)
            _, _, _, _, info = env.step(step.action)
        first_labels.append(steps[0].advice)
    assert np.abs(first_labels[0] - first_labels[1]).max() > 1e-4  # two aircraft, two trims


def test_an_uncertainty_mix_draws_each_episodes_level_from_its_seed() -> None:
    """With ``uncertainty_mix`` each episode flies one of its levels, the same one when flown again (a resumed run),
    and over eight episodes both levels come up; the episode's aircraft is that level's draw."""
    config = TrainConfig(launch="LC2", reward="range", steps=10_000, exploration_steps=10_000, exploration="lqr",
                         demonstrator="lqr-glide", uncertainty="moderate", uncertainty_mix=("none", "severe"),
                         max_flight_time_s=0.2)
    collector = Collector(config)

    def drawn(episode: int):
        collector.fly(episode, 0, lambda x, advice, exploring: advice, lambda step, terms: None, check=lambda: None)
        return collector.env_for(episode).active_uncertainty

    levels = [drawn(e).level for e in range(8)]
    assert set(levels) == {"none", "severe"}
    assert drawn(5).level == levels[5]
    severe = drawn(levels.index("severe"))
    assert severe.model.fin_lag_scale > 1.0 and severe.failure is not None
