"""Launch conditions: the paper's LC1 and LC2 (Sec. 3) and user-defined ones."""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass, fields

from glider_rl.sim.envelope import Envelope


class UnknownLaunchConditionError(ValueError):
    """A launch condition name that is not one of the presets."""


class LaunchOutsideEnvelopeError(ValueError):
    """A launch state the model cannot start from: below the ground, outside the aero tables, not finite."""


MAX_LAUNCH_ALTITUDE_FT = 60_000.0  # the top of the observation space (properties.STATE)


@dataclass(frozen=True)
class LaunchCondition:
    """Where and how the glide starts. Angles in degrees, altitude in ft above sea level."""

    name: str
    altitude_ft: float
    mach: float
    alpha_deg: float
    heading_deg: float = 0.0  # course north: the paper penalises east distance (eq. 7, ydis)
    gamma_deg: float = 0.0  # launched in level flight
    latitude_deg: float = 0.0
    longitude_deg: float = 0.0
    # An upset (the Stabilise task's start, glider_rl.envs.stabilise): zero is the paper's wings-level start
    roll_deg: float = 0.0
    beta_deg: float = 0.0
    p_dps: float = 0.0  # body rates, deg/s
    q_dps: float = 0.0
    r_dps: float = 0.0


LAUNCH_CONDITIONS: dict[str, LaunchCondition] = {
    "LC1": LaunchCondition("LC1", altitude_ft=35_500.0, mach=0.85, alpha_deg=0.0),  # Sec. 3
    "LC2": LaunchCondition("LC2", altitude_ft=35_000.0, mach=0.70, alpha_deg=2.0),  # Sec. 3
}


def get_launch(name: str | LaunchCondition) -> LaunchCondition:
    """A preset by name (case-insensitive), or the condition itself if one is given."""
    if isinstance(name, LaunchCondition):
        return name
    key = str(name).upper()
    if key not in LAUNCH_CONDITIONS:
        valid = ", ".join(LAUNCH_CONDITIONS)
        raise UnknownLaunchConditionError(f"unknown launch condition {name!r}; valid: {valid}")
    return LAUNCH_CONDITIONS[key]


def check_launch(lc: LaunchCondition, envelope: Envelope | None = None) -> LaunchCondition:
    """The launch itself if the model can start from it, else :class:`LaunchOutsideEnvelopeError` naming the value."""
    env = envelope or Envelope()
    for name, value in zip((f.name for f in fields(lc)[1:]), astuple(lc)[1:], strict=True):
        if not math.isfinite(value):
            raise LaunchOutsideEnvelopeError(f"launch {lc.name}: {name} must be finite, got {value}")
    if not 0.0 <= lc.altitude_ft <= MAX_LAUNCH_ALTITUDE_FT:
        raise LaunchOutsideEnvelopeError(
            f"launch {lc.name}: altitude_ft {lc.altitude_ft:g} is outside 0..{MAX_LAUNCH_ALTITUDE_FT:g} ft")
    if not env.mach[0] <= lc.mach <= env.mach[1]:
        raise LaunchOutsideEnvelopeError(
            f"launch {lc.name}: mach {lc.mach:g} is outside the aero tables' {env.mach[0]:g}..{env.mach[1]:g}")
    if not env.alpha_deg[0] <= lc.alpha_deg <= env.alpha_deg[1]:
        raise LaunchOutsideEnvelopeError(f"launch {lc.name}: alpha_deg {lc.alpha_deg:g} is outside the aero tables' "
                                         f"{env.alpha_deg[0]:g}..{env.alpha_deg[1]:g} deg")
    return lc
