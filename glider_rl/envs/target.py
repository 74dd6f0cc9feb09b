"""The target task: glide to a ground point inside the reachable footprint and touch down on it.

``gymnasium.make("glider_rl/VTailGlider-Target-v0")`` is :class:`GliderEnv` with an aim point,
three observation channels that say where it is, and a reward for a small miss at impact.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from glider_rl.common.units import FT_TO_M, M_TO_FT, from_course_frame, wrap_pi
from glider_rl.dynamics.footprint import Footprint, FootprintConfig, footprint
from glider_rl.dynamics.optimal import SteadyWind
from glider_rl.envs.glider_env import EnvConfig, GliderEnv, as_launch
from glider_rl.envs.reward import Flight, left_envelope
from glider_rl.sim.launch import LaunchCondition


@dataclass(frozen=True)
class Aim:
    """An aim point on the ground, m along and across (positive right) the course from the launch point."""

    downrange_m: float
    crossrange_m: float


@dataclass(frozen=True)
class TargetConfig:
    """How aim points are drawn and how a miss is rewarded."""

    range_share: tuple[float, float] = (0.15, 0.90)
    """A drawn aim point's distance, as a share of the footprint's range at its bearing (issue 25's set)."""
    footprint: FootprintConfig = field(default_factory=FootprintConfig)
    """The footprint aim points are drawn in (the nominal aircraft's, calm air, carried by the run's steady wind)."""
    hit_scale_m: float = 100.0
    """The impact reward is ``hit_reward * exp(-miss / hit_scale_m)``."""
    hit_reward: float = 10.0
    """The impact reward of a miss of 0 m."""
    envelope_penalty: float = 10.0
    """Subtracted when the glide ends outside the envelope (alpha, beta, Mach, bounds, NaN)."""


class TargetEnv(GliderEnv):
    """:class:`GliderEnv`'s glide, flown to an aim point on the ground.

    ## Aim point

    ``reset(options={"aim": {"downrange_m": ..., "crossrange_m": ...}})`` places it, in m along
    and across (positive right) the course from the launch point; otherwise it is drawn from the
    env's ``np_random``, after everything the glide task draws (so a seed's launch, wind and
    turbulence are the glide task's): a bearing uniform over the circle and a distance uniform
    over ``range_share`` (15-90 %) of the footprint's range at that bearing. The footprint
    (``glider_rl.dynamics.footprint``) is the nominal aircraft's from the nominal launch in calm
    air, carried by the run's steady wind (:meth:`Footprint.drifted`); ``info["aim_reachable"]``
    says whether the aim point lies inside it. An unreachable aim point is a fact of the
    scenario, not a failure of the controller: report it apart.

    ## Observation Space

    The glide task's observation (``observation=``, default ``"extended"``) and three channels:

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | n | horizontal distance to the aim point | ft | 0 | 1e6 |
    | n+1 | the aim point's bearing minus the ground track (positive right) | rad | -pi | pi |
    | n+2 | energy margin: the estimated reach toward the aim point minus its distance | ft | -1e6 | 1e6 |

    The reach is the footprint's range at the aim point's bearing off the ground track, scaled by
    the energy height now over the launch's (exact at the launch, an estimate later). Under
    ``uncertainty`` the channels come from the sensed position and ground velocity.

    ## Rewards

    ``(d_prev - d) / d_0`` per step, with ``d`` the distance to the aim point (potential-based:
    it sums to ``1 - miss / d_0`` over a glide), plus ``hit_reward * exp(-miss / hit_scale_m)``
    at the ground and minus ``envelope_penalty`` for an end outside the envelope. A return is at
    most ``1 + hit_reward`` (11 by default). ``info["reward_terms"]`` names the parts.

    ## Episode End

    As the glide task. ``info["miss_m"]`` is the distance on the WGS84 ellipsoid (geodesic, by
    geographiclib) from JSBSim's latitude and longitude to the aim point's, every step: at a
    ``ground`` end it is the miss. ``info["target_distance_m"]`` is the same distance in the
    launch's local frame (P_N, P_E). ``reset``'s info adds ``aim_downrange_m``, ``aim_crossrange_m``,
    ``aim_range_share`` and ``aim_reachable``.

    ## Arguments

    ``TargetEnv(config, target=TargetConfig(), **kwargs)``: the glide task's arguments (its
    ``reward`` is replaced by this one) and :class:`TargetConfig`.
    """

    def __init__(self, config: EnvConfig | None = None, render_mode: str | None = None,
                 target: TargetConfig | None = None, **overrides: Any) -> None:
        overrides.setdefault("observation", "extended")
        super().__init__(config, render_mode, **overrides)
        self.target = target or TargetConfig()
        low, high = self.observation_space.low, self.observation_space.high
        self.observation_space = gym.spaces.Box(
            np.append(low, np.array([0.0, -math.pi, -1.0e6], dtype=np.float32)),
            np.append(high, np.array([1.0e6, math.pi, 1.0e6], dtype=np.float32)), dtype=np.float32)
        self.reward_fn = self._reward
        self._footprints: dict[tuple, Footprint] = {}
        self.aim = Aim(0.0, 0.0)
        self.aim_share, self.aim_reachable = 0.0, False
        self._aim_ft = (0.0, 0.0)
        self._aim_geodetic = (0.0, 0.0)
        self._start_ft = 1.0
        self._launch_energy_ft = 1.0
        self.active_footprint: Footprint | None = None

    def footprint_of(self, launch: LaunchCondition | None = None) -> Footprint:
        """The calm footprint of a nominal launch (default the env's), cached on disk and per env."""
        lc = launch or self.launch
        key = (lc.altitude_ft, lc.mach, lc.gamma_deg, lc.latitude_deg)
        if key not in self._footprints:
            self._footprints[key] = footprint(lc, config=self.target.footprint)
        return self._footprints[key]

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        options = dict(options or {})
        given = options.pop("aim", None)
        nominal = as_launch(options.get("launch", self.launch))
        _, info = super().reset(seed=seed, options=options)
        calm = self.footprint_of(nominal)
        self.active_footprint = calm.drifted(SteadyWind.of(self.active_conditions))
        self.aim, share = self._place(given, calm)
        self._aim_ft = (self.aim.downrange_m * M_TO_FT, self.aim.crossrange_m * M_TO_FT)
        north, east = from_course_frame(*self._aim_ft, self._course)
        self._aim_geodetic = self.sim.geodetic_of(north, east)
        self._start_ft = max(self._distance_ft(self._flight), 1.0)
        self._launch_energy_ft = self._seen.energy_height_ft
        self.aim_share = share
        self.aim_reachable = self.active_footprint.reachable(self.aim.downrange_m, self.aim.crossrange_m)
        info.update(aim_downrange_m=self.aim.downrange_m, aim_crossrange_m=self.aim.crossrange_m,
                    aim_range_share=share, aim_reachable=self.aim_reachable)
        self._target_info(info)
        return self._observe_target(self._last_obs, self._seen), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        _, reward, terminated, truncated, info = super().step(action)
        self._target_info(info)
        return self._observe_target(self._last_obs, self._seen), reward, terminated, truncated, info

    # ----------------------------------------------------------------- internals
    def _observe(self, x: list[float], flight: Flight) -> np.ndarray:
        self._last_obs = super()._observe(x, flight)
        return self._last_obs

    def _place(self, given: Mapping[str, float] | Aim | None, calm: Footprint) -> tuple[Aim, float]:
        """The aim point given, or one drawn in the calm footprint; and its share of that footprint's range there."""
        if given is not None:
            aim = given if isinstance(given, Aim) else Aim(**given)
            if not (math.isfinite(aim.downrange_m) and math.isfinite(aim.crossrange_m)):
                raise ValueError(f"the aim point must be finite, got {aim}")
            bearing = math.atan2(aim.crossrange_m, aim.downrange_m)
            return aim, math.hypot(aim.downrange_m, aim.crossrange_m) / calm.range_at(bearing)
        low, high = self.target.range_share
        bearing = float(self.np_random.uniform(-math.pi, math.pi))
        share = float(self.np_random.uniform(low, high))
        distance = share * calm.range_at(bearing)  # calm: a planner is not told the wind
        return Aim(distance * math.cos(bearing), distance * math.sin(bearing)), share

    def _distance_ft(self, flight: Flight) -> float:
        return math.hypot(self._aim_ft[0] - flight.downrange_ft, self._aim_ft[1] - flight.crossrange_ft)

    def _observe_target(self, obs: np.ndarray, seen: Flight) -> np.ndarray:
        distance = self._distance_ft(seen)
        bearing = math.atan2(self._aim_ft[1] - seen.crossrange_ft, self._aim_ft[0] - seen.downrange_ft)
        off_track = wrap_pi(bearing - seen.course_error_rad)
        reach_ft = (self.active_footprint.range_at(off_track) * M_TO_FT
                    * seen.energy_height_ft / self._launch_energy_ft)
        extra = np.clip([distance, off_track, reach_ft - distance], self.observation_space.low[-3:],
                        self.observation_space.high[-3:])
        return np.append(obs, extra).astype(np.float32)

    def miss_m(self) -> float:
        """The distance (m) on the WGS84 ellipsoid from the vehicle's latitude and longitude to the aim point's."""
        from geographiclib.geodesic import Geodesic

        lat, lon = self.sim.geodetic()
        geodesic = Geodesic.WGS84.Inverse(math.degrees(lat), math.degrees(lon), math.degrees(self._aim_geodetic[0]),
                                          math.degrees(self._aim_geodetic[1]), Geodesic.DISTANCE)
        return geodesic["s12"]

    def _target_info(self, info: dict[str, Any]) -> None:
        info["miss_m"] = self.miss_m()
        info["target_distance_m"] = self._distance_ft(self._flight) * FT_TO_M

    def _reward(self, prev: Flight, now: Flight, action: Any, termination: str | None) -> tuple[float, dict]:
        d_prev, d_now = self._distance_ft(prev), self._distance_ft(now)
        terms = {"progress": (d_prev - d_now) / self._start_ft, "hit": 0.0, "envelope": 0.0}
        if termination == "ground":
            terms["hit"] = self.target.hit_reward * math.exp(-d_now * FT_TO_M / self.target.hit_scale_m)
        elif left_envelope(termination):
            terms["envelope"] = -self.target.envelope_penalty
        return sum(terms.values()), terms
