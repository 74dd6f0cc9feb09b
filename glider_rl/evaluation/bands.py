"""Where along a glide the range is won or lost: a flown trajectory cut into altitude bands.

For each band of altitude (``band_ft``, from the top down) of a ``glider-compare`` trajectory
(``trajectories/<controller>_<launch>_<condition>_<run>.csv``): the time spent in it, the
downrange gained, the glide ratio on the energy height ``E = h + V^2 / 2 g``,

    G = dx / (-dE)

(what a foot of energy became; the range limit's slope is 11-12 from LC1), the alpha and Mach
held (mean and standard deviation: a policy that chatters its fins shows a wide alpha), the
fins' mean change per step, and the ``glide`` reward (``envs.reward.GlideReward``) summed
over the band, the range the band wasted against the limit at its energy (about 0 on the
limit's own glide). :func:`ending` gives what the glide ended with: the energy height left at
the ground and the range its potential still credits to it, which the glide forfeited.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from glider_rl.common.units import FT_TO_M, energy_height_ft
from glider_rl.envs.reward import GlideReward

COLUMNS = ("t_s", "U_fps", "V_fps", "W_fps", "h_ft", "downrange_m", "crossrange_m", "alpha_deg", "mach", "rcf_cmd",
           "lcf_cmd")


def check_band_ft(band_ft: float) -> None:
    """ValueError unless ``band_ft`` is a positive number of feet."""
    if not (isinstance(band_ft, int | float) and math.isfinite(band_ft) and band_ft > 0):
        raise ValueError(f"band_ft must be a positive number of feet, got {band_ft!r}")


def by_band(rows: pd.DataFrame, band_ft: float) -> list[tuple[float, float, pd.DataFrame]]:
    """``rows`` grouped by the altitude band of their ``h_ft`` (below the ground: the lowest band), from the top:
    ``(h_low_ft, h_high_ft, group)`` per band that holds a row."""
    band = np.floor(np.maximum(rows["h_ft"].to_numpy(), 0.0) / band_ft).astype(int)
    return [(b * band_ft, (b + 1) * band_ft, group)
            for b, group in sorted(rows.groupby(band), key=lambda item: -item[0])]


def _checked(trajectory: pd.DataFrame) -> pd.DataFrame:
    missing = [c for c in COLUMNS if c not in trajectory.columns]
    if missing or len(trajectory) < 2:
        raise ValueError(f"not a glider-compare trajectory (missing {', '.join(missing) or 'rows: it needs two'})")
    return trajectory


def _energy_ft(trajectory: pd.DataFrame) -> np.ndarray:
    speed = np.sqrt(trajectory.U_fps ** 2 + trajectory.V_fps ** 2 + trajectory.W_fps ** 2).to_numpy()
    return energy_height_ft(trajectory.h_ft.to_numpy(), speed)


def shaped_km(trajectory: pd.DataFrame, reward: GlideReward | None = None) -> np.ndarray:
    """The ``glide`` reward of each step (km; one fewer than the rows), the end's forfeit left out."""
    reward = reward or GlideReward()
    potential = np.array([reward.potential_ft(e) for e in _energy_ft(trajectory)]) * FT_TO_M / 1000.0
    cross = reward.config.crossrange_weight * np.diff(np.abs(trajectory.crossrange_m.to_numpy())) / 1000.0
    return np.diff(trajectory.downrange_m.to_numpy()) / 1000.0 - cross + np.diff(potential)


def bands(trajectory: pd.DataFrame, band_ft: float = 4000.0, reward: GlideReward | None = None) -> pd.DataFrame:
    """One row per altitude band that the glide flew through, from the top; a step counts in the band it ends in.

    Columns: ``h_low_ft``, ``h_high_ft``, ``time_s``, ``downrange_km``, ``glide_ratio`` (dx / -dE over the band),
    ``alpha_deg_mean``, ``alpha_deg_std``, ``mach_mean``, ``fin_change_per_step`` (mean |dRCF| + |dLCF| of the
    normalised commands), ``shaped_km`` (the ``glide`` reward's sum: range wasted against the limit, negative).
    """
    check_band_ft(band_ft)
    traj = _checked(trajectory)
    after = traj.iloc[1:]  # each step's end
    step = pd.DataFrame({
        "h_ft": after.h_ft.to_numpy(), "dt_s": np.diff(traj.t_s.to_numpy()),
        "dx_km": np.diff(traj.downrange_m.to_numpy()) / 1000.0,
        "dE_km": np.diff(_energy_ft(traj)) * FT_TO_M / 1000.0, "alpha_deg": after.alpha_deg.to_numpy(),
        "mach": after.mach.to_numpy(), "shaped_km": shaped_km(traj, reward),
        "fin_change": (traj.rcf_cmd.diff().abs() + traj.lcf_cmd.diff().abs()).iloc[1:].to_numpy(),
    })
    rows = []
    for low_ft, high_ft, group in by_band(step, band_ft):
        spent = -group.dE_km.sum()
        rows.append({
            "h_low_ft": low_ft, "h_high_ft": high_ft, "time_s": group.dt_s.sum(),
            "downrange_km": group.dx_km.sum(), "glide_ratio": group.dx_km.sum() / spent if spent > 0 else math.nan,
            "alpha_deg_mean": group.alpha_deg.mean(), "alpha_deg_std": group.alpha_deg.std(ddof=0),
            "mach_mean": group.mach.mean(), "fin_change_per_step": group.fin_change.mean(),
            "shaped_km": group.shaped_km.sum(),
        })
    return pd.DataFrame(rows)


def ending(trajectory: pd.DataFrame, reward: GlideReward | None = None) -> dict[str, float]:
    """What the glide made of its energy: ``range_km``, the energy height left at its end (``end_energy_ft``), the
    range the potential credits to it (``forfeited_km``, what a float would have flown), and the ``glide`` return
    (``return_km``: the steps' sum less the forfeit; 0 for the limit's own glide)."""
    traj, reward = _checked(trajectory), reward or GlideReward()
    left_ft = float(_energy_ft(traj)[-1])
    forfeited = reward.potential_ft(left_ft) * FT_TO_M / 1000.0
    return {"range_km": float(traj.downrange_m.iloc[-1]) / 1000.0, "end_energy_ft": left_ft,
            "forfeited_km": forfeited, "return_km": float(shaped_km(traj, reward).sum()) - forfeited}
