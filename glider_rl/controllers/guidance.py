"""Guidance to a ground point: where to point the glide, flown by the LQR's course hold.

``energy``: the pilot's energy management. Point at the aim point; while the glide could
reach further than the aim point, fly off the line of sight by the angle ``delta`` with

    cos(delta) = clip((1 + kappa) d / R - kappa, 0, 1),

``d`` the distance to the aim point and ``R`` the reach: how far the inner loop's straight
glide goes from this height (:func:`flown_table`: that glide flown once in JSBSim, its
distance ``D(h)`` and time ``T(h)`` still to go), plus the wind along the line of sight times
the time aloft:

    R = D(h) + w . los T(h).

The table's glide holds the inner loop's speed schedule, so the speed it sheds on the way
down is in ``D(h)``. Counting the airspeed above the schedule as more distance (at the
glide's L/D) made it worse: median miss 91 m against 23 m on six calm drawn aim points, and
no better in turbulence, where a turn's dive leaves speed that the drag takes.

``w . los`` the wind along the line of sight to the aim point (the final approach's), the
wind estimated as autopilots estimate it: the ground velocity (the body velocities U, V, W,
which JSBSim and a GNSS-aided INS give over the ground, rotated to north-east by the
attitude) less the air velocity (the airspeed along alpha and beta, rotated the same way),
low-pass filtered. ``d`` and ``R`` shrink at the rates ``V cos(delta)`` and ``V``, so the
ratio ``rho = d / R`` moves as

    d rho / dt = V (rho - cos(delta)) / R = kappa V (1 - rho) / R:

at ``kappa = 0`` it stays constant (a spiral that runs out of height over the aim point);
with ``kappa > 0`` it rises to 1, where ``delta`` is 0: the spiral opens into a straight final
approach with the height it needs. Below ``rho = kappa / (1 + kappa)`` the glide circles at
a constant distance until it has burnt the surplus. Inside ``final_m`` the course is frozen
onto the line through the aim point and the LQR holds that line (cross-range and its
integral), so a crosswind cannot drift the touchdown.

The inner loop is the LQR (``lqr-glide``: best glide speed, course hold with the cross-range
integral; ``energy-lqg`` flies the same law over ``lqg-glide``, its Kalman-filtered twin, for
flights that read their sensors), steered through :meth:`LQRController.steer`: in heading mode while the
guidance turns (the course command is rate-limited to ``turn_rate_dps``), on the line inside
``final_m``. Everything the law reads is in the target task's observation (``envs.target``):
position, height, body velocities, heading, Mach, course error and the three target channels;
under ``uncertainty`` it reads what the sensors read, and its reach table is the nominal aircraft's
(calibrating the table in flight, the air distance flown on straight legs over what the table says
the energy or the height spent there buys, was tried: in turbulence the median miss on six drawn
aim points was 4.8 km (energy) and 4.5 km (height), against 1.1 km without it).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from glider_rl.common.units import M_TO_FT, wrap_pi
from glider_rl.controllers.lqg import LQGController
from glider_rl.controllers.lqr import LQRController
from glider_rl.controllers.variants import GUIDANCE
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.observations import INDEX
from glider_rl.sim.assets import AIRCRAFT_NAME
from glider_rl.sim.launch import LaunchCondition
from glider_rl.sim.simulator import GliderSim

_P_N, _P_E, _H, _PSI = (INDEX[k] for k in ("P_N", "P_E", "h", "psi"))
_ALPHA, _BETA, _MACH, _COURSE_ERROR = (INDEX[k] for k in ("alpha", "beta", "mach", "course_error"))
_TABLE_STEP_FT = 250.0


@dataclass(frozen=True)
class EnergyGuidanceConfig:
    """The pilot's energy management: how hard it turns, when it stops turning, how it estimates its glide."""

    turn_rate_dps: float = 1.5
    """Largest rate of the course command (about 25 deg of bank at 600 ft/s); the LQR was designed straight."""
    ratio_bias: float = 3.0
    """``kappa``: how fast the spiral opens into a straight final approach (3: circle below 3/4 of the reach).

    Chosen on seven fixed calm LC2 aim points (shares 0.15-0.85 of the footprint, bearings all round), median
    miss: 690 m at 1 (the glide is still turning at the gate), 140 m at 3, 260 m at 6 (it turns hard early,
    where the straight glide's table does not hold)."""
    final_m: float = 1500.0
    """Inside this distance the course is frozen onto the line through the aim point."""
    wind_filter_s: float = 10.0
    """Time constant of the filter on the wind estimate."""
    max_heading_error_deg: float = 15.0
    """The largest heading error handed to the LQR (its Bryson limit is 5 deg: more saturates the fins)."""


def flown_table(inner: LQRController | LQGController, launch: LaunchCondition,
                sim: GliderSim | None = None) -> dict[str, np.ndarray]:
    """The inner loop's own straight glide: flown once in JSBSim (the nominal aircraft, calm air, from the nominal
    launch), as a guidance engineer calibrates a reach table in simulation.

    Tabulated in altitude (ascending, 250 ft apart, up to the highest point flown): the ground distance
    ``distance_ft`` and time ``time_s`` still to fly to touchdown from there; ``sound_fps`` is the atmosphere's
    speed of sound (the guidance's airspeed is Mach times it).
    """
    from glider_rl.envs.glider_env import GliderEnv

    env = GliderEnv(launch=launch, observation="extended", root=None if sim is None else str(sim.root),
                    aircraft=AIRCRAFT_NAME if sim is None else sim.aircraft)
    policy = copy.deepcopy(inner)
    policy.reset()
    obs, info = env.reset(seed=0)
    rows = [(info["h_ft"], info["downrange_m"] * M_TO_FT, 0.0)]
    while True:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        rows.append((info["h_ft"], info["downrange_m"] * M_TO_FT, info["time_s"]))
        if terminated or truncated:
            break
    h, x, t = (np.array(column) for column in zip(*rows, strict=True))
    grid = np.append(np.arange(0.0, float(h.max()), _TABLE_STEP_FT), float(h.max()))
    descending = np.maximum.accumulate(h[::-1])  # altitude seen from the ground up (a zoom is flown through)
    polar = load_polar(sim)
    sound = np.array([polar.atmosphere(float(hi))[1] for hi in grid])
    left_x, left_t = x[-1] - x[::-1], t[-1] - t[::-1]
    return {"h_ft": grid, "distance_ft": np.interp(grid, descending, left_x),
            "time_s": np.interp(grid, descending, left_t), "sound_fps": sound}


class EnergyGuidance:
    """Energy-management guidance over an LQR: a :class:`~glider_rl.controllers.policy.Policy` of the target task."""

    def __init__(self, inner: LQRController | LQGController, table: dict[str, np.ndarray], course_deg: float,
                 config: EnergyGuidanceConfig | None = None, control_dt_s: float = 0.1) -> None:
        self.config = config or EnergyGuidanceConfig()
        self._inner = copy.deepcopy(inner)  # steered per episode: the memoised design is shared
        self._launch_course = math.radians(course_deg)
        self._dt = control_dt_s
        self._gain = control_dt_s / (self.config.wind_filter_s + control_dt_s)
        self._table = table
        self.reset()

    def reset(self) -> None:
        self._inner.reset()
        self._inner.steer(self._launch_course, (0.0, 0.0))
        self.wind_ne_fps = (0.0, 0.0)  # the estimated wind, toward north and east, ft/s
        self._command: float | None = None  # the course command (ground track), rad
        self._side = 0.0  # which way the spiral turns, fixed once it starts
        self.final = False

    def reach_ft(self, h_ft: float, bearing_rad: float = 0.0) -> float:
        """How far the inner loop's straight glide goes from here toward ``bearing_rad``, in the estimated wind (ft)."""
        t = self._table
        h = min(max(h_ft, 0.0), float(t["h_ft"][-1]))
        distance, time_s = (float(np.interp(h, t["h_ft"], t[k])) for k in ("distance_ft", "time_s"))
        along = self.wind_ne_fps[0] * math.cos(bearing_rad) + self.wind_ne_fps[1] * math.sin(bearing_rad)
        return max(distance + along * time_s, 0.0)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = obs.tolist()
        airspeed = x[_MACH] * float(np.interp(x[_H], self._table["h_ft"], self._table["sound_fps"]))
        self._estimate(x, airspeed)
        if not self.final:
            self._guide(x, airspeed)
        return self._inner(obs)

    # ----------------------------------------------------------------- internals
    def _estimate(self, x: list[float], airspeed_fps: float) -> None:
        """The wind (north, east): the ground velocity less the air velocity, both rotated from body axes."""
        phi, theta, psi = x[3], x[4], x[5]
        alpha, beta = x[_ALPHA], x[_BETA]
        air = (airspeed_fps * math.cos(alpha) * math.cos(beta), airspeed_fps * math.sin(beta),
               airspeed_fps * math.sin(alpha) * math.cos(beta))
        relative = [g - a for g, a in zip(x[:3], air, strict=True)]  # body axes: the wind, negated
        cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta), math.cos(psi),
                                  math.sin(psi))
        north = ct * cp * relative[0] + (sf * st * cp - cf * sp) * relative[1] + (cf * st * cp + sf * sp) * relative[2]
        east = ct * sp * relative[0] + (sf * st * sp + cf * cp) * relative[1] + (cf * st * sp - sf * cp) * relative[2]
        k = self._gain
        self.wind_ne_fps = (self.wind_ne_fps[0] + k * (north - self.wind_ne_fps[0]),
                            self.wind_ne_fps[1] + k * (east - self.wind_ne_fps[1]))

    def _guide(self, x: list[float], airspeed_fps: float) -> None:
        """Set the LQR's course for this step: off the line of sight while there is height to spare."""
        distance_ft, off_track = x[-3], x[-2]
        track = self._launch_course + x[_COURSE_ERROR]
        sight = track + off_track  # the aim point's bearing, from north
        if distance_ft < self.config.final_m * M_TO_FT:
            north = x[_P_N] + distance_ft * math.cos(sight)
            east = x[_P_E] + distance_ft * math.sin(sight)
            self._inner.steer(sight, (north, east))  # the line through the aim point, held to the ground
            self.final = True
            return
        reach_ft = self.reach_ft(x[_H], sight)
        ratio = distance_ft / reach_ft if reach_ft > 0.0 else math.inf
        kappa = self.config.ratio_bias
        delta = math.acos(min(max((1.0 + kappa) * ratio - kappa, 0.0), 1.0))
        if delta > 0.0 and self._side == 0.0:
            self._side = 1.0 if off_track >= 0.0 else -1.0  # spiral the way the aim point already lies
        wanted = sight - self._side * delta
        if self._command is None:
            self._command = track
        step = math.radians(self.config.turn_rate_dps) * self._dt
        self._command += min(max(wrap_pi(wanted - self._command), -step), step)
        crab = wrap_pi(track - x[_PSI])  # the heading that makes good the commanded track
        error = wrap_pi(self._command - crab - x[_PSI])  # what the LQR sees: kept inside what it was designed for
        limit = math.radians(self.config.max_heading_error_deg)
        self._inner.steer(x[_PSI] + min(max(error, -limit), limit))


INNER_LOOPS = {"energy": "lqr-glide", "energy-lqg": "lqg-glide"}  # each guidance law's inner loop


def make_guidance(name: str, launch: str, sim=None) -> EnergyGuidance:
    """A named guidance law for a launch: ``energy`` (over ``lqr-glide``) or ``energy-lqg`` (over ``lqg-glide``,
    the same LQR behind a Kalman filter: for flights that read their sensors)."""
    from glider_rl.controllers.lqg import make_controller
    from glider_rl.sim.launch import get_launch

    if name not in GUIDANCE:
        raise ValueError(f"unknown guidance {name!r}; valid: {', '.join(GUIDANCE)}")
    lc = get_launch(launch)
    inner = make_controller(INNER_LOOPS[name], lc, sim=sim)
    return EnergyGuidance(inner, flown_table(inner, lc, sim), lc.heading_deg)
