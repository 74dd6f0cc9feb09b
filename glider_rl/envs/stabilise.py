"""The Stabilise rung: recover from an upset to a wings-level glide and hold it.

``gymnasium.make("glider_rl/VTailGlider-Stabilise-v0")`` is :class:`GliderEnv` started in an
upset and scored on how much of the hold window it spends inside a tolerance band.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from glider_rl.envs.glider_env import EnvConfig, GliderEnv, as_launch
from glider_rl.envs.ladder import Curriculum, as_config, closeness, spread
from glider_rl.envs.reward import Flight, left_envelope
from glider_rl.sim import properties as prop
from glider_rl.sim.launch import LaunchCondition

_PHI = 3  # eq. (2)'s roll in the state vector


@dataclass(frozen=True)
class StabiliseConfig:
    """The upset drawn at reset (half-widths at curriculum level 1), the band and the windows.

    The upset's reach is an unusual-attitude recovery's (FAA Airplane Upset Recovery Training Aid,
    rev. 2: bank beyond 45 deg, nose 10 deg off), scaled to a UAV that starts near its trim. The
    band is an autopilot's wings-level hold: roll inside 5 deg (FAA AC 25.1329-1C's bank-hold
    tolerance is +-5 deg), rates that a passenger would not feel.
    """

    level: float = 1.0
    """The curriculum level in [0, 1]: the share of each half-width below the upset draws from (0: no upset)."""
    roll_deg: float = 60.0
    """Roll angle half-width."""
    gamma_deg: float = 10.0
    """Flight-path angle half-width (nose up or down)."""
    alpha_deg: float = 3.0
    """Angle-of-attack half-width about the launch's."""
    beta_deg: float = 5.0
    """Sideslip half-width."""
    rates_dps: tuple[float, float, float] = (30.0, 10.0, 10.0)
    """Body rate half-widths P, Q, R."""
    mach: float = 0.1
    """Mach half-width about the launch's (off-trim speed)."""
    altitude_ft: float = 3_000.0
    """Altitude half-width about the launch's."""
    recovery_s: float = 30.0
    """The time given to recover before the hold window starts."""
    hold_s: float = 60.0
    """The hold window the score is taken over; the episode is ``recovery_s + hold_s`` long."""
    band_roll_deg: float = 5.0
    """The band: abs(roll) at most this..."""
    band_rate_dps: float = 5.0
    """...every body rate at most this..."""
    band_beta_deg: float = 2.0
    """...and abs(sideslip) at most this."""
    envelope_penalty: float = 1.0
    """Subtracted when the episode ends outside the envelope."""


class StabiliseEnv(Curriculum, GliderEnv):
    """Recover the glide UAV from an upset to a wings-level glide and hold it for 60 s.

    ## Starting State

    The launch (default ``LC2``) with an upset drawn from ``np_random`` at the curriculum level
    ``L`` (:class:`StabiliseConfig`): roll, flight-path angle, angle of attack, sideslip, the body
    rates, Mach and altitude each uniform on ``+-L`` times its half-width (60 deg, 10 deg, 3 deg,
    5 deg, 30/10/10 deg/s, 0.1, 3,000 ft at ``L = 1``). ``L = 0`` starts at the launch itself.
    The course is the launch heading.

    ## Observation and Action Space

    The glide task's, ``observation="extended"`` by default (19 values, see :class:`GliderEnv`).

    ## Rewards

    Per step ``closeness * dt / hold_s``, ``closeness = 1 / (1 + mean((e / b)^2))`` over the roll,
    the three body rates and the sideslip, each against its band ``b`` (5 deg, 5 deg/s, 2 deg): 1
    on a wings-level, steady glide, 0.5 with every channel at its band edge, a slope however far
    off. A return is at most ``(recovery_s + hold_s) / hold_s`` (1.5), less ``envelope_penalty``
    (1) at an end outside the envelope. ``info["reward_terms"]`` has ``closeness`` and ``envelope``.

    ## Score

    ``info["score"]`` at the last step: the share of the hold window (after ``recovery_s``, 30 s)
    spent inside the band (every channel within its bound at once); a window cut short by an end
    counts its missing steps as outside. ``info["in_band"]`` says it per step.

    ## Episode End

    As the glide task; truncated at ``recovery_s + hold_s`` (90 s).

    ## Arguments

    ``StabiliseEnv(config, stabilise=StabiliseConfig(), **kwargs)``: the glide task's arguments
    (its ``max_flight_time_s`` is the episode's length, its ``reward`` is this one) and
    :class:`StabiliseConfig`. ``reset(options={"level": ...})`` sets the level for one episode,
    ``set_curriculum_level`` for the episodes after.
    """

    def __init__(self, config: EnvConfig | None = None, render_mode: str | None = None,
                 stabilise: StabiliseConfig | Mapping[str, Any] | None = None, **overrides: Any) -> None:
        self.stabilise = cfg = as_config(stabilise, StabiliseConfig)
        overrides.setdefault("observation", "extended")
        overrides.setdefault("launch", "LC2")
        super().__init__(config, render_mode, max_flight_time_s=cfg.recovery_s + cfg.hold_s, **overrides)
        self.reward_fn = self._reward
        self._bands = (math.radians(cfg.band_roll_deg), *(math.radians(cfg.band_rate_dps),) * 3,
                       math.radians(cfg.band_beta_deg))
        self._level = cfg.level
        self._roll = 0.0
        self._in_band_steps = 0
        self._hold_steps = round(cfg.hold_s / self.dt_s)

    def reset(self, *, seed: int | None = None, options: Mapping[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        options, level = self._begin(seed, options)
        upset = self.upset(options.pop("launch", self.launch), level)
        self._in_band_steps = 0
        obs, info = super().reset(options={**options, "launch": upset})
        self._roll = info["state"][_PHI]
        info["upset"] = {k: getattr(upset, k) for k in ("roll_deg", "gamma_deg", "alpha_deg", "beta_deg", "p_dps",
                                                         "q_dps", "r_dps", "mach", "altitude_ft")}
        return obs, info

    def upset(self, launch: str | LaunchCondition | Mapping[str, float], level: float) -> LaunchCondition:
        """The launch with an upset drawn at ``level`` from ``np_random``."""
        cfg, rng, lc = self.stabilise, self.np_random, as_launch(launch)
        p, q, r = (spread(rng, level, h) for h in cfg.rates_dps)
        return replace(lc,
                       roll_deg=spread(rng, level, cfg.roll_deg),
                       gamma_deg=lc.gamma_deg + spread(rng, level, cfg.gamma_deg),
                       alpha_deg=lc.alpha_deg + spread(rng, level, cfg.alpha_deg),
                       beta_deg=spread(rng, level, cfg.beta_deg),
                       p_dps=p, q_dps=q, r_dps=r,
                       mach=lc.mach + spread(rng, level, cfg.mach),
                       altitude_ft=lc.altitude_ft + spread(rng, level, cfg.altitude_ft))

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = super().step(action)
        self._roll = info["state"][_PHI]
        errors = self._errors(self._roll, self._flight)
        info["in_band"] = in_band = all(abs(e) <= b for e, b in zip(errors, self._bands, strict=True))
        if in_band and info["time_s"] > self.stabilise.recovery_s + 1e-9:
            self._in_band_steps += 1
        if terminated or truncated:
            info["score"] = self._in_band_steps / self._hold_steps
        return obs, reward, terminated, truncated, info

    # ----------------------------------------------------------------- internals
    @staticmethod
    def _errors(roll_rad: float, flight: Flight) -> tuple[float, ...]:
        return roll_rad, flight.p, flight.q, flight.r, flight.beta_rad

    def _bind_nodes(self) -> None:
        super()._bind_nodes()
        self._phi = self.sim.node(prop.STATE[_PHI].name)  # the reward's roll: Flight carries no attitude

    def _reward(self, prev: Flight, now: Flight, action: Any, termination: str | None) -> tuple[float, dict]:
        # a nonfinite or state_bounds end is scored on the last flight inside the bounds, as GliderEnv's flight is
        roll = self._phi.get_double_value() if termination not in ("nonfinite", "state_bounds") else self._roll
        terms = {"closeness": closeness(self._errors(roll, now), self._bands) * self.dt_s / self.stabilise.hold_s,
                 "envelope": -self.stabilise.envelope_penalty if left_envelope(termination) else 0.0}
        return sum(terms.values()), terms
