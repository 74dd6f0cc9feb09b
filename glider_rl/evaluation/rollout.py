"""Fly a policy through one episode of the env and keep its trajectory and summary."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pandas as pd

from glider_rl.common.units import FT_TO_M, RAD_TO_DEG
from glider_rl.controllers.policy import Policy
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.sim.envelope import COURSE_TOLERANCE_KM

STATE_COLUMNS = ("U_fps", "V_fps", "W_fps", "phi_deg", "theta_deg", "psi_deg", "P_dps", "Q_dps", "R_dps",
                 "h_ft", "north_ft", "east_ft")
_STATE_SCALE = np.array([1.0, 1.0, 1.0, *(RAD_TO_DEG,) * 6, 1.0, 1.0, 1.0])
INFO_COLUMNS = ("downrange_m", "crossrange_m", "alpha_deg", "beta_deg", "mach")
TRAJECTORY_COLUMNS = ("t_s", *STATE_COLUMNS, *INFO_COLUMNS, "rcf_cmd", "lcf_cmd", "rcf_deg", "lcf_deg", "reward")


def reached_ground(termination: Any) -> Any:
    """Ended on the ground inside the envelope (a termination string, or a pandas column of them)."""
    return termination == "ground"


def on_course(crosstrack_km: Any, course_tolerance_km: float = COURSE_TOLERANCE_KM) -> Any:
    """abs(cross-track) at the end under the tolerance (a number, or a pandas column)."""
    return abs(crosstrack_km) < course_tolerance_km


def succeeded(termination: Any, crosstrack_km: Any, course_tolerance_km: float = COURSE_TOLERANCE_KM) -> Any:
    """A glide's success, the one definition: it reached the ground, on course (scalars or pandas columns)."""
    return reached_ground(termination) & on_course(crosstrack_km, course_tolerance_km)


@dataclass(frozen=True)
class Summary:
    """One glide in SI where users read it: what summary.csv holds per run."""

    range_km: float
    crosstrack_km: float
    flight_time_s: float
    impact_north_km: float
    impact_east_km: float
    mean_alpha_deg: float
    max_abs_beta_deg: float
    rms_p_dps: float
    rms_r_dps: float
    fin_effort: float  # mean over steps of |RCF| + |LCF| change per step (normalised units)
    episode_return: float
    termination: str

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    def succeeded(self, course_tolerance_km: float = COURSE_TOLERANCE_KM) -> bool:
        """Reached the ground inside the envelope, on course (:func:`succeeded`)."""
        return bool(succeeded(self.termination, self.crosstrack_km, course_tolerance_km))


@dataclass(frozen=True)
class Episode:
    trajectory: pd.DataFrame  # TRAJECTORY_COLUMNS, one row per agent step (row 0: the launch)
    summary: Summary


def fly(env: GliderEnv, policy: Policy, seed: int | None = None,
        options: Mapping[str, Any] | None = None) -> Episode:
    """One episode from ``reset(seed)``; a diverging sim ends it with its termination, never raises."""
    obs, info = env.reset(seed=seed, options=options)
    policy.reset()
    rows = [_row(info, (math.nan, math.nan), 0.0)]
    termination, total = "truncated", 0.0
    while True:
        action = np.asarray(policy(obs), dtype=np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        rows.append(_row(info, np.clip(action, -1.0, 1.0), reward))
        if terminated or truncated:
            termination = info["termination"] or "truncated"
            break
    trajectory = pd.DataFrame(rows, columns=TRAJECTORY_COLUMNS)
    return Episode(trajectory, summarise(trajectory, total, termination))


def _row(info: Mapping[str, Any], action: Any, reward: float) -> list[float]:
    """The trajectory row: eq. (2) as JSBSim has it (unclipped, whatever the policy observes)."""
    return [info["time_s"], *(np.asarray(info["state"]) * _STATE_SCALE),
            *(info[k] for k in INFO_COLUMNS), float(action[0]), float(action[1]),
            info["rcf_deg"], info["lcf_deg"], reward]


def summarise(t: pd.DataFrame, episode_return: float, termination: str) -> Summary:
    steps = t.iloc[1:]
    effort = np.abs(np.diff(t[["rcf_cmd", "lcf_cmd"]].to_numpy()[1:], axis=0)).sum(axis=1)
    last = t.iloc[-1]
    return Summary(
        range_km=float(last.downrange_m) / 1000.0,
        crosstrack_km=float(last.crossrange_m) / 1000.0,
        flight_time_s=float(last.t_s),
        impact_north_km=float(last.north_ft) * FT_TO_M / 1000.0,
        impact_east_km=float(last.east_ft) * FT_TO_M / 1000.0,
        mean_alpha_deg=float(steps.alpha_deg.mean()),
        max_abs_beta_deg=float(steps.beta_deg.abs().max()),
        rms_p_dps=float(np.sqrt(np.mean(steps.P_dps**2))),
        rms_r_dps=float(np.sqrt(np.mean(steps.R_dps**2))),
        fin_effort=float(effort.mean()) if len(effort) else 0.0,
        episode_return=float(episode_return),
        termination=termination,
    )
