"""Launch conditions: the paper's LC1 and LC2 (Sec. 3) and user-defined ones."""

from __future__ import annotations

from dataclasses import dataclass


class UnknownLaunchConditionError(ValueError):
    """A launch condition name that is not one of the presets."""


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
