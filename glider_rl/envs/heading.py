"""The Heading rung: hold a commanded course and Mach, with new commands drawn during the episode.

``gymnasium.make("glider_rl/VTailGlider-Heading-v0")`` is :class:`GliderEnv` with two command
channels in the observation, as LAG's heading task has them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import gymnasium as gym
import numpy as np

from glider_rl.common.units import wrap_pi
from glider_rl.envs.glider_env import EnvConfig, GliderEnv, as_launch
from glider_rl.envs.ladder import Curriculum, as_config, closeness, spread
from glider_rl.envs.reward import Flight, left_envelope

COMMAND_CHANNELS = ("course_command_error_rad", "mach_command_error")


@dataclass(frozen=True)
class HeadingConfig:
    """The commands (half-widths at curriculum level 1), the start's spread, and the score's bounds.

    Mach, not calibrated airspeed: above the crossover altitude (about 30,000 ft) an autopilot
    holds Mach, and the launches are at 35,000 ft.
    """

    level: float = 1.0
    """The curriculum level in [0, 1]: the share of each half-width below the commands and the start draw from."""
    episode_s: float = 120.0
    """The episode's length."""
    command_interval_s: float = 40.0
    """A new command is drawn at the start and every this many seconds (three in an episode)."""
    course_deg: float = 90.0
    """A course command's half-width about the launch course."""
    mach: float = 0.08
    """A Mach command's half-width about the launch Mach."""
    mach_range: tuple[float, float] = (0.5, 0.85)
    """Mach commands are clipped into this (inside the envelope's 0.2..0.95, short of the drag rise's top)."""
    start_altitude_ft: float = 3_000.0
    """The start's altitude half-width about the launch's."""
    start_mach: float = 0.05
    """The start's Mach half-width about the launch's."""
    course_bound_deg: float = 30.0
    """The score's course bound: an error this large scores 0 on the course half."""
    mach_bound: float = 0.05
    """The score's Mach bound."""
    course_scale_deg: float = 10.0
    """The reward's course scale (``closeness``)."""
    mach_scale: float = 0.02
    """The reward's Mach scale."""
    envelope_penalty: float = 1.0
    """Subtracted when the episode ends outside the envelope."""


class HeadingEnv(Curriculum, GliderEnv):
    """Hold a commanded course (ground track) and Mach for 120 s; the commands change every 40 s.

    ## Starting State

    The launch (default ``LC2``), its altitude and Mach each drawn uniform on ``+-L`` times
    3,000 ft and 0.05 at the curriculum level ``L``. At 0, 40 and 80 s a command is drawn: a
    course uniform on the launch course ``+-L * 90 deg`` and a Mach uniform on the launch Mach
    ``+-L * 0.08`` (clipped to 0.5..0.85). At ``L = 0`` the command is the launch's course and
    Mach throughout.

    ## Observation Space

    The glide task's (``observation="extended"`` by default) and two channels, from the sensors:

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | n | the course command minus the ground track | rad | -pi | pi |
    | n+1 | the Mach command minus the Mach | - | -1 | 1 |

    ## Rewards

    Per step ``closeness * dt / episode_s``, ``closeness = 1 / (1 + mean((e / s)^2))`` over the course
    error (scale 10 deg) and the Mach error (0.02): a return is at most 1, less
    ``envelope_penalty`` (1) at an end outside the envelope.

    ## Score

    ``info["score"]`` at the last step: the mean over the episode's steps of
    ``(max(0, 1 - |course error| / 30 deg) + max(0, 1 - |Mach error| / 0.05)) / 2``; the steps an
    end cut off count as 0. ``info["course_command_deg"]`` and ``info["mach_command"]`` say the command.

    ## Episode End

    As the glide task; truncated at ``episode_s`` (120 s).

    ## Arguments

    ``HeadingEnv(config, heading=HeadingConfig(), **kwargs)``: the glide task's arguments (its
    ``max_flight_time_s`` is the episode's length, its ``reward`` this one) and :class:`HeadingConfig`.
    ``reset(options={"level": ...})`` and ``set_curriculum_level`` set the curriculum level.
    """

    def __init__(self, config: EnvConfig | None = None, render_mode: str | None = None,
                 heading: HeadingConfig | Mapping[str, Any] | None = None, **overrides: Any) -> None:
        self.heading = cfg = as_config(heading, HeadingConfig)
        overrides.setdefault("observation", "extended")
        overrides.setdefault("launch", "LC2")
        super().__init__(config, render_mode, max_flight_time_s=cfg.episode_s, **overrides)
        low, high = self.observation_space.low, self.observation_space.high
        self.observation_space = gym.spaces.Box(np.append(low, np.array([-math.pi, -1.0], dtype=np.float32)),
                                                np.append(high, np.array([math.pi, 1.0], dtype=np.float32)),
                                                dtype=np.float32)
        self.reward_fn = self._reward
        self._scales = (math.radians(cfg.course_scale_deg), cfg.mach_scale)
        self._level = self._episode_level = cfg.level
        self._command = (0.0, 0.0)  # course (rad), Mach
        self._next_command_s = 0.0
        self._score_sum = 0.0
        self._steps_total = round(cfg.episode_s / self.dt_s)

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        options, self._episode_level = self._begin(seed, options)
        cfg, lc = self.heading, as_launch(options.pop("launch", self.launch))
        start = replace(lc, altitude_ft=lc.altitude_ft + spread(self.np_random, self._episode_level,
                                                                 cfg.start_altitude_ft),
                        mach=lc.mach + spread(self.np_random, self._episode_level, cfg.start_mach))
        obs, info = super().reset(options={**options, "launch": start})
        self._score_sum = 0.0
        self._next_command_s = cfg.command_interval_s
        self._draw_command()
        info.update(self._command_info())
        return self._with_command(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = super().step(action)
        course_error, mach_error = self._errors(self._flight)
        cfg = self.heading
        self._score_sum += 0.5 * (max(0.0, 1.0 - abs(course_error) / math.radians(cfg.course_bound_deg))
                                  + max(0.0, 1.0 - abs(mach_error) / cfg.mach_bound))
        if terminated or truncated:
            info["score"] = self._score_sum / self._steps_total
        elif info["time_s"] >= self._next_command_s - 1e-9:
            self._draw_command()
            self._next_command_s += cfg.command_interval_s
        info.update(self._command_info())
        return self._with_command(obs), reward, terminated, truncated, info

    # ----------------------------------------------------------------- internals
    def _draw_command(self) -> None:
        cfg, rng, level = self.heading, self.np_random, self._episode_level
        course = self._course + math.radians(spread(rng, level, cfg.course_deg))
        mach = min(max(self.active_launch.mach + spread(rng, level, cfg.mach), cfg.mach_range[0]), cfg.mach_range[1])
        self._command = (course, mach)

    def _errors(self, flight: Flight) -> tuple[float, float]:
        """The command minus the ground track (rad) and minus the Mach, of a flight (the truth or the sensed)."""
        return wrap_pi(self._command[0] - (self._course + flight.course_error_rad)), self._command[1] - flight.mach

    def _with_command(self, obs: np.ndarray) -> np.ndarray:
        extra = np.clip(self._errors(self._seen), self.observation_space.low[-2:], self.observation_space.high[-2:])
        return np.append(obs, extra).astype(np.float32)

    def _command_info(self) -> dict[str, float]:
        return {"course_command_deg": math.degrees(self._command[0]), "mach_command": self._command[1]}

    def _reward(self, prev: Flight, now: Flight, action: Any, termination: str | None) -> tuple[float, dict]:
        terms = {"closeness": closeness(self._errors(now), self._scales) * self.dt_s / self.heading.episode_s,
                 "envelope": -self.heading.envelope_penalty if left_envelope(termination) else 0.0}
        return sum(terms.values()), terms
