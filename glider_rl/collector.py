"""Flying training episodes: in the trainer's own process, or in an actor process beside the learner.

:class:`Collector` flies one training episode of ``glider-train``: the env reset to the episode's
seed, the demonstrator's handover and labels, each action from a callback, the step budget's last
step. :class:`~glider_rl.train.Trainer` flies every episode with it, storing (and so learning from)
each step as it is flown.

With ``TrainConfig.actor_process`` the learning episodes (those after exploration) are flown by a
second Collector in an actor process (:class:`ActorProcess`, a worker process that dies with
the learner, as :mod:`glider_rl.workers`' do), while the learner makes the updates the previous episode earned:

====================  ===================================  ===========================================
the learner           feeds episode e (its updates), then   evaluates, saves; waits for episode e + 1
the actor process     flies episode e + 1 with the actor's  weights as they were *before* episode e's
                      updates, and its own noise            (``default_rng([seed, 3, e + 1])``)
====================  ===================================  ===========================================

On two cores the collection then costs no wall time where an episode's updates take longer than
flying it. Which weights fly which episode is fixed by the episode counter, never by timing, so
the mode is deterministic and resumable like the default: a checkpoint holds the request of the
episode in flight (:class:`EpisodeRequest`, the actor's weights in it), and a resumed run asks for
it again. It is another run than the default's: each learning episode is flown by one actor,
one episode of updates old, where the default's actor changes within the episode. A dead actor
process loses nothing: a fresh one flies the same request again, to the same steps; a second
death raises :class:`~glider_rl.workers.WorkerLost`.
"""

from __future__ import annotations

import math
import multiprocessing as mp
import os
from collections.abc import Callable
from dataclasses import replace
from multiprocessing.connection import Connection
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import torch

from glider_rl.buffer import Step
from glider_rl.ddpg import DDPG, feature_names, features
from glider_rl.env import Dispersion, GliderEnv
from glider_rl.hooks import pause_point
from glider_rl.reward import PaperReward
from glider_rl.units import energy_height_ft
from glider_rl.workers import INTERRUPT_POLL_S, WorkerLost, init_worker

if TYPE_CHECKING:
    from glider_rl.train import TrainConfig

Act = Callable[[np.ndarray, np.ndarray | None, bool], np.ndarray]  # (features, advice, exploring) -> actor action
Take = Callable[[Step, dict[str, float]], None]  # each step and its reward terms, as it is flown


class EpisodeEnd(NamedTuple):
    """How a training episode ended: its return and the env's last info."""

    total_return: float
    info: dict[str, Any]


class EpisodeRequest(NamedTuple):
    """What an actor process needs to fly one learning episode (and a checkpoint holds while it is in flight)."""

    episode: int
    env_steps: int  # the run's env steps before the episode: where the step budget ends it
    actor: dict[str, np.ndarray]  # the actor's weights (and input-norm statistics) to fly with
    reward_weights: tuple[float, ...] | None  # eq. (7) weights after calibration (None: none set)


class CollectedEpisode(NamedTuple):
    """A learning episode flown by the actor process: its steps in order, and how it ended."""

    steps: list[Step]
    end: EpisodeEnd


def make_env(config: TrainConfig, launch: str, dispersion: bool | None = None) -> GliderEnv:
    """A training (``dispersion=None``: the config's dispersions) or evaluation env of a run."""
    disperse = config.dispersion if dispersion is None else dispersion
    return GliderEnv(launch=launch, condition=config.condition, reward=config.reward, observation=config.observation,
                     max_flight_time_s=config.max_flight_time_s, dispersion=Dispersion() if disperse else None)


def episode_seed(seed: int, episode: int) -> int:
    """A well-mixed env seed per episode: a resumed run replays the same scenarios."""
    return int(np.random.SeedSequence([seed, episode]).generate_state(1)[0])


def set_reward_weights(envs: list[GliderEnv], weights: list[float] | tuple[float, ...] | None) -> None:
    """The paper's eq. (7) weights after calibration into each env's reward (none: the rewards as configured)."""
    if weights:
        for env in envs:
            env.reward_fn = PaperReward(replace(env.reward_fn.config, weights=tuple(weights)))


class Collector:
    """The training envs (one per launch, episode i from launches[i % n]), the demonstrators, and the episode loop."""

    def __init__(self, config: TrainConfig) -> None:
        self.config = config
        self.envs = [make_env(config, launch) for launch in config.training_launches()]
        self.course_rad = self.envs[0].launch.heading_deg * math.pi / 180.0
        self.action_scale = np.float32(config.agent.action_scale)
        self._demonstrators: dict[tuple[str, float | None], Any] = {}

    def env_for(self, episode: int) -> GliderEnv:
        return self.envs[episode % len(self.envs)]

    def fly(self, episode: int, env_steps: int, act: Act, take: Take, check: Callable[[], None]) -> EpisodeEnd:
        """Fly training episode ``episode``, begun after ``env_steps`` env steps of the run.

        ``act(x, advice, exploring)`` gives each action in the actor's units (``advice``: the
        demonstrator's there, when it demonstrates or labels); ``take(step, reward_terms)``
        receives each step as it is flown; ``check()`` runs before each step (Ctrl-C).
        """
        cfg, env = self.config, self.env_for(episode)
        obs, info = env.reset(seed=episode_seed(cfg.seed, episode))
        for demonstrator in self._demonstrators.values():
            demonstrator.reset()  # its cross-range integral starts each glide at zero, resumed or not
        ended = False
        if env_steps >= cfg.exploration_steps:
            obs, info, ended = self._hand_over(episode, obs, info, check)
        x = features(obs, self.course_rad)
        total = 0.0
        while not ended:
            check()
            exploring = env_steps < cfg.exploration_steps
            advice = self.demonstrate(episode, obs) if exploring or cfg.demonstrator_labels else None
            if exploring:
                pause_point("train.explore")
            action = act(x, advice, exploring)
            obs, reward, terminated, truncated, info = env.step(action * self.action_scale)
            x_next = features(obs, self.course_rad)
            env_steps += 1
            truncated = truncated or env_steps == cfg.steps  # a step budget ends on its step, not later
            total += reward
            take(Step(x, action, reward, x_next, terminated, truncated, action if advice is None else advice),
                 info["reward_terms"])
            x = x_next
            ended = terminated or truncated
        return EpisodeEnd(total, info)

    def _hand_over(self, episode: int, obs: np.ndarray, info: dict[str, Any],
                   check: Callable[[], None]) -> tuple[np.ndarray, dict[str, Any], bool]:
        """A handover episode (``handover_share``): the demonstrator flies, unrecorded, down to the drawn energy
        height. Returns the observation and info there, and whether the glide already ended."""
        cfg, env = self.config, self.env_for(episode)
        draw = np.random.default_rng([cfg.seed, 2, episode])  # per episode: a resumed run draws the same
        if draw.random() >= cfg.handover_share:
            return obs, info, False
        handover_ft = draw.uniform(*cfg.handover_energy_ft)
        while energy_height_ft(float(obs[9]), float(np.linalg.norm(obs[:3]))) > handover_ft:
            check()
            pause_point("train.handover")
            obs, _, terminated, truncated, info = env.step(self.demonstrate(episode, obs) * self.action_scale)
            if terminated or truncated:
                return obs, info, True
        return obs, info, False

    def demonstrate(self, episode: int, obs: np.ndarray) -> np.ndarray | None:
        """The demonstrator's noise-free action at ``obs`` in the actor's units (None with random exploration)."""
        cfg = self.config
        if cfg.exploration == "random":
            return None
        alphas = cfg.demo_alpha_deg or (None,)
        key = (self.env_for(episode).launch.name, alphas[episode % len(alphas)])
        if key not in self._demonstrators:
            from glider_rl.lqr import LQRConfig, make_lqr

            self._demonstrators[key] = make_lqr(cfg.demonstrator, self.env_for(episode).launch, LQRConfig(
                alpha_deg=key[1], flare_clearance_ft=cfg.demo_flare_clearance_ft),
                                                course_deg=math.degrees(self.course_rad))
        return np.clip(self._demonstrators[key](obs) / self.action_scale, -1.0, 1.0).astype(np.float32)


# ----------------------------------------------------------------------------- the actor process
_WORKER: dict[str, tuple[Collector, DDPG]] = {}  # in the actor process: the run's collector and acting agent


def fly_learning_episode(config: TrainConfig, request: EpisodeRequest) -> CollectedEpisode:
    """In the actor process: one learning episode with the request's weights and the episode's own noise."""
    pause_point("actor.episode")
    key = repr(config)
    if key not in _WORKER:  # built once per run: the envs' trims and the demonstrators' plans are not cheap
        torch.set_num_threads(1)
        _WORKER.clear()
        agent = DDPG(len(feature_names(config.observation)), 2, config.agent, seed=config.seed)
        _WORKER[key] = (Collector(config), agent)
    collector, agent = _WORKER[key]
    agent.actor.load_state_dict({name: torch.from_numpy(array) for name, array in request.actor.items()})
    agent.rng = np.random.default_rng([config.seed, 3, request.episode])  # the noise, fixed by the episode alone
    set_reward_weights(collector.envs, request.reward_weights)
    steps: list[Step] = []
    end = collector.fly(request.episode, request.env_steps, lambda x, advice, exploring: agent.act(x, explore=True),
                        lambda step, terms: steps.append(step), check=lambda: None)
    return CollectedEpisode(steps, end)


def _serve(conn: Connection, parent_pid: int, task: Callable[[TrainConfig, EpisodeRequest], Any],
           config: TrainConfig) -> None:
    """The actor process: fly each request that arrives, and send back the episode (or the error it raised)."""
    init_worker(parent_pid)
    while True:
        try:
            request = conn.recv()
        except EOFError:
            return  # the learner closed its end
        try:
            reply = (True, task(config, request))
        except Exception as error:  # the learner raises it
            reply = (False, error)
        conn.send(reply)


class ActorProcess:
    """The process that flies learning episodes: one request in flight at a time, over a pipe.

    A request is submitted as soon as its weights are known and collected later. A pipe, not
    a ``concurrent.futures`` pool: the pool's helper threads in the learner wait for the GIL
    behind the learner's updates, and each hop of a request cost milliseconds. When the process
    dies under a request, a fresh process flies it again (the same steps: nothing is lost), and
    a second death raises :class:`~glider_rl.workers.WorkerLost` instead of hanging.
    """

    def __init__(self, config: TrainConfig, task: Callable[[TrainConfig, EpisodeRequest], Any] = fly_learning_episode
                 ) -> None:
        self.config, self.task = config, task
        self._process: Any = None
        self._conn: Connection | None = None
        self._in_flight: EpisodeRequest | None = None

    def submit(self, request: EpisodeRequest) -> None:
        """Start flying ``request`` (a request already in flight is abandoned: its process is replaced)."""
        if self._in_flight is not None:
            self.close()
        if self._process is None:
            context = mp.get_context("forkserver")  # a fork of a process that has run torch can deadlock
            self._conn, child = context.Pipe()
            self._process = context.Process(target=_serve, args=(child, os.getpid(), self.task, self.config),
                                            daemon=True)
            self._process.start()
            child.close()
        try:
            self._conn.send(request)  # the process is idle: it reads the request at once
        except OSError:  # it has died: collect() starts another
            self.close()
            return
        self._in_flight = request

    def collect(self, request: EpisodeRequest, check: Callable[[], None]) -> Any:
        """The flown episode of ``request`` (submitted now if it is not in flight); ``check()`` runs while waiting."""
        for _ in range(2):
            if self._in_flight is not request:
                self.submit(request)
            try:
                while self._conn is not None and not self._conn.poll(INTERRUPT_POLL_S):
                    check()
                if self._conn is None:
                    raise EOFError
                ok, value = self._conn.recv()
            except (EOFError, OSError):  # the process died under it: a fresh one flies it again, to the same steps
                self.close()
                continue
            self._in_flight = None
            if not ok:
                raise value
            return value
        raise WorkerLost(f"the actor process died twice flying episode {request.episode + 1} (killed, or crashed)")

    def close(self) -> None:
        """Stop the process (an episode in flight is abandoned)."""
        if self._process is not None:
            self._process.kill()
            self._process.join(timeout=5)
            self._conn.close()
        self._process, self._conn, self._in_flight = None, None, None


def actor_weights(agent: DDPG) -> dict[str, np.ndarray]:
    """A copy of the actor's state (its weights go on changing in the learner), as numpy arrays.

    Not tensors: pickled for another process, a tensor is moved into shared memory and its file
    descriptor passed by a server thread of this process, which took the GIL from the learner's
    updates often enough to make them three times slower.
    """
    return {name: tensor.detach().numpy().copy() for name, tensor in agent.actor.state_dict().items()}
