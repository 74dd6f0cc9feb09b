"""Replay buffer ring, sampling and n-step returns against hand computations."""

from __future__ import annotations

import numpy as np
import pytest

from glider_rl.rl.buffer import Feeder, NStep, ReplayBuffer, Step, Transition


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


def test_advice_defaults_to_the_action_and_survives_rollback() -> None:
    buffer = ReplayBuffer(3, 3, 2)
    buffer.add_many([t(1), t(2)._replace(advice=np.full(2, -7.0, np.float32))])
    np.testing.assert_array_equal(buffer.advice[:2], [[1, 1], [-7, -7]])
    buffer.mark()
    buffer.add_many([t(3), t(4)])  # the second overwrites slot 0
    buffer.rollback()
    np.testing.assert_array_equal(buffer.advice[:2], [[1, 1], [-7, -7]])
    assert (buffer.size, buffer.position) == (2, 2)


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


def step(i: int) -> Step:
    a = np.full(2, i, np.float32)
    return Step(np.full(3, i, np.float32), a, float(i), np.full(3, i + 1, np.float32), False, i % 7 == 6, -a)


def test_the_feeder_lands_whole_chunks_and_earns_fractional_updates() -> None:
    feeder = Feeder(ReplayBuffer(100, 3, 2), NStep(2, 0.5), chunk_size=4, updates_per_step=0.375)
    landed = [feeder.push(step(i)) for i in range(9)]
    assert [len(c) for c in landed] == [0, 0, 0, 0, 4, 0, 0, 0, 4]  # 2-step returns wait a step; step 6 truncates
    assert feeder.buffer.size == 8 and [feeder.earn(4) for _ in range(5)] == [1, 2, 1, 2, 1]  # 1.5 a chunk
    np.testing.assert_array_equal(feeder.buffer.advice[:2], [[0, 0], [-1, -1]])


def test_a_feeder_restored_mid_chunk_feeds_the_same_bits() -> None:
    whole = Feeder(ReplayBuffer(100, 3, 2), NStep(3, 0.9), chunk_size=5, updates_per_step=0.7)
    half = Feeder(ReplayBuffer(100, 3, 2), NStep(3, 0.9), chunk_size=5, updates_per_step=0.7)
    for i in range(8):
        whole.push(step(i)), half.push(step(i))
    whole.earn(3), half.earn(3)
    state = half.state_dict()
    resumed = Feeder(ReplayBuffer(100, 3, 2), NStep(3, 0.9), chunk_size=5, updates_per_step=0.7)
    resumed.buffer.load_state_dict(half.buffer.state_dict())
    resumed.load_state_dict(state)
    for i in range(8, 20):
        whole.push(step(i)), resumed.push(step(i))
    assert whole.earn(5) == resumed.earn(5)
    for name, column in whole.buffer.state_dict().items():
        np.testing.assert_array_equal(resumed.buffer.state_dict()[name], column, err_msg=name)
