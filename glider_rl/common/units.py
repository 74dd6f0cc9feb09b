"""Unit conversions, Earth constants and the course frame: defined once, used everywhere."""

from __future__ import annotations

import math

import numpy as np

FT_TO_M = 0.3048
M_TO_FT = 1.0 / FT_TO_M
RAD_TO_DEG = 180.0 / math.pi
DEG_TO_RAD = math.pi / 180.0
KT_TO_FPS = 1.687810
G0_FT_S2 = 32.174  # standard gravity, for scaling and energy height
EARTH_RADIUS_FT = 20_925_646.3  # WGS84 semi-major axis (JSBSim's equatorial radius)
EARTH_E2 = 6.69437999014e-3  # WGS84 first eccentricity squared
EARTH_ROTATION_RAD_S = 7.292115e-5  # WGS84 (JSBSim's FGInertial rotates the Earth at this rate)


def wrap_pi(angle_rad: float) -> float:
    """An angle wrapped into [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def to_course_frame(north: float, east: float, course_rad: float) -> tuple[float, float]:
    """North/east components as (along the course, across it, positive right)."""
    cos_c, sin_c = math.cos(course_rad), math.sin(course_rad)
    return north * cos_c + east * sin_c, -north * sin_c + east * cos_c


def from_course_frame(along: float, across: float, course_rad: float) -> tuple[float, float]:
    """:func:`to_course_frame`'s inverse: (along the course, across it) as north/east components."""
    return to_course_frame(along, across, -course_rad)  # the frame's rotation, turned back


def body_to_ned(phi, theta, psi, u, v, w):
    """A body-axis vector (u, v, w) as (north, east, down), rotated by the Euler angles (rad): floats or arrays."""
    cf, sf, ct, st, cp, sp = np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), np.cos(psi), np.sin(psi)
    return (ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w,
            ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w,
            -st * u + sf * ct * v + cf * ct * w)


def ft_per_rad(latitude_rad: float) -> tuple[float, float]:
    """Feet of ground per radian of latitude and of longitude there (WGS84 meridian and prime-vertical radii)."""
    sin2 = math.sin(latitude_rad) ** 2
    n_ft = EARTH_RADIUS_FT / math.sqrt(1.0 - EARTH_E2 * sin2)
    return n_ft * (1.0 - EARTH_E2) / (1.0 - EARTH_E2 * sin2), n_ft * math.cos(latitude_rad)


def energy_height_ft(h_ft: float, speed_fps: float) -> float:
    """Specific energy as a height: h + V^2 / (2 g0)."""
    return h_ft + speed_fps * speed_fps / (2.0 * G0_FT_S2)
