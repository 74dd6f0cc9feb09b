"""DDPG networks, soft update, batch-norm discipline, features and checkpoints."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from glider_rl.buffer import ReplayBuffer, Transition
from glider_rl.ddpg import (
    DDPG,
    Actor,
    CheckpointError,
    Critic,
    DDPGConfig,
    DDPGPolicy,
    features,
    polyak_update,
)


def filled_buffer(n: int = 500, seed: int = 0) -> ReplayBuffer:
    rng = np.random.default_rng(seed)
    buffer = ReplayBuffer(1000, 11, 2)
    buffer.add_many([Transition(rng.normal(5.0, 3.0, 11).astype(np.float32), rng.uniform(-1, 1, 2).astype(np.float32),
                                float(rng.normal()), rng.normal(5.0, 3.0, 11).astype(np.float32), 0.95)
                     for _ in range(n)])
    return buffer


def test_shapes_and_bounds() -> None:
    cfg = DDPGConfig()
    actor, critic = Actor(11, 2, cfg).eval(), Critic(11, 2, cfg).eval()
    assert [m.out_features for m in actor.net if isinstance(m, torch.nn.Linear)] == [400, 300, 2]
    obs = torch.randn(32, 11) * 1e4
    action = actor(obs)
    assert action.shape == (32, 2) and action.abs().max() <= 1.0
    assert critic(obs, action).shape == (32, 1)


def test_soft_update_moves_targets_by_exactly_tau() -> None:
    source, target = torch.nn.Linear(3, 2), torch.nn.Linear(3, 2)
    with torch.no_grad():
        for p in source.parameters():
            p.fill_(1.0)
        for p in target.parameters():
            p.fill_(0.0)
    polyak_update(source, target, 0.005)
    assert all(torch.equal(p, torch.full_like(p, 0.005)) for p in target.parameters())


def test_batch_norm_statistics_move_only_in_training_passes() -> None:
    agent = DDPG(11, 2, DDPGConfig(), seed=0)
    buffer, rng = filled_buffer(), np.random.default_rng(1)
    before = agent.actor.norm.running_mean.clone()
    for _ in range(20):
        agent.act(np.full(11, 100.0, np.float32), explore=True)
    assert torch.equal(agent.actor.norm.running_mean, before)
    for _ in range(7):
        agent.update(buffer.sample(64, rng))
    # one train-mode pass per update: neither the target nets nor the actor's loss moved them
    assert int(agent.critics[0].norm.num_batches_tracked) == 7
    assert int(agent.actor.norm.num_batches_tracked) == 7
    assert torch.equal(agent.critics_target[0].norm.running_mean, agent.critics[0].norm.running_mean)
    assert float(agent.actor.norm.running_mean.mean()) == pytest.approx(5.0 * (1 - 0.9**7), rel=0.2)


def test_td3_option_has_twin_critics_and_delays_the_actor() -> None:
    agent = DDPG(11, 2, DDPGConfig(td3=True), seed=0)
    buffer, rng = filled_buffer(), np.random.default_rng(1)
    losses = [agent.update(buffer.sample(64, rng)) for _ in range(4)]
    assert len(agent.critics) == 2
    assert ["actor_loss" in x for x in losses] == [False, True, False, True]


def test_features_wrap_heading_and_rotate_position() -> None:
    obs = np.zeros(12, np.float32)
    obs[5], obs[10], obs[11] = 2 * math.pi - 0.1, 1000.0, -50.0
    x = features(obs, 0.0)
    assert x.shape == (11,) and x[5] == pytest.approx(-0.1, abs=1e-6) and x[10] == pytest.approx(-50.0)
    assert features(obs, math.pi / 2)[10] == pytest.approx(-1000.0, rel=1e-6)


def test_bad_checkpoints_raise_checkpoint_error(tmp_path) -> None:
    with pytest.raises(CheckpointError, match="does not exist"):
        DDPGPolicy.load(tmp_path / "missing.pt")
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(b"not a zip archive")
    with pytest.raises(CheckpointError, match="corrupt"):
        DDPGPolicy.load(corrupt)
    other = tmp_path / "other.pt"
    torch.save({"weights": torch.zeros(3)}, other)
    with pytest.raises(CheckpointError, match="no 'agent' entry"):
        DDPGPolicy.load(other)


def test_shipped_policy_is_small_and_flies_its_first_step() -> None:
    from pathlib import Path

    from glider_rl.env import GliderEnv

    shipped = Path(__file__).resolve().parents[1] / "results" / "policies" / "ddpg_lc1.pt"
    assert shipped.stat().st_size < 5 * 2**20
    policy = DDPGPolicy.load(shipped)
    obs, _ = GliderEnv(launch="LC1").reset(seed=0)
    action = policy(obs)
    assert action.shape == (2,) and np.all(np.abs(action) <= policy.action_scale)
