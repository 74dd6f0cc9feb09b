"""DDPG networks, soft update, batch-norm discipline, the update's losses and checkpoints."""

from __future__ import annotations

import copy
import io

import numpy as np
import pytest
import torch

from glider_rl.rl.buffer import ReplayBuffer, Transition
from glider_rl.rl.ddpg import DDPG, Actor, CheckpointError, Critic, DDPGConfig, DDPGPolicy, polyak_update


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


@pytest.mark.parametrize(("name", "observation", "floor_km"),
                         [("ddpg", "navigation", 146.0), ("ddpg_lc1", "state", 120.0),
                          ("robust-dagger", "navigation", 150.0), ("robust-limit", "navigation", 150.0)])
def test_shipped_policy_is_small_and_glides_to_the_ground(name: str, observation: str, floor_km: float) -> None:
    """A shipped actor, flown through the env for a whole LC1 glide: it reaches the ground on course, and far
    (lqr flies 129.5 km and lqr-glide 142.6 km here; a collapsed policy would end far short, and ddpg's floor is
    above lqr-glide's: it holds only if the policy pulls up and floats near the ground)."""
    from pathlib import Path

    from glider_rl.envs.glider_env import GliderEnv
    from glider_rl.evaluation.rollout import fly

    shipped = Path(__file__).resolve().parents[1] / "results" / "policies" / f"{name}.pt"
    assert shipped.stat().st_size < 5 * 2**20
    summary = fly(GliderEnv(launch="LC1", observation=observation), DDPGPolicy.load(shipped), seed=0).summary
    assert summary.termination == "ground" and abs(summary.crosstrack_km) < 1.0
    assert summary.range_km > floor_km


def _batch(seed: int = 0):
    return filled_buffer(seed=seed).sample(64, np.random.default_rng(seed))


def test_critic_warm_up_moves_the_target_critics_by_tau() -> None:
    agent = DDPG(11, 2, DDPGConfig(hidden=(32, 32), input_norm="none"), seed=0)
    target_before = [p.detach().clone() for p in agent.critics_target.parameters()]
    actor_target_before = [p.detach().clone() for p in agent.actor_target.parameters()]
    agent.update(_batch(), train_actor=False)
    for online, target, before in zip(agent.critics.parameters(), agent.critics_target.parameters(), target_before,
                                      strict=True):
        torch.testing.assert_close(target, 0.995 * before + 0.005 * online, rtol=1e-6, atol=1e-7)
    for p, before in zip(agent.actor_target.parameters(), actor_target_before, strict=True):
        torch.testing.assert_close(p, before, rtol=0, atol=0)  # the actor is not trained: its target stays


def test_the_agent_leaves_torch_global_random_state_alone() -> None:
    torch.manual_seed(123)
    expected = torch.rand(3)
    torch.manual_seed(123)
    a = DDPG(11, 2, DDPGConfig(hidden=(32, 32), td3=True), seed=7)
    a.update(_batch(), train_actor=True)
    assert torch.equal(torch.rand(3), expected)
    b = DDPG(11, 2, DDPGConfig(hidden=(32, 32), td3=True), seed=7)
    for p, q in zip(DDPG(11, 2, DDPGConfig(hidden=(32, 32), td3=True), seed=7).actor.parameters(),
                    b.actor.parameters(), strict=True):
        assert torch.equal(p, q)  # the seed alone sets the networks


def test_the_agent_generator_is_checkpointed() -> None:
    config = DDPGConfig(hidden=(32, 32), td3=True)
    a = DDPG(11, 2, config, seed=1)
    a.update(_batch(0))
    b = DDPG(11, 2, config, seed=99)
    saved = io.BytesIO()
    torch.save(a.state_dict(), saved)  # through bytes, as a checkpoint: a live state dict shares Adam's step tensors
    saved.seek(0)
    b.load_state_dict(torch.load(saved, weights_only=True))
    a.update(_batch(1))
    b.update(_batch(1))
    for p, q in zip(a.critics.parameters(), b.critics.parameters(), strict=True):
        assert torch.equal(p, q)  # the same target noise drawn after the load


def test_bc_weight_is_one_over_td3_bc_alpha() -> None:
    """The agent's actor loss is w times TD3+BC's (-alpha Q/mean|Q| + MSE) at alpha = 1/w, computed here from the
    actor before the step and the critic the step used (the critic moves first; the actor step leaves it)."""
    weight = 2.5
    batch = _batch()
    agent = DDPG(11, 2, DDPGConfig(hidden=(32, 32), input_norm="none", bc_weight=weight), seed=0)
    actor_before = copy.deepcopy(agent.actor)
    reported = agent.update(batch)["actor_loss"]
    with torch.no_grad():
        action = actor_before(batch.obs)
        q = agent.critics[0](batch.obs, action)
        alpha = 1.0 / weight
        td3_bc = -alpha * q.mean() / q.abs().mean() + torch.nn.functional.mse_loss(action, batch.advice)
    assert reported == pytest.approx(weight * float(td3_bc), rel=1e-5)
    assert reported != pytest.approx(float(td3_bc), rel=1e-2)  # the factor w is there, not a plain TD3+BC loss
    assert any(not torch.equal(p, q) for p, q in zip(agent.actor.parameters(), actor_before.parameters(),
                                                     strict=True))


def test_the_cloning_term_regresses_the_advice_not_the_action() -> None:
    """A demonstrator's advice in the batch pulls the actor to it, not to the (noisy, own) actions taken."""
    batch = _batch()
    batch = batch._replace(action=torch.full_like(batch.action, 0.5), advice=torch.full_like(batch.action, -0.5))
    agent = DDPG(11, 2, DDPGConfig(hidden=(32, 32), input_norm="none", bc_weight=1e3, actor_lr=1e-2, td3=False),
                 seed=0)
    for _ in range(300):
        agent.update(batch)
    with torch.no_grad():
        assert agent.actor(batch.obs).mean().item() == pytest.approx(-0.5, abs=0.05)


def test_fused_adam_takes_the_same_steps_to_rounding() -> None:
    """fused_adam swaps the optimiser's kernel, not its maths: 20 updates from one seed agree with the foreach
    kernel's to float32 rounding, and the checkpoint's config says which kernel ran."""
    agents = [DDPG(11, 2, DDPGConfig(hidden=(32, 32), td3=True, fused_adam=fused), seed=3) for fused in (False, True)]
    for i in range(20):
        for agent in agents:
            agent.update(_batch(i))
    foreach, fused = agents
    assert fused.actor_opt.defaults["fused"] and fused.critic_opt.defaults["fused"]
    assert foreach.actor_opt.defaults["foreach"] and not foreach.actor_opt.defaults["fused"]
    for p, q in zip(foreach.critics.parameters(), fused.critics.parameters(), strict=True):
        torch.testing.assert_close(q, p, rtol=1e-4, atol=1e-5)
    assert fused.state_dict()["config"]["fused_adam"] is True
