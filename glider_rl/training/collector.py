"""Flying one training episode: the env reset to the episode's seed, the demonstrator's handover and labels,
each action from a callback, each step handed on as it is flown, the step budget's last step.

:class:`~glider_rl.training.trainer.Trainer` flies every episode with :meth:`Collector.fly`, storing (and so
learning from) each step as it comes; the collector holds the training envs and the
demonstrators, and nothing of the learning.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from glider_rl.common.pause import pause_point
from glider_rl.controllers.variants import ORACLE
from glider_rl.dynamics.footprint import FootprintConfig
from glider_rl.envs.glider_env import Dispersion, GliderEnv
from glider_rl.envs.observations import energy_height_of, features
from glider_rl.envs.target import TargetConfig, TargetEnv
from glider_rl.rl.buffer import Step

if TYPE_CHECKING:
    from glider_rl.training.config import TrainConfig

Act = Callable[[np.ndarray, np.ndarray | None, bool], np.ndarray]  # (features, advice, exploring) -> actor action
Take = Callable[[Step, dict[str, float]], None]  # each step and its reward terms, as it is flown


class EpisodeEnd(NamedTuple):
    """How a training episode ended: its return and the env's last info."""

    total_return: float
    info: dict[str, Any]


def make_env(config: TrainConfig, launch: str, dispersion: bool | None = None) -> GliderEnv:
    """A training (``dispersion=None``: the config's dispersions) or evaluation env of a run: the glide task's, or
    the target task's (``envs.target``, which draws an aim point per episode and rewards the miss)."""
    disperse = config.dispersion if dispersion is None else dispersion
    kwargs = dict(launch=launch, condition=config.condition, reward=config.reward, observation=config.observation,
                  max_flight_time_s=config.max_flight_time_s, dispersion=Dispersion() if disperse else None,
                  uncertainty=config.uncertainty)
    if config.task == "target":
        footprint = FootprintConfig(bearings=config.footprint_bearings, nodes=config.footprint_nodes)
        return TargetEnv(target=TargetConfig(footprint=footprint), **kwargs)
    return GliderEnv(**kwargs)


def episode_seed(seed: int, episode: int) -> int:
    """A well-mixed env seed per episode: a resumed run replays the same scenarios."""
    return int(np.random.SeedSequence([seed, episode]).generate_state(1)[0])


class Collector:
    """The training envs (one per launch, episode i from launches[i % n]), the demonstrators, and the episode loop."""

    def __init__(self, config: TrainConfig) -> None:
        self.config = config
        self.envs = [make_env(config, launch) for launch in config.training_launches()]
        self.course_rad = self.envs[0].launch.heading_deg * math.pi / 180.0
        self.action_scale = np.float32(config.agent.action_scale)
        self._guidance = config.action == "commands"  # the network reads the guidance state only
        self._demonstrators: dict[tuple[str, float | None], Any] = {}
        self._flights: dict[str, Any] = {}  # action "commands": each launch's CommandedFlight

    def flight_for(self, env: GliderEnv) -> Any:
        """The inner loop that flies a commanding policy's actions in ``env`` (``controllers.commanded``)."""
        from glider_rl.controllers.commanded import commanded_flight

        name = env.launch.name
        if name not in self._flights:
            self._flights[name] = commanded_flight(name, env.sim)
        return self._flights[name]

    def env_for(self, episode: int) -> GliderEnv:
        return self.envs[episode % len(self.envs)]

    def fly(self, episode: int, env_steps: int, act: Act, take: Take, check: Callable[[], None]) -> EpisodeEnd:
        """Fly training episode ``episode``, begun after ``env_steps`` env steps of the run.

        ``act(x, advice, exploring)`` gives each action in the actor's units (``advice``: the
        demonstrator's there, when it demonstrates or labels); ``take(step, reward_terms)``
        receives each step as it is flown; ``check()`` runs before each step (Ctrl-C).
        """
        cfg, env = self.config, self.env_for(episode)
        obs, info = env.reset(seed=episode_seed(cfg.seed, episode), options=self._options(episode))
        if cfg.demonstrator == ORACLE:
            self._demonstrators.clear()  # planned again on this episode's truth when it is first asked
        for demonstrator in self._demonstrators.values():
            demonstrator.reset()  # its cross-range integral starts each glide at zero, resumed or not
        commanded = self.flight_for(env) if cfg.action == "commands" else None
        if commanded is not None:
            commanded.reset()
        ended = False
        if env_steps >= cfg.exploration_steps:
            obs, info, ended = self._hand_over(episode, obs, info, check)
            self._take_over(episode, commanded)
        x = features(obs, self.course_rad, self._guidance)
        total = 0.0
        while not ended:
            check()
            exploring = env_steps < cfg.exploration_steps
            advice = self._demonstrate(episode, self._teacher_input(obs, info)) \
                if exploring or cfg.demonstrator_labels else None
            if exploring:
                pause_point("train.explore")
            action = act(x, advice, exploring)
            fins = action * self.action_scale if commanded is None else commanded.fins(obs, action)
            obs, reward, terminated, truncated, info = env.step(fins)
            x_next = features(obs, self.course_rad, self._guidance)
            env_steps += 1
            truncated = truncated or env_steps == cfg.steps  # a step budget ends on its step, not later
            total += reward
            take(Step(x, action, reward, x_next, terminated, truncated, action if advice is None else advice),
                 info["reward_terms"])
            x = x_next
            ended = terminated or truncated
        return EpisodeEnd(total, info)

    def _options(self, episode: int) -> dict[str, str]:
        """The episode's reset options: its level drawn from ``uncertainty_mix`` (none: the env's own level)."""
        mix = self.config.uncertainty_mix
        if not mix:
            return {}
        return {"uncertainty": mix[np.random.default_rng([self.config.seed, 3, episode]).integers(len(mix))]}

    def _hand_over(self, episode: int, obs: np.ndarray, info: dict[str, Any],
                   check: Callable[[], None]) -> tuple[np.ndarray, dict[str, Any], bool]:
        """A handover episode (``handover_share``): the demonstrator flies, unrecorded, down to the drawn energy
        height. Returns the observation and info there, and whether the glide already ended."""
        cfg, env = self.config, self.env_for(episode)
        draw = np.random.default_rng([cfg.seed, 2, episode])  # per episode: a resumed run draws the same
        if draw.random() >= cfg.handover_share:
            return obs, info, False
        handover_ft = draw.uniform(*cfg.handover_energy_ft)
        while energy_height_of(obs) > handover_ft:
            check()
            pause_point("train.handover")
            teacher = self._teacher_input(obs, info)
            obs, _, terminated, truncated, info = env.step(self._teacher_fins(episode, teacher) * self.action_scale)
            if terminated or truncated:
                return obs, info, True
        return obs, info, False

    def _take_over(self, episode: int, commanded: Any) -> None:
        """A commanding policy's inner loop starts from the demonstrator's heading and alpha offset commands and its
        last-leg latch, where a handover left them (after none: the reset law's, none, 0 and not yet)."""
        if commanded is not None and self.config.exploration == "lqr":
            teacher = self._demonstrator_of(episode)
            commanded.follow(teacher.commands, teacher.final)

    def _teacher_input(self, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        """What the demonstrator reads: the true state with ``privileged_labels`` (the LQR reads eq. 2's 12 states
        only), else the student's observation."""
        return np.asarray(info["state"]) if self.config.privileged_labels else obs

    def _demonstrate(self, episode: int, obs: np.ndarray) -> np.ndarray | None:
        """The demonstrator's noise-free action at ``obs`` in the actor's units (None with random exploration): its
        fins, or with action "commands" the commands it moved toward (its ``targets``: ``CommandedFlight.label``)."""
        if self.config.exploration == "random":
            return None
        fins = self._teacher_fins(episode, obs)  # the law's step, which sets its commands of this step too
        if self.config.action == "commands":
            return self.flight_for(self.env_for(episode)).label(obs, self._demonstrator_of(episode).targets)
        return fins

    def _teacher_fins(self, episode: int, obs: np.ndarray) -> np.ndarray:
        """The demonstrator's step at ``obs``: its fin commands in the actor's units."""
        return np.clip(self._demonstrator_of(episode)(obs) / self.action_scale, -1.0, 1.0).astype(np.float32)

    def _demonstrator_of(self, episode: int) -> Any:
        cfg = self.config
        alphas = cfg.demo_alpha_deg or (None,)
        key = (self.env_for(episode).launch.name, alphas[episode % len(alphas)])
        if key not in self._demonstrators:
            self._demonstrators[key] = self._demonstrator(episode, key[1])
        return self._demonstrators[key]

    def _demonstrator(self, episode: int, alpha_deg: float | None) -> Any:
        """The config's demonstrator for an episode's launch: an LQR variant, or the target task's guidance law."""
        cfg, env = self.config, self.env_for(episode)
        if cfg.task == "target":
            from glider_rl.controllers.guidance import make_guidance

            return make_guidance(cfg.demonstrator, env.launch.name, env.sim)
        from glider_rl.controllers.lqr import BrysonLimits, LQRConfig, make_lqr, oracle_tracker

        design = LQRConfig(alpha_deg=alpha_deg, flare_clearance_ft=cfg.demo_flare_clearance_ft,
                           limits=BrysonLimits(fin_norm=cfg.demo_fin_norm), alpha_limit_deg=cfg.demo_alpha_limit_deg)
        if cfg.demonstrator == ORACLE:
            return oracle_tracker(env, design)
        return make_lqr(cfg.demonstrator, env.launch, design, course_deg=math.degrees(self.course_rad))
