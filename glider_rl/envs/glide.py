"""The Glide rung: the maximum-range glide, scored against the range limit, with curriculum starts along it.

``gymnasium.make("glider_rl/VTailGlider-Glide-v0")`` is :class:`GliderEnv` with the ``range``
reward, the ``extended`` observation, a score in [0, 1] and a start anywhere along the
optimal glide at curriculum levels above 0.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from glider_rl.dynamics.optimal import OptimalControlError, OptimalGlide, SteadyWind, limit
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.glider_env import MAX_FLIGHT_TIME_S, EnvConfig, GliderEnv, as_launch
from glider_rl.envs.ladder import Curriculum, as_config, spread
from glider_rl.sim.conditions import get_conditions
from glider_rl.sim.envelope import COURSE_TOLERANCE_KM
from glider_rl.sim.launch import LaunchCondition

_ALPHA_MARGIN_DEG, _MACH_MARGIN = 1.0, 0.01  # a curriculum start's distance inside the envelope


def _inside(value: float, bounds: tuple[float, float], margin: float) -> float:
    return min(max(value, bounds[0] + margin), bounds[1] - margin)


@dataclass(frozen=True)
class GlideConfig:
    """Where along the glide an episode starts, how long it may be, and whether its score is solved."""

    level: float = 0.0
    """The curriculum level in [0, 1]: an episode starts a uniform share in [0, level] of the way along the optimal
    glide (0: at the launch), off that glide's alpha and Mach by up to ``level`` times the half-widths below."""
    alpha_deg: float = 3.0
    """The start's angle-of-attack half-width about the optimal glide's."""
    mach: float = 0.05
    """The start's Mach half-width about the optimal glide's."""
    launch_share: float = 0.0
    """The chance, in [0, 1], that an episode starts at the launch itself whatever the level: the first seconds of
    every glide that ``glider-compare`` flies, which a uniform draw along the glide reaches in few episodes."""
    episode_s: float = MAX_FLIGHT_TIME_S
    """The truncation time: a short one with a curriculum gives short episodes that bootstrap at truncation and
    still cover the whole glide."""
    launches: tuple[str, ...] = ()
    """The launches an episode's start is drawn from, uniformly (e.g. ``("LC1", "LC2")``); empty: the env's launch.
    A launch in ``reset(options=...)`` overrides it."""
    conditions: tuple[str, ...] = ()
    """The conditions an episode is flown in, drawn uniformly (e.g. ``("calm", "random-wind+turbulence")``); empty:
    the env's condition. A condition in ``reset(options=...)`` overrides it."""
    score: bool = True
    """Solve the range limit from each start (cached; a new start or wind costs one IPOPT solve, seconds) to give
    ``info["score"]``. Off for training envs whose starts are all new."""

    def __post_init__(self) -> None:
        if not 0.0 <= self.launch_share <= 1.0:
            raise ValueError(f"launch_share must be in [0, 1], got {self.launch_share}")


class GlideEnv(Curriculum, GliderEnv):
    """Today's maximum-range glide (:class:`GliderEnv`) as a rung of the ladder.

    ## Starting State

    At curriculum level 0 (default) the launch (default ``LC2``; ``GlideConfig.launches`` draws
    one of several per episode, ``GlideConfig.conditions`` the conditions). At level ``L`` a share ``u``
    uniform on ``[0, L]`` of the way along the launch's optimal glide in calm air (by time, the
    cached range limit of ``glider_rl.dynamics.optimal``): its altitude, Mach, flight-path angle
    and alpha there, with alpha and Mach off by uniform ``+-L`` times 3 deg and 0.05.
    ``GlideConfig.launch_share`` of the episodes start at the launch whatever the level.
    Downrange is measured from where the episode starts.

    ## Observation and Action Space

    The glide task's; ``observation="extended"`` by default.

    ## Rewards

    ``reward="range"`` by default (``glider_rl.envs.reward``): the distance along the course per
    unit energy spent, less course, rate and envelope penalties; steps O(0.1-1).
    ``reward="glide"`` is what PPO learns the glide from scratch on (``configs/benchmark/ppo.yml``):
    the downrange less 5 times the cross-range, shaped by the range the limit still flies from
    the energy height; steps O(0.01) km, one of O(1-100) km at the end.

    ## Score

    ``info["score"]`` at the last step: the downrange at the ground over the range limit from the
    episode's start in the run's steady wind (what that start could have reached), 0 for a glide
    that did not succeed as ``glider-compare`` counts success: on the ground within 1 km of the
    course (a glide 44 km off course is not a range), and 0 for any other end (envelope, bounds,
    truncation). ``GlideConfig(score=False)`` skips the solve and
    gives NaN.

    ## Episode End

    As the glide task; truncated at ``episode_s`` (default 1500 s).

    ## Arguments

    ``GlideEnv(config, glide=GlideConfig(), **kwargs)``: the glide task's arguments and
    :class:`GlideConfig`. ``reset(options={"level": ...})`` and ``set_curriculum_level`` set the level.
    """

    def __init__(self, config: EnvConfig | None = None, render_mode: str | None = None,
                 glide: GlideConfig | Mapping[str, Any] | None = None, **overrides: Any) -> None:
        self.glide = cfg = as_config(glide, GlideConfig)
        for key, value in (("observation", "extended"), ("launch", "LC2"), ("reward", "range")):
            overrides.setdefault(key, value)
        super().__init__(config, render_mode, max_flight_time_s=cfg.episode_s, **overrides)
        self._level = cfg.level
        self._launches = tuple(as_launch(launch) for launch in cfg.launches)  # a name not known fails here
        self._conditions = tuple(get_conditions(condition) for condition in cfg.conditions)
        self._optimal: dict[LaunchCondition, OptimalGlide] = {}

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        options, level = self._begin(seed, options)
        start = self.start(as_launch(options.pop("launch", self._one_of(self._launches, self.launch))), level)
        condition = options.pop("condition", self._one_of(self._conditions, self.conditions))
        obs, info = super().reset(options={**options, "launch": start, "condition": condition})
        info["start_share"] = self._share
        return obs, info

    def _one_of(self, choices: tuple[Any, ...], default: Any) -> Any:
        """An episode's launch or condition: one of ``choices``, drawn uniformly, or ``default`` when there are none."""
        return choices[int(self.np_random.integers(len(choices)))] if choices else default

    def start(self, launch: LaunchCondition, level: float) -> LaunchCondition:
        """The start at ``level``: the launch itself at 0 (and in ``launch_share`` of episodes), else a point along
        its optimal glide, drawn."""
        # drawn only when asked for, so that a config without it keeps its seeds' starts
        chance = self.glide.launch_share
        at_launch = level == 0.0 or (chance > 0.0 and float(self.np_random.uniform()) < chance)
        self._share = share = 0.0 if at_launch else float(self.np_random.uniform(0.0, level))
        if at_launch:
            return launch
        path, envelope = self._path(launch).schedule, self.config.envelope
        t = share * float(path["t_s"].iloc[-1])
        at = {k: float(np.interp(t, path["t_s"], path[k])) for k in ("h_ft", "mach", "alpha_deg", "gamma_deg")}
        alpha = at["alpha_deg"] + spread(self.np_random, level, self.glide.alpha_deg)
        mach = at["mach"] + spread(self.np_random, level, self.glide.mach)
        # inside the envelope by a margin: the float's alpha (up to 18 deg) plus the spread would start outside it
        return replace(launch, altitude_ft=at["h_ft"], gamma_deg=at["gamma_deg"],
                       alpha_deg=_inside(alpha, envelope.alpha_deg, _ALPHA_MARGIN_DEG),
                       mach=_inside(mach, envelope.mach, _MACH_MARGIN))

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = super().step(action)
        if terminated or truncated:
            info["score"] = self.score(info["termination"], info["downrange_m"], info["crossrange_m"])
        return obs, reward, terminated, truncated, info

    def score(self, termination: str | None, downrange_m: float, crossrange_m: float) -> float:
        """The downrange over the range limit from this episode's start in its steady wind; 0 unless it succeeded:
        reached the ground within ``COURSE_TOLERANCE_KM`` of the course (``glider-compare``'s success)."""
        if not self.glide.score:
            return float("nan")
        if termination != "ground" or abs(crossrange_m) >= COURSE_TOLERANCE_KM * 1000.0:
            return 0.0
        try:
            optimum = limit(self.active_launch, SteadyWind.of(self.active_conditions), load_polar(self.sim))
        except OptimalControlError:
            return float("nan")
        return max(0.0, downrange_m / (optimum.range_km * 1000.0))

    def _path(self, launch: LaunchCondition) -> OptimalGlide:
        """The launch's optimal glide in calm air (cached here and on disk): the curriculum's starts lie along it."""
        if launch not in self._optimal:
            self._optimal[launch] = limit(launch, SteadyWind(), load_polar(self.sim))
        return self._optimal[launch]

