"""The training loop behind ``glider-train``: exploration, calibration, chunked learning, checkpoints.

The run (Secs. 2.3, 2.4 and Fig. 8): random actions fill the buffer first (the
exploration phase), and with the paper's reward that data calibrates the penalty weights
(eq. 7). From then on the agent acts with Gaussian noise. Transitions go into the buffer in
chunks, and after each chunk the agent makes ``updates_per_step`` updates per transition.
Every ``eval_interval`` episodes a noise-free evaluation decides ``best.pt``. ``last.pt`` is
written every ``checkpoint_interval`` episodes and on Ctrl-C, always atomically;
``learning_curve.png`` (Fig. 8's analogue) when the run ends or is interrupted.
"""

from __future__ import annotations

import dataclasses
import json
import math
import signal
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import torch

from glider_rl.buffer import NStep, ReplayBuffer, Transition
from glider_rl.ddpg import DDPG, FEATURE_NAMES, DDPGConfig, DDPGPolicy, config_from_dict, features, load_checkpoint
from glider_rl.env import Dispersion, GliderEnv
from glider_rl.plots import plot_learning_curve
from glider_rl.records import atomic_write, run_metadata, write_json, write_text
from glider_rl.reward import PAPER_PENALTY_TERMS, PaperReward, calibrate_paper_weights
from glider_rl.rollout import fly

PROGRESS_COLUMNS = ("kind", "episode", "env_steps", "return", "range_km", "crosstrack_km", "flight_time_s",
                    "termination", "wall_s")
EXPLORATIONS = ("random", "lqr")
EVAL_SEED = 1_000_000  # evaluation episodes use seeds EVAL_SEED + i, never drawn in training


@dataclass(frozen=True)
class TrainConfig:
    """One training run. Budget: ``episodes`` or ``steps`` (env steps), whichever is given."""

    launch: str = "LC1"
    condition: str = "calm"
    reward: str = "paper"  # eqs. (7)-(8)
    episodes: int | None = None
    steps: int | None = None
    seed: int = 0
    exploration_steps: int = 10_000  # Sec. 3: random actions before learning; paper gives no count
    exploration: str = "random"  # Sec. 3: "random"; option "lqr": the LQR's glides (plus demo_noise) as demonstrations
    demo_noise: float = 0.02  # Gaussian noise on the LQR's fin commands (env units) during "lqr" exploration
    demo_alpha_deg: tuple[float, ...] = ()  # "lqr" exploration: one LQR per alpha, in turn (empty: launch trim)
    pretrain_steps: int = 0  # option: behaviour-cloning steps of the actor, then as many critic-only steps
    chunk_size: int = 1_000  # Sec. 2.3: "data ... fed to the neural nets in chunks"; size not given
    updates_per_step: float = 1.0
    calibration_share: float = 0.01  # each eq. (7) term's share of the mean reward after calibration
    eval_interval: int = 10  # episodes between evaluations (Sec. 2.3: "the best model was saved")
    eval_episodes: int = 1
    best_metric: str = "return"  # what makes best.pt: evaluation "return" or "range_km"
    checkpoint_interval: int = 10  # episodes between last.pt writes
    max_flight_time_s: float = 1500.0
    dispersion: bool = False  # launch dispersions (env.Dispersion) in training episodes
    torch_threads: int = 1  # 2 make an update ~18 % faster on 2 cores but leave none for a second run
    agent: DDPGConfig = field(default_factory=DDPGConfig)

    def validate(self) -> None:
        if (self.episodes is None) == (self.steps is None):
            raise ValueError("give exactly one budget: episodes or steps")
        budget = self.episodes if self.episodes is not None else self.steps
        if budget <= 0:
            raise ValueError(f"the budget must be positive, got {budget}")
        if self.best_metric not in ("return", "range_km"):
            raise ValueError(f"unknown best_metric {self.best_metric!r}; valid: return, range_km")
        if self.exploration not in EXPLORATIONS:
            raise ValueError(f"unknown exploration {self.exploration!r}; valid: {', '.join(EXPLORATIONS)}")
        for name in ("exploration_steps", "chunk_size", "eval_interval", "checkpoint_interval", "torch_threads"):
            if getattr(self, name) < (0 if name == "exploration_steps" else 1):
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TrainConfig:
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"unknown config keys {unknown}; valid: {', '.join(sorted(known))}")
        agent = data.get("agent", {})
        agent_known = {f.name for f in dataclasses.fields(DDPGConfig)}
        if set(agent) - agent_known:
            valid = ", ".join(sorted(agent_known))
            raise ValueError(f"unknown agent keys {sorted(set(agent) - agent_known)}; valid: {valid}")
        fields = {k: tuple(v) if isinstance(v, list) else v for k, v in data.items() if k != "agent"}
        return cls(**{**fields, "agent": config_from_dict(agent)})


def episode_seed(seed: int, episode: int) -> int:
    """A well-mixed env seed per episode: a resumed run replays the same scenarios."""
    return int(np.random.SeedSequence([seed, episode]).generate_state(1)[0])


class Trainer:
    """Owns the env, the agent, the buffer and the run directory."""

    def __init__(self, config: TrainConfig, out: Path, save_buffer: bool = False) -> None:
        config.validate()
        self.config, self.out, self.save_buffer = config, out, save_buffer
        torch.set_num_threads(config.torch_threads)
        torch.use_deterministic_algorithms(True)
        self.env = self._make_env()
        self.eval_env = self._make_env(dispersion=False)
        self.course_rad = self.env.launch.heading_deg * math.pi / 180.0
        self.agent = DDPG(len(FEATURE_NAMES), 2, config.agent, seed=config.seed)
        self.buffer = ReplayBuffer(config.agent.buffer_size, len(FEATURE_NAMES), 2)
        self.nstep = NStep(config.agent.n_step, config.agent.gamma)
        self.explore_rng = np.random.default_rng([config.seed, 1])  # random actions of the exploration phase
        self.episode = 0
        self.env_steps = 0
        self.best_score = -math.inf
        self.reward_weights: list[float] | None = None  # eq. (7) weights after calibration
        self.rows: list[dict[str, Any]] = []
        self.wall_s = 0.0
        self._pending: list[tuple] = []  # exploration data held back until calibration
        self._chunk: list[Transition] = []
        self._update_debt = 0.0
        self._stop = False
        self._action_scale = np.float32(config.agent.action_scale)
        self._demonstrators: dict[float | None, Any] = {}

    def _make_env(self, dispersion: bool | None = None) -> GliderEnv:
        cfg = self.config
        disperse = cfg.dispersion if dispersion is None else dispersion
        return GliderEnv(launch=cfg.launch, condition=cfg.condition, reward=cfg.reward,
                         max_flight_time_s=cfg.max_flight_time_s, dispersion=Dispersion() if disperse else None)

    # ----------------------------------------------------------------- the loop
    def run(self, progress: bool = True) -> str:
        """Train to the budget or until Ctrl-C; returns "finished" or "interrupted"."""
        from tqdm import tqdm

        cfg = self.config
        total = cfg.episodes if cfg.episodes is not None else cfg.steps
        done_so_far = self.episode if cfg.episodes is not None else self.env_steps
        bar = tqdm(total=total, initial=done_so_far, unit="ep" if cfg.episodes else "step",
                   disable=not progress, dynamic_ncols=True)
        previous = signal.signal(signal.SIGINT, self._interrupt)
        started = time.perf_counter() - self.wall_s
        try:
            while not self._budget_spent() and not self._stop:
                steps_before = self.env_steps
                row = self._train_episode()
                self.wall_s = time.perf_counter() - started
                if row is None:
                    break
                row["wall_s"] = self.wall_s
                self.rows.append(row)
                bar.update(1 if cfg.episodes else self.env_steps - steps_before)
                bar.set_postfix_str(f"steps/s {self.env_steps / max(self.wall_s, 1e-9):.0f} "
                                    f"return {row['return']:.4g} range {row['range_km']:.1f} km")
                if self.episode % cfg.eval_interval == 0 and self.env_steps > cfg.exploration_steps:
                    self._evaluate()  # not while the actor is still untrained
                if self.episode % cfg.checkpoint_interval == 0:
                    self.save()
        finally:
            signal.signal(signal.SIGINT, previous)
            bar.close()
        self.wall_s = time.perf_counter() - started
        if not self._stop:
            self._evaluate()
        self.save()
        plot_learning_curve(self.out / "progress.csv", self.out / "learning_curve.png")
        return "interrupted" if self._stop else "finished"

    def _budget_spent(self) -> bool:
        cfg = self.config
        return self.episode >= cfg.episodes if cfg.episodes is not None else self.env_steps >= cfg.steps

    def _interrupt(self, signum: int, frame: Any) -> None:
        self._stop = True  # finish the current step, then save and leave

    def _train_episode(self) -> dict[str, Any] | None:
        obs, _ = self.env.reset(seed=episode_seed(self.config.seed, self.episode))
        x = features(obs, self.course_rad)
        total, info = 0.0, {}
        while True:
            if self.env_steps < self.config.exploration_steps:
                action = self._explore(obs)
            else:
                action = self.agent.act(x, explore=True)
            obs, reward, terminated, truncated, info = self.env.step(action * self._action_scale)
            x_next = features(obs, self.course_rad)
            self.env_steps += 1
            total += reward
            self._store(x, action, reward, x_next, terminated, truncated, info)
            x = x_next
            if terminated or truncated:
                break
            if self._stop:
                return None
        self.episode += 1
        return {"kind": "train", "episode": self.episode, "env_steps": self.env_steps, "return": total,
                "range_km": info["downrange_m"] / 1000.0, "crosstrack_km": info["crossrange_m"] / 1000.0,
                "flight_time_s": info["time_s"], "termination": info["termination"] or "truncated"}

    def _explore(self, obs: np.ndarray) -> np.ndarray:
        """An exploration-phase action in the actor's units: uniform random, or the LQR's plus noise."""
        if self.config.exploration == "random":
            return self.explore_rng.uniform(-1.0, 1.0, size=2).astype(np.float32)
        from glider_rl.lqr import LQRConfig, make_lqr

        alphas = self.config.demo_alpha_deg or (None,)
        alpha = alphas[self.episode % len(alphas)]
        if alpha not in self._demonstrators:
            self._demonstrators[alpha] = make_lqr("lqr", self.env.launch, LQRConfig(alpha_deg=alpha),
                                                  course_deg=math.degrees(self.course_rad))
        fins = self._demonstrators[alpha](obs) + self.explore_rng.normal(0.0, self.config.demo_noise, size=2)
        return np.clip(fins / self._action_scale, -1.0, 1.0).astype(np.float32)

    # ----------------------------------------------------------------- data and learning
    def _store(self, x, action, reward, x_next, terminated, truncated, info) -> None:
        if self.env_steps <= self.config.exploration_steps and self.reward_weights is None:
            self._pending.append((x, action, reward, x_next, terminated, truncated, info["reward_terms"]))
            if self.env_steps == self.config.exploration_steps:
                self._finish_exploration()
            return
        self._feed(x, action, reward, x_next, terminated, truncated)

    def _finish_exploration(self) -> None:
        """Calibrate the paper's weights on the exploration data (Sec. 2.4), then release it."""
        pending, self._pending = self._pending, []
        if isinstance(self.env.reward_fn, PaperReward) and pending:
            reward_fn = self.env.reward_fn
            weights = np.asarray(reward_fn.config.weights)
            raw = np.array([[t[6][k] for k in PAPER_PENALTY_TERMS] for t in pending]) / weights
            r = np.array([t[6]["r"] for t in pending])
            calibrated = calibrate_paper_weights(raw, r, self.config.calibration_share, reward_fn.config)
            self._set_reward_weights(list(calibrated.weights))
            pending = [(*t[:2], float(t[6]["r"] - raw[i] @ np.asarray(calibrated.weights)), *t[3:6])
                       for i, t in enumerate(pending)]
        else:
            self.reward_weights = []
        for t in pending:
            self._feed(*t[:6], learn=False)
        self._pretrain()

    def _pretrain(self) -> None:
        """Clone the exploration data into the actor, then let the critic learn that actor's values."""
        if self.config.pretrain_steps <= 0 or self.buffer.size == 0:
            return
        batch_size, rng = self.config.agent.batch_size, self.agent.rng
        for _ in range(self.config.pretrain_steps):
            self.agent.pretrain_actor(self.buffer.sample(batch_size, rng))
        for _ in range(self.config.pretrain_steps):
            self.agent.update(self.buffer.sample(batch_size, rng), train_actor=False)

    def _set_reward_weights(self, weights: list[float]) -> None:
        self.reward_weights = weights
        if weights:
            for env in (self.env, self.eval_env):
                env.reward_fn = PaperReward(replace(env.reward_fn.config, weights=tuple(weights)))

    def _feed(self, x, action, reward, x_next, terminated, truncated, learn: bool = True) -> None:
        self._chunk.extend(self.nstep.push(x, action, reward, x_next, terminated, truncated))
        if len(self._chunk) >= self.config.chunk_size:
            chunk, self._chunk = self._chunk, []
            self.agent.observe(np.array([t.obs for t in chunk]))
            self.buffer.add_many(chunk)
            if learn and self.env_steps >= self.config.exploration_steps:
                self._learn(len(chunk))

    def _learn(self, transitions: int) -> None:
        self._update_debt += transitions * self.config.updates_per_step
        n, self._update_debt = int(self._update_debt), self._update_debt - int(self._update_debt)
        batch_size, rng = self.config.agent.batch_size, self.agent.rng
        for _ in range(n):
            self.agent.update(self.buffer.sample(batch_size, rng))

    # ----------------------------------------------------------------- evaluation and files
    def _evaluate(self) -> None:
        policy = DDPGPolicy(self.agent.actor, math.degrees(self.course_rad), self.config.agent.action_scale)
        episodes = [fly(self.eval_env, policy, seed=EVAL_SEED + i) for i in range(self.config.eval_episodes)]
        s = [e.summary for e in episodes]
        row = {"kind": "eval", "episode": self.episode, "env_steps": self.env_steps,
               "return": float(np.mean([x.episode_return for x in s])),
               "range_km": float(np.mean([x.range_km for x in s])),
               "crosstrack_km": float(np.mean([x.crosstrack_km for x in s])),
               "flight_time_s": float(np.mean([x.flight_time_s for x in s])),
               "termination": "/".join(sorted({x.termination for x in s})), "wall_s": self.wall_s}
        self.rows.append(row)
        score = row[self.config.best_metric]
        if self.config.best_metric == "range_km" and row["termination"] != "ground":
            score = -math.inf  # a range only counts when the glide reached the ground
        if score > self.best_score:
            self.best_score = score
            self._save_checkpoint(self.out / "best.pt", with_optimisers=False)

    def save(self) -> None:
        self._save_checkpoint(self.out / "last.pt", with_optimisers=True)
        write_text(self.out / "progress.csv", pd.DataFrame(self.rows, columns=PROGRESS_COLUMNS).to_csv(index=False))
        if self.save_buffer:
            atomic_write(self.out / "buffer.npz", lambda f: np.savez(f, **self.buffer.state_dict()))

    def _save_checkpoint(self, path: Path, with_optimisers: bool) -> None:
        agent = self.agent.state_dict()
        if not with_optimisers:
            agent = {k: agent[k] for k in ("config", "obs_dim", "act_dim", "actor")}  # what a Policy needs
        state = {"agent": agent, "episode": self.episode, "env_steps": self.env_steps, "best_score": self.best_score,
                 "reward_weights": self.reward_weights, "wall_s": self.wall_s,
                 "explore_rng": self.explore_rng.bit_generator.state, "course_deg": math.degrees(self.course_rad),
                 "train_config": json.dumps(asdict(self.config))}
        atomic_write(path, lambda f: torch.save(state, f))

    def resume(self) -> None:
        """Continue from ``last.pt`` (and ``buffer.npz`` when it was saved)."""
        state = load_checkpoint(self.out / "last.pt")
        self.agent.load_state_dict(state["agent"])
        self.episode, self.env_steps = int(state["episode"]), int(state["env_steps"])
        self.best_score, self.wall_s = float(state["best_score"]), float(state["wall_s"])
        self.explore_rng.bit_generator.state = state["explore_rng"]
        if state["reward_weights"] is not None:
            self._set_reward_weights(list(state["reward_weights"]))
        progress = self.out / "progress.csv"
        if progress.is_file():
            self.rows = pd.read_csv(progress).to_dict("records")
        buffer = self.out / "buffer.npz"
        if buffer.is_file():
            with np.load(buffer) as data:
                self.buffer.load_state_dict(dict(data))

    def write_config(self) -> None:
        write_json(self.out / "config.json", {"train": asdict(self.config), "features": FEATURE_NAMES,
                                               "reward_weights": self.reward_weights, **run_metadata(self.config.seed)})
