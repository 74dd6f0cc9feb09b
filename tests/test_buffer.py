"""Replay buffer ring, sampling and n-step returns against hand computations."""

from __future__ import annotations

import numpy as np
import pytest

from glider_rl.buffer import NStep, ReplayBuffer, Transition


def t(i: float) -> Transition:
    return Transition(np.full(3, i, np.float32), np.full(2, i, np.float32), i, np.full(3, i + 1, np.float32), 0.9)


def test_ring_wraps_and_overwrites_the_oldest() -> None:
    buffer = ReplayBuffer(5, 3, 2)
    buffer.add_many([t(i) for i in range(7)])
    assert buffer.size == 5 and buffer.position == 2
    np.testing.assert_array_equal(buffer.reward[:, 0], [5, 6, 2, 3, 4])


def test_samples_only_filled_slots() -> None:
    buffer = ReplayBuffer(100, 3, 2)
    buffer.add_many([t(i) for i in (10, 20, 30)])
    batch = buffer.sample(1000, np.random.default_rng(0))
    assert set(batch.reward[:, 0].tolist()) == {10.0, 20.0, 30.0}
    assert batch.obs.shape == (1000, 3) and batch.discount.shape == (1000, 1)
    with pytest.raises(ValueError, match="empty replay buffer"):
        ReplayBuffer(4, 3, 2).sample(1, np.random.default_rng(0))


def test_state_dict_round_trip() -> None:
    buffer = ReplayBuffer(5, 3, 2)
    buffer.add_many([t(i) for i in range(7)])
    copy = ReplayBuffer(5, 3, 2)
    copy.load_state_dict(buffer.state_dict())
    np.testing.assert_array_equal(copy.next_obs, buffer.next_obs)
    assert (copy.size, copy.position) == (5, 2)


def test_n_step_returns_by_hand() -> None:
    nstep = NStep(3, gamma=0.5)
    s = [np.full(1, i, np.float32) for i in range(5)]
    a = np.zeros(2, np.float32)
    assert nstep.push(s[0], a, 1.0, s[1], False, False) == []
    assert nstep.push(s[1], a, 2.0, s[2], False, False) == []
    (first,) = nstep.push(s[2], a, 3.0, s[3], False, False)
    assert first.reward == pytest.approx(1 + 0.5 * 2 + 0.25 * 3) and first.discount == pytest.approx(0.125)
    assert first.obs[0] == 0 and first.next_obs[0] == 3
    rest = nstep.push(s[3], a, 4.0, s[4], True, False)
    assert [r.reward for r in rest] == pytest.approx([2 + 0.5 * 3 + 0.25 * 4, 3 + 0.5 * 4, 4.0])
    assert all(r.discount == 0.0 for r in rest)
    (one,) = NStep(1, 0.9).push(s[0], a, 1.0, s[1], False, True)  # truncated: bootstrapped
    assert one.discount == pytest.approx(0.9)
