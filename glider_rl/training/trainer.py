"""The training loop behind ``glider-train``: explore, calibrate, pretrain, learn, evaluate.

The run (Secs. 2.3, 2.4 and Fig. 8), one episode at a time (:meth:`Trainer._train_episode`
flies it with the :class:`~glider_rl.training.collector.Collector`):

1. **explore**: random actions (or a demonstrator's, ``exploration="lqr"``) for
   ``exploration_steps``; the steps are held in a :class:`~glider_rl.training.calibration.Calibration`;
2. **calibrate**: with the paper's reward that data sets the eq. (7) weights, then joins the buffer;
3. **pretrain** (option): the actor clones the demonstrations, then the critic learns its values;
4. **learn**: the agent acts with Gaussian noise (from the launch, or where the demonstrator hands
   the glide over, ``handover_share``); the :class:`~glider_rl.rl.buffer.Feeder` moves its steps into
   the buffer in chunks, each paying for ``updates_per_step`` updates per transition;
5. **evaluate**: every ``eval_interval`` episodes, noise-free glides decide ``best.pt`` (with 0, only
   the final evaluation: ``best.pt`` is the last actor).

``last.pt`` is one consistent unit, written atomically at episode boundaries (every
``checkpoint_interval`` episodes, at the end and on Ctrl-C; the files are
:class:`~glider_rl.training.run_files.RunFiles`): the agent (weights, optimisers, targets, its RNGs),
the exploration RNG, the counters, the progress rows, the replay buffer, the feeder's state
(the partly filled chunk, the n-step window, the updates owed) and the exploration data awaiting
calibration. ``progress.csv`` is a view of its rows, rewritten after it. Ctrl-C is honoured at
the next env step, update, pretraining step or evaluation step: the episode in progress is
discarded (the state returns to the snapshot taken at its start, buffer included), so a resumed
run repeats it and ends where an uninterrupted one ends, bit for bit on one machine.
``learning_curve.png`` (Fig. 8's analogue) when the run ends or is interrupted.
"""

from __future__ import annotations

import copy
import json
import math
import signal
import sys
import threading
import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import numpy as np
import torch

from glider_rl.common.pause import pause_point
from glider_rl.common.records import run_metadata
from glider_rl.envs.glider_env import CONTROL_HZ, GliderEnv
from glider_rl.envs.reward import PaperReward
from glider_rl.evaluation.rollout import fly, reached_ground, succeeded
from glider_rl.rl.buffer import Feeder, NStep, ReplayBuffer, Step
from glider_rl.rl.ddpg import DDPG, DDPGPolicy
from glider_rl.sim.assets import aircraft_digest
from glider_rl.training.calibration import Calibration
from glider_rl.training.collector import Collector, EpisodeEnd, make_env
from glider_rl.training.config import TrainConfig
from glider_rl.training.dagger import fly_round
from glider_rl.training.run_files import RunFiles

_RANGE_RANKS = 1_000.0  # km: more than any glide's range, so one more success outranks any range
EVAL_SEED = 1_000_000  # evaluation episodes use seeds EVAL_SEED + i, never drawn in training
TARGET_HIT_M = 200.0  # m: a target glide succeeds on the ground within this of its aim point (issue 25's learned goal)


class Interrupted(Exception):
    """Ctrl-C reached a point where the run can stop; the episode in progress is discarded."""


class _Stoppable:
    """A policy that lets Ctrl-C end an evaluation glide at its next step."""

    def __init__(self, policy: Any, check: Any) -> None:
        self.policy, self.check = policy, check

    def reset(self) -> None:
        self.policy.reset()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        self.check()
        pause_point("train.evaluate")
        return self.policy(obs)


def configure_torch(threads: int) -> None:
    """The process-wide torch settings of a training process: its thread count and deterministic kernels.

    Called by the entry points (glider-train, a sweep trial, the benchmark), not by :class:`Trainer`:
    they are the calling process's state, which a library must not change behind its back.
    """
    torch.set_num_threads(threads)
    torch.use_deterministic_algorithms(True)


class Trainer:
    """The loop: collects episodes, feeds them to the buffer, calibrates, pretrains, learns and evaluates.

    The pieces it drives: the envs, the agent (``ddpg.DDPG``), the buffer and its ``Feeder``,
    the exploration data's ``Calibration`` and the run's files (``RunFiles``). ``jobs``: the processes that fly a
    DAgger round's glides (``training.dagger``); the run does not depend on it.
    """

    def __init__(self, config: TrainConfig, out: Path, save_buffer: bool = True, jobs: int = 1) -> None:
        config.validate()
        self.config, self.files, self.save_buffer, self.jobs = config, RunFiles(out), save_buffer, jobs
        self.collector = Collector(config)
        self.eval_envs = [make_env(config, launch, dispersion=False) for launch in config.training_launches()]
        self.course_rad = self.collector.course_rad
        inputs = len(config.feature_names())
        self.agent = DDPG(inputs, 2, config.agent, seed=config.seed)
        self.buffer = ReplayBuffer(config.agent.buffer_size, inputs, 2)
        self.feeder = Feeder(self.buffer, NStep(config.agent.n_step, config.agent.gamma), config.chunk_size,
                             config.updates_per_step)
        self.explore_rng = np.random.default_rng([config.seed, 1])  # random actions of the exploration phase
        self.episode = 0
        self.env_steps = 0
        self.dagger_round = 0  # the DAgger rounds done (dagger_rounds), after the budget
        self.best_score = -math.inf
        self.reward_weights: list[float] | None = None  # eq. (7) weights after calibration
        self.rows: list[dict[str, Any]] = []
        self.wall_s = 0.0
        self.calibration = Calibration(config.calibration_share)  # the exploration steps, until they calibrate
        self._stop = False
        self._snapshot: dict[str, Any] | None = None

    # ----------------------------------------------------------------- the loop
    def run(self, progress: bool = True) -> str:
        """Train to the budget or until Ctrl-C; returns "finished" or "interrupted"."""
        from tqdm import tqdm

        cfg = self.config
        total = cfg.episodes if cfg.episodes is not None else cfg.steps
        done_so_far = self.episode if cfg.episodes is not None else self.env_steps
        bar = tqdm(total=total, initial=done_so_far, unit="ep" if cfg.episodes else "step",
                   disable=not progress, dynamic_ncols=True)
        # Signals reach the main thread only: a trial in a Ray Tune worker thread is stopped by Tune instead
        handles_signals = threading.current_thread() is threading.main_thread()
        previous = signal.signal(signal.SIGINT, self._interrupt) if handles_signals else None
        started = time.perf_counter() - self.wall_s
        interrupted = False
        try:
            if not self.files.has_checkpoint():
                self.save()  # a resume point from the first instant
            self._train_to_budget(bar, started)
            while self.dagger_round < cfg.dagger_rounds:
                self._snapshot = self._capture()
                self._dagger_round(started)
                self.save()
            if not self._evaluated_now():
                self._evaluate()
        except Interrupted:
            interrupted = True
            if self._snapshot is not None:
                self._restore(self._snapshot)
        finally:
            bar.close()
            if handles_signals:
                signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C must not tear the checkpoint
        try:
            self.wall_s = time.perf_counter() - started
            self.save()
            self.files.plot_learning_curve()
        finally:
            if handles_signals:
                signal.signal(signal.SIGINT, previous)
        return "interrupted" if interrupted else "finished"

    def _train_to_budget(self, bar: Any, started: float) -> None:
        """The learning episodes, each one snapshotted first (Ctrl-C restores it), evaluated and saved on schedule."""
        cfg = self.config
        while not self._budget_spent():
            self._snapshot = self._capture()
            steps_before = self.env_steps
            row = self._train_episode()
            self.wall_s = time.perf_counter() - started
            row["wall_s"] = self.wall_s
            self.rows.append(row)
            bar.update(1 if cfg.episodes else self.env_steps - steps_before)
            bar.set_postfix_str(f"steps/s {self.env_steps / max(self.wall_s, 1e-9):.0f} "
                                f"return {row['return']:.4g} range {row['range_km']:.1f} km")
            if self._evaluation_due():
                self._evaluate()
            if self.episode % cfg.checkpoint_interval == 0:
                self.save()

    def finished(self) -> bool:
        """The budget and the DAgger rounds are spent and the final evaluation is in the rows: nothing is left."""
        return self._budget_spent() and self.dagger_round >= self.config.dagger_rounds and self._evaluated_now()

    def _evaluation_due(self) -> bool:
        """Every ``eval_interval`` episodes (never with 0), not while the actor is still untrained."""
        every = self.config.eval_interval
        return every > 0 and self.episode % every == 0 and self.env_steps > self.config.exploration_steps

    def _evaluated_now(self) -> bool:
        return bool(self.rows) and self.rows[-1]["kind"] == "eval" and self.rows[-1]["episode"] == self.episode

    def _check_stop(self) -> None:
        if self._stop:
            raise Interrupted

    def _budget_spent(self) -> bool:
        cfg = self.config
        return self.episode >= cfg.episodes if cfg.episodes is not None else self.env_steps >= cfg.steps

    def _interrupt(self, signum: int, frame: Any) -> None:
        self._stop = True  # the next check point raises Interrupted

    # ----------------------------------------------------------------- the episode snapshot
    def _capture(self) -> dict[str, Any]:
        """Everything an episode changes, as it is at the episode's start; the buffer marks its place."""
        self.buffer.mark()
        return {"agent": copy.deepcopy(self.agent.state_dict()), "episode": self.episode,
                "env_steps": self.env_steps, "dagger_round": self.dagger_round, "best_score": self.best_score,
                "reward_weights": copy.copy(self.reward_weights),
                "reward_fns": [env.reward_fn for env in self._all_envs()],
                "explore_rng": copy.deepcopy(self.explore_rng.bit_generator.state), "rows": len(self.rows),
                "feeder": self.feeder.state_dict(), "calibration": self.calibration.state_dict()}

    def _restore(self, snap: dict[str, Any]) -> None:
        self.agent.load_state_dict(snap["agent"])
        self.episode, self.env_steps, self.best_score = snap["episode"], snap["env_steps"], snap["best_score"]
        self.dagger_round = snap["dagger_round"]
        self.reward_weights = snap["reward_weights"]
        for env, reward_fn in zip(self._all_envs(), snap["reward_fns"], strict=True):
            env.reward_fn = reward_fn
        self.explore_rng.bit_generator.state = snap["explore_rng"]
        del self.rows[snap["rows"]:]
        self.feeder.load_state_dict(snap["feeder"])
        self.calibration.load_state_dict(snap["calibration"])
        self.buffer.rollback()

    def _all_envs(self) -> list[GliderEnv]:
        return [*self.collector.envs, *self.eval_envs]

    @property
    def env(self) -> GliderEnv:
        """The env of the episode in progress (or next)."""
        return self.collector.env_for(self.episode)

    def _train_episode(self) -> dict[str, Any]:
        """One training episode, each step stored (and so learned from) as it is flown; its progress row."""
        end = self.collector.fly(self.episode, self.env_steps, self._act, self._take, self._check_stop)
        self.episode += 1
        return self._train_row(end)

    def _act(self, x: np.ndarray, advice: np.ndarray | None, exploring: bool) -> np.ndarray:
        """An action of the trainer's own episodes: the exploration's, or the agent's with its noise."""
        return self._explore(advice) if exploring else self.agent.act(x, explore=True)

    def _dagger_round(self, started: float) -> None:
        """One DAgger round (``dagger_rounds``): the actor flies ``dagger_episodes`` glides without noise, each state
        labelled by the demonstrator (``jobs`` at a time: ``training.dagger``), the glides go to the buffer and the
        actor is refitted to every label there.

        Nothing is learned while they are flown (the labels are of this actor's states, not of a moving one);
        an interruption restores the round's start and a resumed run flies it again.
        """
        episodes = range(self.episode, self.episode + self.config.dagger_episodes)
        try:
            glides = fly_round(self.collector, self.agent, episodes, self.env_steps, self._check_stop, self.jobs)
        except KeyboardInterrupt:  # Ctrl-C or SIGTERM while worker processes flew the glides
            raise Interrupted from None
        self.wall_s = time.perf_counter() - started
        for glide in glides:
            self.episode += 1
            self.rows.append({**self._train_row(glide.end), "kind": "dagger", "wall_s": self.wall_s})
        self.buffer.add_many([t for glide in glides for t in glide.transitions])
        self._refit()
        self.dagger_round += 1
        self.wall_s = time.perf_counter() - started

    def _refit(self) -> None:
        """Clone every label in the buffer into the actor: ``dagger_fit_steps`` steps of a fresh Adam, its learning
        rate cosine-annealed from ``dagger_lr`` to 0 (the learning phase's optimiser is left as it was)."""
        cfg = self.config
        optimiser = torch.optim.Adam(self.agent.actor.parameters(), lr=cfg.dagger_lr, betas=cfg.agent.betas)
        schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, T_max=cfg.dagger_fit_steps)
        self._clone(cfg.dagger_fit_steps, optimiser, schedule, "train.refit")

    def _clone(self, steps: int, optimiser: torch.optim.Optimizer, schedule: Any, point: str) -> None:
        """``steps`` behaviour-cloning steps on buffer minibatches of ``pretrain_batch_size`` (or the agent's batch),
        each after a Ctrl-C check and the pause point ``point``; ``schedule`` (or None) steps after each."""
        cfg, rng = self.config, self.agent.rng
        batch_size = cfg.pretrain_batch_size or cfg.agent.batch_size
        for _ in range(steps):
            self._check_stop()
            pause_point(point)
            self.agent.pretrain_actor(self.buffer.sample(batch_size, rng), optimiser)
            if schedule is not None:
                schedule.step()

    def _take(self, step: Step, reward_terms: dict[str, float]) -> None:
        self.env_steps += 1
        self._store(step, reward_terms)

    def _train_row(self, end: EpisodeEnd) -> dict[str, Any]:
        info = end.info
        termination, crosstrack_km = info["termination"] or "truncated", info["crossrange_m"] / 1000.0
        miss_m = info.get("miss_m", math.nan)
        return {"kind": "train", "episode": self.episode, "env_steps": self.env_steps, "return": end.total_return,
                "range_km": info["downrange_m"] / 1000.0, "crosstrack_km": crosstrack_km,
                "flight_time_s": info["time_s"], "termination": termination,
                "successes": int(self._succeeded(termination, crosstrack_km, miss_m)), "best": False, "miss_m": miss_m}

    def _succeeded(self, termination: str, crosstrack_km: float, miss_m: float) -> bool:
        """The glide task's success (on the ground, on course), or the target task's (on the ground, within
        ``TARGET_HIT_M`` of the aim point)."""
        if self.config.task == "target":
            return bool(reached_ground(termination)) and miss_m <= TARGET_HIT_M
        return bool(succeeded(termination, crosstrack_km))

    def _explore(self, advice: np.ndarray | None) -> np.ndarray:
        """An exploration-phase action in the actor's units: uniform random, or the demonstrator's plus noise."""
        if self.config.exploration == "random":
            return self.explore_rng.uniform(-1.0, 1.0, size=2).astype(np.float32)
        noise = self.explore_rng.normal(0.0, self.config.demo_noise, size=2) / self.collector.action_scale
        return np.clip(advice + noise, -1.0, 1.0).astype(np.float32)

    # ----------------------------------------------------------------- data and learning
    def _store(self, step: Step, reward_terms: dict[str, float]) -> None:
        if self.env_steps <= self.config.exploration_steps and self.reward_weights is None:
            self.calibration.hold(step, reward_terms)
            if self.env_steps == self.config.exploration_steps:
                self._finish_exploration()
            return
        self._feed(step)

    def _finish_exploration(self) -> None:
        """Calibrate the paper's weights on the exploration data (Sec. 2.4), release it to the buffer, pretrain."""
        weights, steps = self.calibration.finish(self.env.reward_fn)
        self._set_reward_weights(weights)
        for step in steps:
            self._feed(step, learn=False)
        self._pretrain()

    def _pretrain(self) -> None:
        """Clone the exploration data into the actor, then let the critic learn that actor's values."""
        if self.config.pretrain_steps <= 0 or self.buffer.size == 0:
            return
        cfg, rng = self.config, self.agent.rng
        optimiser, schedule = self.agent.actor_opt, None
        if cfg.pretrain_lr is not None:  # cosine from pretrain_lr to 0; an interruption restores the optimiser
            for group in optimiser.param_groups:
                group["lr"] = cfg.pretrain_lr
            schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, T_max=cfg.pretrain_steps)
        self._clone(cfg.pretrain_steps, optimiser, schedule, "train.pretrain")
        for group in optimiser.param_groups:  # learning goes on at the agent's own rate
            group["lr"] = cfg.agent.actor_lr
        for _ in range(cfg.pretrain_steps):
            self._check_stop()
            self.agent.update(self.buffer.sample(cfg.agent.batch_size, rng), train_actor=False)

    def _set_reward_weights(self, weights: list[float]) -> None:
        self.reward_weights = weights
        if weights:
            for env in self._all_envs():
                env.reward_fn = PaperReward(replace(env.reward_fn.config, weights=tuple(weights)))

    def _feed(self, step: Step, learn: bool = True) -> None:
        chunk = self.feeder.push(step)
        if chunk:
            self.agent.observe(np.array([t.obs for t in chunk]))
            if learn and self.env_steps >= self.config.exploration_steps:
                self._learn(self.feeder.earn(len(chunk)))

    def _learn(self, updates: int) -> None:
        batch_size, rng = self.config.agent.batch_size, self.agent.rng
        for _ in range(updates):
            self._check_stop()
            pause_point("train.learn")
            self.agent.update(self.buffer.sample(batch_size, rng))

    # ----------------------------------------------------------------- evaluation and files
    def _evaluate(self) -> None:
        actor = DDPGPolicy(self.agent.actor, math.degrees(self.course_rad), self.config.agent.action_scale)
        envs, s, misses = self.eval_envs, [], []
        for i in range(self.config.eval_episodes):
            env = envs[i % len(envs)]
            s.append(fly(env, _Stoppable(self._flown(actor, env), self._check_stop), seed=EVAL_SEED + i).summary)
            misses.append(env.miss_m() if self.config.task == "target" else math.nan)
        row = {"kind": "eval", "episode": self.episode, "env_steps": self.env_steps,
               "return": float(np.mean([x.episode_return for x in s])),
               "range_km": float(np.mean([x.range_km for x in s])),
               "crosstrack_km": float(np.mean([x.crosstrack_km for x in s])),
               "flight_time_s": float(np.mean([x.flight_time_s for x in s])),
               "termination": "/".join(sorted({x.termination for x in s})),
               "successes": sum(self._succeeded(x.termination, x.crosstrack_km, miss)
                                for x, miss in zip(s, misses, strict=True)),
               "best": False, "wall_s": self.wall_s, "miss_m": float(np.median(misses))}
        self.rows.append(row)
        score = row[self.config.best_metric]
        if self.config.best_metric == "range_km":  # the most successful evaluation, then the longest
            score = row["successes"] * _RANGE_RANKS + row["range_km"]
        if score > self.best_score:
            self.best_score, row["best"] = score, True
            self._save_checkpoint(self.files.best, with_optimisers=False)

    def _flown(self, actor: DDPGPolicy, env: GliderEnv) -> Any:
        """The actor as it flies ``env``: its fin commands, or its commands flown by the LQR (action "commands")."""
        if self.config.action == "commands":
            from glider_rl.controllers.commanded import CommandedPolicy

            return CommandedPolicy(actor, self.collector.flight_for(env))
        return actor

    def save(self) -> None:
        """``last.pt`` (the whole run, one atomic file), then ``progress.csv`` as a view of its rows."""
        self._save_checkpoint(self.files.last, with_optimisers=True)
        pause_point("train.save")
        self.files.write_progress(self.rows)

    def _save_checkpoint(self, path: Path, with_optimisers: bool) -> None:
        agent = self.agent.state_dict()
        if not with_optimisers:
            agent = {k: agent[k] for k in ("config", "obs_dim", "act_dim", "actor")}  # what a Policy needs
        state = {"agent": agent, "episode": self.episode, "env_steps": self.env_steps,
                 "dagger_round": self.dagger_round, "best_score": self.best_score,
                 "reward_weights": self.reward_weights, "wall_s": self.wall_s,
                 "explore_rng": self.explore_rng.bit_generator.state, "course_deg": math.degrees(self.course_rad),
                 "train_config": json.dumps(asdict(self.config)), "aircraft_sha256": aircraft_digest(),
                 "env": {"observation": self.config.observation, "control_hz": CONTROL_HZ},  # what it was trained on
                 "action": self.config.action}
        if with_optimisers:
            feeder, calibration = self.feeder.state_dict(), self.calibration.state_dict()
            state.update(rows=json.loads(json.dumps(self.rows, default=float)),
                         feeder={"chunk": _tensors(feeder["chunk"]), "window": _tensors(feeder["window"]),
                                 "debt": feeder["debt"]},
                         calibration={"steps": _tensors(calibration["steps"]), "terms": calibration["terms"]},
                         buffer=_tensors(self.buffer.state_dict()) if self.save_buffer else None)
        self.files.save(path, state)

    def resume(self) -> None:
        """Continue from ``last.pt``: the run exactly as it was at that episode boundary."""
        state = self.files.load_last()
        self._check_same_run(state)
        self.agent.load_state_dict(state["agent"])
        self.episode, self.env_steps = int(state["episode"]), int(state["env_steps"])
        self.dagger_round = int(state.get("dagger_round", 0))  # none before the rounds existed
        self.best_score, self.wall_s = float(state["best_score"]), float(state["wall_s"])
        self.explore_rng.bit_generator.state = state["explore_rng"]
        if state["reward_weights"] is not None:
            self._set_reward_weights(list(state["reward_weights"]))
        self.rows = list(state["rows"])
        feeder, calibration = state["feeder"], state["calibration"]
        self.feeder.load_state_dict({"chunk": _arrays(feeder["chunk"]), "window": _arrays(feeder["window"]),
                                     "debt": feeder["debt"]})
        self.calibration.load_state_dict({"steps": _arrays(calibration["steps"]), "terms": calibration["terms"]})
        if state["buffer"] is not None:
            self.buffer.load_state_dict(_arrays(state["buffer"]))
        else:
            print(f"glider-train: warning: {self.files.last} holds no replay buffer (--no-save-buffer): the "
                  "resumed run starts from an empty buffer and will not equal an uninterrupted one", file=sys.stderr)

    def _check_same_run(self, state: dict[str, Any]) -> None:
        """ValueError naming what differs between ``last.pt``'s run and this config (the budget may grow until the
        DAgger rounds begin, and the rounds may grow: a finished run is extended by rounds)."""
        saved = state.get("train_config")
        if saved is None:
            return  # a checkpoint from before the config was stored in it
        # a field added since last.pt was written had its default there (task "glide" before the target task)
        was, now = {**_flat_config(TrainConfig(episodes=1)), **_flat(json.loads(saved))}, _flat_config(self.config)
        may_grow = {"dagger_rounds"} if state.get("dagger_round", 0) else {"episodes", "steps", "dagger_rounds"}
        changed = sorted(k for k in {*was, *now} - may_grow if was.get(k) != now.get(k))
        if changed:
            shown = ", ".join(f"{k} ({was.get(k)!r} in last.pt, {now.get(k)!r} now)" for k in changed[:3])
            raise ValueError(f"cannot resume {self.files.last}: it is another run's checkpoint; differs in {shown}")
        digest = aircraft_digest()
        if state.get("aircraft_sha256", digest) != digest:
            raise ValueError(f"cannot resume {self.files.last}: the aircraft's XML files changed since it was written")

    def write_config(self) -> None:
        names = self.config.feature_names()
        self.files.write_config({"train": asdict(self.config), "features": names, "reward_weights": self.reward_weights,
                                 **run_metadata(self.config.seed)})


def _flat_config(config: TrainConfig) -> dict[str, Any]:
    """A config as its JSON reads back, flattened to dotted keys."""
    return _flat(json.loads(json.dumps(asdict(config))))


def _flat(record: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """A nested config as dotted keys (``agent.tau``)."""
    out: dict[str, Any] = {}
    for key, value in record.items():
        out.update(_flat(value, f"{prefix}{key}.") if isinstance(value, dict) else {f"{prefix}{key}": value})
    return out


def _tensors(arrays: dict[str, Any]) -> dict[str, Any]:
    """numpy arrays as tensors (what ``torch.load(weights_only=True)`` reads back); other values as they are."""
    return {k: torch.from_numpy(np.ascontiguousarray(v)) if isinstance(v, np.ndarray) else v
            for k, v in arrays.items()}


def _arrays(tensors: dict[str, Any]) -> dict[str, Any]:
    """The inverse of :func:`_tensors`: tensors as numpy arrays, other values as they are."""
    return {k: v.numpy() if isinstance(v, torch.Tensor) else v for k, v in tensors.items()}
