"""An independent answer for a glide's range: the energy method on the trimmed polar.

A glider that flies near steady glides covers ``dx = (L/D) dh_e`` per energy height lost,
``h_e = h + V^2 / 2 g0``; summed over a flown history of altitude and Mach, the polar's L/D
predicts the range without the 6-DoF integration (within about 1 % for these glides).
"""

from __future__ import annotations

import numpy as np

from glider_rl.common.units import FT_TO_M, G0_FT_S2
from glider_rl.dynamics.polar import Polar


def energy_range_km(polar: Polar, h_ft: np.ndarray, mach: np.ndarray, speed_fps: np.ndarray | None = None) -> float:
    h_ft, mach = np.asarray(h_ft, dtype=float), np.asarray(mach, dtype=float)
    if speed_fps is None:
        speed_fps = mach * np.array([polar.atmosphere(h)[1] for h in h_ft])
    energy_ft = h_ft + np.asarray(speed_fps) ** 2 / (2.0 * G0_FT_S2)
    l_over_d = np.array([polar.steady_glide(max(h, 0.0), m).l_over_d for h, m in zip(h_ft, mach, strict=True)])
    return float(np.sum(0.5 * (l_over_d[1:] + l_over_d[:-1]) * -np.diff(energy_ft)) * FT_TO_M / 1000.0)
