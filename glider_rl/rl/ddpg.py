"""DDPG (Lillicrap et al. 2016) with the paper's architecture and hyperparameters (Sec. 2.3).

Read top to bottom: the config, the networks, the agent's act and
update steps, the checkpoint, and the Policy used for evaluation. The update is

    y      = r + discount * Q'(s', mu'(s'))                 (discount = gamma, 0 at termination)
    L_Q    = mean (Q(s, a) - y)^2                           (critic)
    L_mu   = -mean Q(s, mu(s))                              (actor)
    theta' <- tau theta + (1 - tau) theta'                   (soft target update)

Options off by default keep the paper's configuration reproducible: TD3's twin critics,
target smoothing and delayed actor (``td3=True``), a running observation normaliser in
place of batch normalisation (``input_norm="running"``), and n-step returns (``n_step``).
"""

from __future__ import annotations

import copy
import math
import zipfile
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from glider_rl.envs.observations import (
    EXTENDED_FEATURE_NAMES,
    FEATURE_NAMES,
    GUIDANCE_FEATURE_NAMES,
    NAVIGATION_FEATURE_NAMES,
    OBSERVATIONS,
    TARGET_FEATURE_NAMES,
    feature_names,
    features,
)
from glider_rl.rl.buffer import Batch

INPUT_NORMS = ("batchnorm", "running", "none")


class CheckpointError(RuntimeError):
    """A missing, corrupt or incompatible checkpoint."""


@dataclass(frozen=True)
class DDPGConfig:
    """Agent hyperparameters; defaults are the paper's (Sec. 2.3) unless marked."""

    hidden: tuple[int, int] = (400, 300)  # Sec. 2.3: actor and critic 400-300, relu, tanh output
    actor_lr: float = 1e-3  # Sec. 2.3
    critic_lr: float = 1e-3  # Sec. 2.3
    betas: tuple[float, float] = (0.9, 0.999)  # Sec. 2.3: Adam moments
    buffer_size: int = 1_000_000  # Sec. 2.3
    batch_size: int = 64  # Sec. 2.3
    gamma: float = 0.95  # Sec. 2.3
    tau: float = 0.005  # Sec. 2.3
    exploration_sigma: float = 0.25  # Sec. 2.3: Gaussian action noise
    input_norm: str = "batchnorm"  # Sec. 2.3: "batch normalization ... before feeding the data"
    td3: bool = False  # option: twin critics, target smoothing, delayed actor (Fujimoto et al. 2018)
    target_noise: float = 0.2  # TD3 only
    target_noise_clip: float = 0.5  # TD3 only
    policy_delay: int = 2  # TD3 only
    n_step: int = 1  # option: n-step returns
    action_scale: float = 1.0  # option: env action = action_scale * actor output (1: the full fin travel)
    # option: a behaviour-cloning term (TD3+BC, Fujimoto & Gu 2021). The actor loss is
    # -Q/mean|Q| + bc_weight * MSE(pi(s), a): bc_weight is 1/alpha of TD3+BC's
    # -alpha Q/mean|Q| + MSE, so TD3+BC's alpha = 2.5 is bc_weight = 0.4 (and bc_weight 2.5 is alpha 0.4).
    bc_weight: float = 0.0
    # option: torch's fused Adam kernel, about 20 % faster per update on the 2-core development CPU
    # (benchmarks/bench_train.py). It rounds differently from the default foreach kernel, with which the
    # shipped policies were trained, so it gives another run of the same seed.
    fused_adam: bool = False

    def validate(self) -> None:
        """ValueError naming the first field outside its range (the types are checked by the JSON reader)."""
        ranges = (
            ("hidden", all(n >= 1 for n in self.hidden), "layer widths >= 1"),
            ("actor_lr", self.actor_lr > 0.0, "> 0"), ("critic_lr", self.critic_lr > 0.0, "> 0"),
            ("betas", all(0.0 <= b < 1.0 for b in self.betas), "in [0, 1)"),
            ("buffer_size", self.buffer_size >= self.batch_size, f">= batch_size ({self.batch_size})"),
            ("batch_size", self.batch_size >= 1, ">= 1"),
            ("gamma", 0.0 <= self.gamma < 1.0, "in [0, 1)"),
            ("tau", 0.0 < self.tau <= 1.0, "in (0, 1]"),
            ("exploration_sigma", self.exploration_sigma >= 0.0, ">= 0"),
            ("input_norm", self.input_norm in INPUT_NORMS, f"one of {', '.join(INPUT_NORMS)}"),
            ("target_noise", self.target_noise >= 0.0, ">= 0"),
            ("target_noise_clip", self.target_noise_clip >= 0.0, ">= 0"),
            ("policy_delay", self.policy_delay >= 1, ">= 1"),
            ("n_step", self.n_step >= 1, ">= 1"),
            ("action_scale", 0.0 < self.action_scale <= 1.0, "in (0, 1]"),
            ("bc_weight", self.bc_weight >= 0.0, ">= 0"),
        )
        for name, ok, expected in ranges:
            if not ok:
                raise ValueError(f"config field agent.{name} must be {expected}, got {getattr(self, name)!r}")


class RunningNorm(nn.Module):
    """Observation normaliser from running mean and variance (the ``input_norm="running"`` option)."""

    def __init__(self, dim: int) -> None:
        super().__init__()
        self.register_buffer("mean", torch.zeros(dim))
        self.register_buffer("var", torch.ones(dim))
        self.register_buffer("count", torch.tensor(1e-4))

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        """Chan et al.'s parallel update with a batch ``x``."""
        n, mean, var = x.shape[0], x.mean(0), x.var(0, unbiased=False)
        total = self.count + n
        delta = mean - self.mean
        self.var.copy_((self.var * self.count + var * n + delta**2 * self.count * n / total) / total)
        self.mean.add_(delta * n / total)
        self.count.copy_(total)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.clamp((x - self.mean) / torch.sqrt(self.var + 1e-8), -10.0, 10.0)


def _input_norm(kind: str, dim: int) -> nn.Module:
    if kind not in INPUT_NORMS:
        raise ValueError(f"unknown input_norm {kind!r}; valid: {', '.join(INPUT_NORMS)}")
    return {"batchnorm": lambda: nn.BatchNorm1d(dim), "running": lambda: RunningNorm(dim),
            "none": nn.Identity}[kind]()


class Actor(nn.Module):
    """mu(s): input norm, 400-300 relu, tanh output in [-1, 1] (Sec. 2.3)."""

    def __init__(self, obs_dim: int, act_dim: int, config: DDPGConfig) -> None:
        super().__init__()
        h1, h2 = config.hidden
        self.norm = _input_norm(config.input_norm, obs_dim)
        self.net = nn.Sequential(nn.Linear(obs_dim, h1), nn.ReLU(), nn.Linear(h1, h2), nn.ReLU(),
                                 nn.Linear(h2, act_dim), nn.Tanh())

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.net(self.norm(obs))


class Critic(nn.Module):
    """Q(s, a): the state normalised, joined by the action, 400-300 relu, linear output."""

    def __init__(self, obs_dim: int, act_dim: int, config: DDPGConfig) -> None:
        super().__init__()
        h1, h2 = config.hidden
        self.norm = _input_norm(config.input_norm, obs_dim)
        self.net = nn.Sequential(nn.Linear(obs_dim + act_dim, h1), nn.ReLU(), nn.Linear(h1, h2), nn.ReLU(),
                                 nn.Linear(h2, 1))

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.net(torch.cat([self.norm(obs), action], dim=1))


@torch.no_grad()
def polyak_update(source: nn.Module | list[torch.Tensor], target: nn.Module | list[torch.Tensor], tau: float,
                  source_buffers: list[torch.Tensor] | None = None,
                  target_buffers: list[torch.Tensor] | None = None) -> None:
    """theta' <- tau theta + (1 - tau) theta'; batch-norm statistics are copied (as SB3 does).

    Takes modules, or their parameter lists (and buffer lists) gathered once, which saves
    walking the module tree on every update.
    """
    if isinstance(source, nn.Module):
        source_buffers, target_buffers = list(source.buffers()), list(target.buffers())
        source, target = list(source.parameters()), list(target.parameters())
    torch._foreach_mul_(target, 1.0 - tau)
    torch._foreach_add_(target, source, alpha=tau)
    for b, b_target in zip(source_buffers or [], target_buffers or [], strict=True):
        b_target.copy_(b)


def _set_training(norms: list[nn.Module], training: bool) -> None:
    """Train/eval mode for the layers where it matters (batch norm), without walking the tree."""
    for m in norms:
        m.training = training


class DDPG:
    """The agent: networks, target networks, optimisers and the noise generator."""

    def __init__(self, obs_dim: int, act_dim: int, config: DDPGConfig | None = None, seed: int = 0) -> None:
        self.config = cfg = config or DDPGConfig()
        self.obs_dim, self.act_dim = obs_dim, act_dim
        self.rng = np.random.default_rng(seed)  # exploration noise and minibatch sampling
        # The agent's own torch generator (TD3's target noise), saved in checkpoints; the networks are
        # initialised from ``seed`` without touching torch's global generator, which belongs to the caller.
        self.generator = torch.Generator().manual_seed(seed)
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            self.actor = Actor(obs_dim, act_dim, cfg)
            self.critics = nn.ModuleList([Critic(obs_dim, act_dim, cfg) for _ in range(2 if cfg.td3 else 1)])
        self.actor_target, self.critics_target = copy.deepcopy(self.actor), copy.deepcopy(self.critics)
        for net in (self.actor_target, self.critics_target):
            net.eval()  # targets only ever evaluate: their statistics come from the online nets
        # foreach: one kernel per step over all parameters; fused (fused_adam): one fused kernel
        kernel = {"fused": True} if cfg.fused_adam else {"foreach": True}
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=cfg.actor_lr, betas=cfg.betas, **kernel)
        self.critic_opt = torch.optim.Adam(self.critics.parameters(), lr=cfg.critic_lr, betas=cfg.betas, **kernel)
        self.updates = 0
        self._obs_t = torch.zeros(1, obs_dim)  # reused by act()
        # gathered once: walking the module tree on every update costs more than the Adam step
        self._pairs = [(list(a.parameters()), list(b.parameters()), list(a.buffers()), list(b.buffers()))
                       for a, b in ((self.actor, self.actor_target), (self.critics, self.critics_target))]
        self._critic_params = list(self.critics.parameters())
        self._actor_norms = [m for m in self.actor.modules() if isinstance(m, nn.BatchNorm1d)]
        self._critic_norms = [m for m in self.critics.modules() if isinstance(m, nn.BatchNorm1d)]

    # ----------------------------------------------------------------- acting
    @torch.inference_mode()
    def act(self, obs: np.ndarray, explore: bool) -> np.ndarray:
        """mu(s) for one feature vector, plus Gaussian noise when exploring; in [-1, 1].

        This is the actor's own action; the env gets ``action_scale`` times it.
        """
        _set_training(self._actor_norms, False)  # acting must not move batch-norm statistics
        self._obs_t[0] = torch.from_numpy(obs)
        action = self.actor(self._obs_t)[0].numpy()
        if explore:
            action = action + self.rng.normal(0.0, self.config.exploration_sigma, size=self.act_dim)
        return np.clip(action, -1.0, 1.0).astype(np.float32)

    def observe(self, obs: np.ndarray) -> None:
        """Feed new observations to a running normaliser (no-op for batch norm)."""
        if self.config.input_norm == "running":
            batch = torch.from_numpy(np.asarray(obs, dtype=np.float32))
            for net in (self.actor, *self.critics):
                net.norm.update(batch)

    # ----------------------------------------------------------------- learning
    def pretrain_actor(self, batch: Batch, optimiser: torch.optim.Optimizer) -> float:
        """One behaviour-cloning step: the actor regresses the batch's advice (the demonstrator's actions), with
        ``optimiser`` (the actor's own ``actor_opt`` in pretraining, a fresh one in a DAgger refit)."""
        self.actor.train()
        loss = nn.functional.mse_loss(self.actor(batch.obs), batch.advice)
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        polyak_update(self.actor, self.actor_target, 1.0)
        return float(loss.detach())

    def update(self, batch: Batch, train_actor: bool = True) -> dict[str, float]:
        """One gradient step of the critic(s), and of the actor every ``policy_delay`` steps (TD3).

        ``train_actor=False`` evaluates the current actor only (critic warm-up after pretraining).
        The cloning term (``bc_weight``) regresses ``batch.advice``: the batch's own actions
        (TD3+BC), or a demonstrator's at the same states.
        """
        cfg = self.config
        with torch.no_grad():
            next_action = self.actor_target(batch.next_obs)
            if cfg.td3:
                noise = (torch.randn(next_action.shape, generator=self.generator) * cfg.target_noise).clamp(
                    -cfg.target_noise_clip, cfg.target_noise_clip)
                next_action = (next_action + noise).clamp(-1.0, 1.0)
            next_q = torch.min(torch.stack([q(batch.next_obs, next_action) for q in self.critics_target]), dim=0)[0]
            y = batch.reward + batch.discount * next_q
        _set_training(self._critic_norms, True)
        critic_loss = sum(nn.functional.mse_loss(q(batch.obs, batch.action), y) for q in self.critics)
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()
        self.updates += 1
        losses = {"critic_loss": float(critic_loss.detach())}
        delayed = not cfg.td3 or self.updates % cfg.policy_delay == 0
        if not train_actor and delayed:  # critic warm-up: the targets follow the critics, or they stay random
            polyak_update(*self._pairs[1][:2], cfg.tau, *self._pairs[1][2:])
        if train_actor and delayed:
            _set_training(self._actor_norms, True)
            _set_training(self._critic_norms, False)  # the actor's loss reads Q without moving its statistics
            for p in self._critic_params:  # dQ/da only: no critic weight gradients to compute
                p.requires_grad_(False)
            action = self.actor(batch.obs)
            q = self.critics[0](batch.obs, action)
            if cfg.bc_weight > 0.0:  # TD3+BC: Q normalised by its scale, plus the cloning term
                actor_loss = -q.mean() / q.abs().mean().detach() + cfg.bc_weight * nn.functional.mse_loss(
                    action, batch.advice)
            else:
                actor_loss = -q.mean()
            self.actor_opt.zero_grad(set_to_none=True)
            actor_loss.backward()
            for p in self._critic_params:
                p.requires_grad_(True)
            self.actor_opt.step()
            for pair in self._pairs:
                polyak_update(*pair[:2], cfg.tau, *pair[2:])
            losses["actor_loss"] = float(actor_loss.detach())
        return losses

    # ----------------------------------------------------------------- checkpoint
    def state_dict(self) -> dict[str, Any]:
        return {
            "config": asdict(self.config), "obs_dim": self.obs_dim, "act_dim": self.act_dim,
            "actor": self.actor.state_dict(), "critics": self.critics.state_dict(),
            "actor_target": self.actor_target.state_dict(), "critics_target": self.critics_target.state_dict(),
            "actor_opt": self.actor_opt.state_dict(), "critic_opt": self.critic_opt.state_dict(),
            "rng": self.rng.bit_generator.state, "torch_rng": self.generator.get_state(), "updates": self.updates,
        }

    def load_state_dict(self, state: dict[str, Any]) -> None:
        for name in ("actor", "critics", "actor_target", "critics_target", "actor_opt", "critic_opt"):
            getattr(self, name).load_state_dict(state[name])
        self.rng.bit_generator.state = state["rng"]
        self.generator.set_state(state["torch_rng"])
        self.updates = int(state["updates"])



def config_from_dict(data: dict[str, Any]) -> DDPGConfig:
    """A DDPGConfig from JSON or a checkpoint, where its tuples came back as lists."""
    return DDPGConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})


def _first_line(error: Exception) -> str:
    """The first line of an error's message (torch's can run to a page)."""
    return (str(error).strip().splitlines() or [type(error).__name__])[0]


def load_checkpoint(path: str | Path) -> dict[str, Any]:
    """A checkpoint written by glider-train, or CheckpointError naming the file and the problem."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    if not zipfile.is_zipfile(path):  # torch's own message for this advises weights_only=False: never here
        raise CheckpointError(f"checkpoint {path} is corrupt or not a glider-train checkpoint (not a torch zip "
                              "archive)")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises several types for a damaged zip or pickle
        raise CheckpointError(f"checkpoint {path} is corrupt or not a glider-train checkpoint: "
                              f"{_first_line(error)}") from None
    if not isinstance(state, dict) or "agent" not in state:
        raise CheckpointError(f"checkpoint {path} is not a glider-train checkpoint (no 'agent' entry)")
    return state


class DDPGPolicy:
    """A trained actor as a :class:`~glider_rl.controllers.policy.Policy` over GliderEnv's 12-state observation."""

    def __init__(self, actor: Actor, course_deg: float = 0.0, action_scale: float = 1.0) -> None:
        self.actor = actor.eval()
        self.course_rad = math.radians(course_deg)
        self.action_scale = action_scale
        self._obs_t = torch.zeros(1, actor.net[0].in_features)
        self.guidance = actor.net[0].in_features == len(GUIDANCE_FEATURE_NAMES)  # a commanding policy's inputs

    @classmethod
    def load(cls, path: str | Path, course_deg: float = 0.0) -> DDPGPolicy:
        """The actor of ``path`` (``best.pt`` / ``last.pt`` / a shipped policy)."""
        return cls.from_checkpoint(load_checkpoint(path), path, course_deg)

    @classmethod
    def from_checkpoint(cls, state: dict[str, Any], path: str | Path, course_deg: float = 0.0) -> DDPGPolicy:
        """The actor of a checkpoint already read by :func:`load_checkpoint` (``path`` names it in errors)."""
        agent = state["agent"]
        try:
            config = config_from_dict(agent["config"])
            actor = Actor(int(agent["obs_dim"]), int(agent["act_dim"]), config)
            actor.load_state_dict(agent["actor"])
        except (KeyError, RuntimeError, TypeError, ValueError) as error:
            raise CheckpointError(f"checkpoint {path} does not match this DDPG: {_first_line(error)}") from None
        if actor.net[0].in_features not in {*(len(feature_names(mode)) for mode in OBSERVATIONS),
                                            len(TARGET_FEATURE_NAMES), len(GUIDANCE_FEATURE_NAMES)}:
            raise CheckpointError(f"checkpoint {path} expects {actor.net[0].in_features} inputs, not the "
                                  f"{len(FEATURE_NAMES)} features {FEATURE_NAMES} (or the "
                                  f"{len(EXTENDED_FEATURE_NAMES)} with the extended observation, "
                                  f"{len(NAVIGATION_FEATURE_NAMES)} with navigation, "
                                  f"{len(TARGET_FEATURE_NAMES)} for the target task, "
                                  f"{len(GUIDANCE_FEATURE_NAMES)} commanding the LQR)")
        return cls(actor, course_deg, config.action_scale)

    def reset(self) -> None:
        """Stateless: nothing to clear."""

    @torch.no_grad()
    def __call__(self, obs: np.ndarray) -> np.ndarray:
        self._obs_t[0] = torch.from_numpy(features(obs, self.course_rad, self.guidance))
        return self.actor(self._obs_t)[0].numpy() * np.float32(self.action_scale)
