"""The exploration data that calibrates the paper's weights: held, calibrated, released, checkpointed."""

from __future__ import annotations

import numpy as np

from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.reward import PAPER_PENALTY_TERMS, calibrate_paper_weights
from glider_rl.rl.buffer import Step
from glider_rl.training.calibration import Calibration


def held(calibration: Calibration, reward: str, steps: int = 30) -> tuple[list[dict[str, float]], list[Step]]:
    """Real steps of an LC1 glide held with their reward terms; returns the terms and the steps."""
    env = GliderEnv(reward=reward)
    obs, _ = env.reset(seed=3)
    terms, taken = [], []
    for i in range(steps):
        action = np.array([0.1 * np.sin(i), -0.05], dtype=np.float32)
        next_obs, reward_value, terminated, truncated, info = env.step(action)
        taken.append(Step(obs, action, reward_value, next_obs, terminated, truncated, action))
        calibration.hold(taken[-1], info["reward_terms"])
        terms.append(info["reward_terms"])
        obs = next_obs
    return terms, taken


def test_paper_weights_are_calibrated_and_the_held_rewards_recomputed() -> None:
    calibration = Calibration(share=0.02)
    terms, _ = held(calibration, "paper")
    reward_fn = GliderEnv(reward="paper").reward_fn
    weights, steps = calibration.finish(reward_fn)
    raw = np.array([[t[k] for k in PAPER_PENALTY_TERMS] for t in terms]) / np.asarray(reward_fn.config.weights)
    r = np.array([t["r"] for t in terms])
    expected = calibrate_paper_weights(raw, r, 0.02, reward_fn.config).weights
    assert weights == list(expected) and len(steps) == 30 and len(calibration) == 0
    np.testing.assert_allclose([s.reward for s in steps], r - raw @ np.asarray(expected), rtol=1e-12)
    assert reward_fn.config.weights != tuple(weights)  # the weights did move


def test_other_rewards_release_the_steps_unchanged() -> None:
    calibration = Calibration(share=0.01)
    _, taken = held(calibration, "range", steps=5)
    weights, steps = calibration.finish(GliderEnv(reward="range").reward_fn)
    assert weights == [] and steps == taken


def test_a_restored_calibration_gives_the_same_weights_and_rewards() -> None:
    calibration, restored = Calibration(share=0.02), Calibration(share=0.02)
    held(calibration, "paper", steps=12)
    restored.load_state_dict(calibration.state_dict())
    reward_fn = GliderEnv(reward="paper").reward_fn
    (w1, s1), (w2, s2) = calibration.finish(reward_fn), restored.finish(reward_fn)
    assert w1 == w2 and [s.reward for s in s1] == [s.reward for s in s2]
    for a, b in zip(s1, s2, strict=True):
        np.testing.assert_array_equal(a.obs, b.obs)
        assert (a.terminated, a.truncated) == (b.terminated, b.truncated)
