"""The flight envelope where the aero model holds: every limit that ends an episode or bounds a solver."""

from __future__ import annotations

from dataclasses import dataclass

COURSE_TOLERANCE_KM = 1.0  # "on course": abs(cross-track) at the end under this (a glide's success: rollout.succeeded)


@dataclass(frozen=True)
class Envelope:
    """Where the aero model holds: the alpha and Mach span of its tables (aero.py)."""

    alpha_deg: tuple[float, float] = (-10.0, 20.0)
    beta_deg: float = 20.0  # |beta| limit; the tables are linear in beta
    mach: tuple[float, float] = (0.2, 0.95)
