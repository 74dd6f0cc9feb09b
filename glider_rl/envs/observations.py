"""What a policy sees: the env's observation layouts (modes, named indices, bounds) and the network features.

An observation is the 12-state of eq. (2) (``properties.STATE_NAMES``), to which
``"extended"`` appends ``EXTENDED_NAMES`` and ``"navigation"`` appends ``NAVIGATION_NAMES``'s
last entry too (19 and 20 values); the target task (``envs.target``) appends ``TARGET_CHANNELS``
to ``"extended"`` (22). ``INDEX`` names every position, so a reader writes ``obs[INDEX["h"]]``,
never ``obs[9]``. ``features`` turns a full observation into the network input of
``glider_rl.rl.ddpg`` (``feature_names``): the course-frame quantities a policy needs, none that
depend on where the launch was.
"""

from __future__ import annotations

import math

import numpy as np

from glider_rl.common.units import body_to_ned, energy_height_ft, to_course_frame, wrap_pi
from glider_rl.sim import properties as prop

OBSERVATIONS = ("state", "extended", "navigation")
EXTENDED_NAMES = ("alpha", "beta", "mach", "crossrange", "course_error", "prev_RCF", "prev_LCF")
# "navigation" appends the cross-range integral (ft s) to "extended": the one state lqr-integral's law keeps, so a
# memoryless policy can compute that law (and a demonstrator's labels are a function of what the policy observes)
NAVIGATION_NAMES = (*EXTENDED_NAMES, "crossrange_integral")
_LAYOUTS = {"state": prop.STATE_NAMES, "extended": (*prop.STATE_NAMES, *EXTENDED_NAMES),
            "navigation": (*prop.STATE_NAMES, *NAVIGATION_NAMES)}
INDEX = {name: i for i, name in enumerate(_LAYOUTS["navigation"])}  # a full observation's positions
POSITION = (INDEX["P_N"], INDEX["P_E"])  # what exclude_position drops
_EXTENDED_LOW = np.array([-math.pi / 2, -math.pi / 2, 0.0, -1.0e6, -math.pi, -1.0, -1.0])
_EXTENDED_HIGH = np.array([math.pi / 2, math.pi / 2, 3.0, 1.0e6, math.pi, 1.0, 1.0])
# the target task's channels, appended to "extended": where the aim point is (envs.target documents them)
TARGET_CHANNELS = ("target_distance_ft", "target_bearing_rad", "energy_margin_ft")
_INTEGRAL_BOUND_FT_S = 1.0e10  # 1e6 ft (the cross-range bound) for 10^4 s, beyond any glide


def check_observation(observation: str) -> str:
    """The mode, or ValueError naming the valid ones: the one check of an observation mode."""
    if observation not in OBSERVATIONS:
        raise ValueError(f"unknown observation {observation!r}; valid: {', '.join(OBSERVATIONS)}")
    return observation


def observation_names(observation: str) -> tuple[str, ...]:
    """The full observation's entries in order (before ``exclude_position``)."""
    return _LAYOUTS[check_observation(observation)]


def bounds(observation: str, low_altitude: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The full observation's lower and upper bounds (float64), in ``observation_names`` order; ``low_altitude``:
    the radar altimeter's channel appended, 0 to ``LOW_ALTITUDE_FT``."""
    low = np.array([p.low for p in prop.STATE])
    high = np.array([p.high for p in prop.STATE])
    if check_observation(observation) != "state":
        low, high = np.concatenate([low, _EXTENDED_LOW]), np.concatenate([high, _EXTENDED_HIGH])
    if observation == "navigation":
        low, high = np.append(low, -_INTEGRAL_BOUND_FT_S), np.append(high, _INTEGRAL_BOUND_FT_S)
    if low_altitude:
        low, high = np.append(low, 0.0), np.append(high, LOW_ALTITUDE_FT)
    return low, high


def energy_height_of(obs: np.ndarray) -> np.ndarray:
    """The energy height ``h + (U^2 + V^2 + W^2) / 2 g0`` (ft) of observations (..., n), from their float64 values."""
    full = np.asarray(obs, dtype=np.float64)
    return energy_height_ft(full[..., INDEX["h"]], np.sqrt((full[..., :3] ** 2).sum(axis=-1)))


# ----------------------------------------------------------------------------- network features
FEATURE_NAMES = ("U", "V", "W", "phi", "theta", "psi_error", "P", "Q", "R", "h", "crossrange")
# from the env's "extended" observation: what makes a steady wind observable (sideslip, track against heading),
# and the energy height h + V^2 / 2 g0 (what a total-energy variometer reads; the optimal glide is scheduled on it)
EXTENDED_FEATURE_NAMES = (*FEATURE_NAMES, "alpha", "beta", "mach", "course_error", "energy_height")
# from the env's "navigation" observation: the cross-range integral too (lqr-integral's one state), and the altitude
# clipped at a radar altimeter's range: the float below about 500 ft then spans the input, where in h it is 1-2 %
NAVIGATION_FEATURE_NAMES = (*EXTENDED_FEATURE_NAMES, "crossrange_integral", "low_altitude")
LOW_ALTITUDE_FT = 2_500.0  # a radar altimeter's range (the bundled terrain is at sea level, so h is above ground)
# from the target task's observation: its three channels, the low altitude (the flare over the aim point), and the
# elevation of the aim point below the horizon, atan(h / distance): the flight path that reaches it
TARGET_FEATURE_NAMES = (*EXTENDED_FEATURE_NAMES, "target_distance", "target_bearing", "energy_margin", "low_altitude",
                        "aim_elevation")
# a policy that commands the LQR (controllers.commanded) sees the guidance state only: where the aim point is, the
# energy, and the velocity over the ground (its path angle, and its drift off the heading, which is the crab a wind
# asks for). No attitude, rate or heading: a commanded heading that reads them closes a second loop around the
# LQR's own (stop 38's heading output left the envelope in every evaluation of two seeds)
GUIDANCE_FEATURE_NAMES = ("target_distance", "target_bearing", "energy_margin", "low_altitude", "aim_elevation", "h",
                          "energy_height", "mach", "speed", "path_angle", "path_error", "drift")
_FEATURES = {"state": FEATURE_NAMES, "extended": EXTENDED_FEATURE_NAMES, "navigation": NAVIGATION_FEATURE_NAMES,
             "target": TARGET_FEATURE_NAMES}
_MODE_OF_LENGTH = {**{len(names): mode for mode, names in _LAYOUTS.items()},
                   len(_LAYOUTS["extended"]) + len(TARGET_CHANNELS): "target"}


def feature_names(observation: str, task: str = "glide", guidance: bool = False) -> tuple[str, ...]:
    """The network inputs for an env observation mode ("state", "extended" or "navigation"); ``task="target"``:
    the target task's, over "extended"; ``guidance``: a commanding policy's (``GUIDANCE_FEATURE_NAMES``)."""
    if guidance:
        return GUIDANCE_FEATURE_NAMES
    if task == "target":
        return _FEATURES["target"]
    return _FEATURES[check_observation(observation)]


def features(obs: np.ndarray, course_rad: float, guidance: bool = False) -> np.ndarray:
    """The network input from the env's observation, float32: shape (..., 11) from the 12-state of eq. (2),
    (..., 16) from the 19 of ``observation="extended"`` (alpha, beta, Mach, the course error and the energy
    height appended), (..., 18) from the 20 of ``observation="navigation"`` (the cross-range integral, and
    ``min(h, LOW_ALTITUDE_FT)``), (..., 21) from the target task's 22 (``TARGET_FEATURE_NAMES``), or with
    ``guidance`` its (..., 12) ``GUIDANCE_FEATURE_NAMES`` (:func:`guidance_features`). The mode is the vector's
    length; an ``exclude_position`` observation has no cross-range to compute and is refused.

    psi becomes the heading error to the course (wrapped, so north is not split between 0
    and 2 pi), and P_N, P_E become the cross-range; the downrange is left out so the policy
    cannot depend on how far it has come (it would extrapolate past its longest glide).
    """
    x = np.asarray(obs, dtype=np.float32)
    mode = _MODE_OF_LENGTH.get(x.shape[-1])
    if mode is None:
        raise ValueError(f"features need a full observation of {', '.join(map(str, sorted(_MODE_OF_LENGTH)))} "
                         f"values (P_N, P_E included: no exclude_position), got {x.shape[-1]}")
    if guidance:
        if mode != "target":
            raise ValueError(f"guidance features need the target task's observation, got {x.shape[-1]} values")
        return guidance_features(obs, course_rad)
    psi_error = wrap_pi(x[..., INDEX["psi"]] - course_rad)
    _, crossrange = to_course_frame(x[..., INDEX["P_N"]], x[..., INDEX["P_E"]], course_rad)
    parts = [x[..., :5], psi_error[..., None], x[..., 6:10], crossrange[..., None]]
    if mode != "state":  # alpha, beta, Mach, the course error, the energy height from the unrounded state
        parts += [x[..., INDEX["alpha"]:INDEX["mach"] + 1], x[..., INDEX["course_error"]:INDEX["course_error"] + 1],
                  np.asarray(energy_height_of(obs), dtype=np.float32)[..., None]]
    if mode == "navigation":
        i = INDEX["crossrange_integral"]
        parts += [x[..., i:i + 1], np.minimum(x[..., INDEX["h"]:INDEX["h"] + 1], LOW_ALTITUDE_FT)]
    if mode == "target":
        h, distance = x[..., INDEX["h"]:INDEX["h"] + 1], x[..., -3:-2]
        parts += [x[..., -3:], np.minimum(h, LOW_ALTITUDE_FT), np.arctan2(h, np.maximum(distance, 1.0))]
    return np.concatenate(parts, axis=-1).astype(np.float32)


def guidance_features(obs: np.ndarray, course_rad: float) -> np.ndarray:
    """``GUIDANCE_FEATURE_NAMES`` from the target task's observations (..., 22), float32: the three target channels,
    ``min(h, LOW_ALTITUDE_FT)``, the aim point's elevation ``atan(h / d)`` below the horizon, h, the energy height,
    Mach, the speed over the ground, its path angle ``gamma`` (rad, negative descending), the path's error from the
    line of sight ``-atan(h / d) - gamma`` (what the last leg's path law closes) and the drift: the ground track
    less the heading (rad)."""
    full = np.asarray(obs, dtype=np.float64)
    h, distance = full[..., INDEX["h"]], full[..., -3]
    north, east, down = body_to_ned(*(full[..., INDEX[k]] for k in ("phi", "theta", "psi", "U", "V", "W")))
    path = np.arctan2(-down, np.hypot(north, east))
    elevation = np.arctan2(h, np.maximum(distance, 1.0))
    drift = wrap_pi(full[..., INDEX["course_error"]] - wrap_pi(full[..., INDEX["psi"]] - course_rad))
    columns = (distance, full[..., -2], full[..., -1], np.minimum(h, LOW_ALTITUDE_FT), elevation, h,
               energy_height_of(full), full[..., INDEX["mach"]], np.sqrt((full[..., :3] ** 2).sum(axis=-1)), path,
               -elevation - path, drift)
    return np.stack(columns, axis=-1).astype(np.float32)
