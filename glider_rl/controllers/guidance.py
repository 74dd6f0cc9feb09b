"""Guidance to a ground point: where to point the glide, flown by the LQR's course hold.

``mpc`` (:class:`PredictiveGuidance`) re-plans the glide to the aim point every 10 s on a model of
the inner loop's own glide (``dynamics.glide_to_point``); ``energy`` (:class:`EnergyGuidance`),
below, is the pilot's law.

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
a constant distance until it has burnt the surplus.

Both laws end on the same last leg (:class:`FinalApproach`), from 1.5 km (``energy``) or 3 km
(``mpc``), or from 250 m of height wherever the aim point is: the heading pointed at the aim
point with a lead on the ground track's error and a crab into the estimated wind, and the
flight path pointed at it through an alpha offset. It is what puts the touchdown on the aim
point: the plans and the spiral bring the glide to the last leg within a few hundred metres
of energy, and the speed the inner loop carries to the ground (about 1,700 m of energy
height) buys that back. Before it, the last leg held the line through the aim point at the
LQR's trim alpha, and every calm miss was the glide's error at the gate (CEP50 62 m, each
miss short or long along the line, under 0.3 m across it).

The inner loop is the LQR (``lqr-glide``: best glide speed, course hold with the cross-range
integral; ``energy-lqg`` flies the same law over ``lqg-glide``, its Kalman-filtered twin, for
flights that read their sensors), steered through :meth:`LQRController.steer` in heading mode (the
course command is rate-limited to ``turn_rate_dps``) and, on the last leg, through
:meth:`LQRController.hold_path`. Everything the law reads is in the target task's observation (``envs.target``):
position, height, body velocities, heading, Mach, course error and the three target channels;
under ``uncertainty`` it reads what the sensors read, and its reach table is the nominal aircraft's
(calibrating the table in flight, the air distance flown on straight legs over what the table says
the energy or the height spent there buys, was tried: in turbulence the median miss on six drawn
aim points was 4.8 km (energy) and 4.5 km (height), against 1.1 km without it).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from glider_rl.common.units import G0_FT_S2, M_TO_FT, body_to_ned, energy_height_ft, to_course_frame, wrap_pi
from glider_rl.controllers.lqg import LQGController
from glider_rl.controllers.lqr import LQRController
from glider_rl.controllers.variants import GUIDANCE
from glider_rl.dynamics.glide_to_point import GlideTables, GlideToPoint, Plan, PlannerConfig, PlanningError
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.observations import INDEX
from glider_rl.sim.assets import AIRCRAFT_NAME
from glider_rl.sim.launch import LaunchCondition
from glider_rl.sim.simulator import GliderSim

_P_N, _P_E, _H, _PSI = (INDEX[k] for k in ("P_N", "P_E", "h", "psi"))
_ALPHA, _BETA, _MACH, _COURSE_ERROR = (INDEX[k] for k in ("alpha", "beta", "mach", "course_error"))
_TABLE_STEP_FT = 250.0


@dataclass(frozen=True)
class FinalApproachConfig:
    """The last leg, flown alike by both laws: the heading and the flight path pointed at the aim point."""

    distance_m: float = 1500.0
    """The last leg starts inside this distance of the aim point."""
    floor_m: float = 250.0
    """Or below this height, wherever the aim point is: the glide is short of it, and the speed above the schedule
    (about 1,700 m of energy height at touchdown) is what can still stretch it."""
    path_gain: float = 2.0
    """The alpha offset per radian of path error (:class:`FinalApproach`)."""
    path_integral_gain: float = 1.0
    """The alpha offset per radian-second of path error."""
    alpha_limits_deg: tuple[float, float] = (-2.0, 12.0)
    """The alpha offsets it may command (trim alpha is about -2 deg, the envelope -10 to 20 deg; a stretched glide
    slows, and its alpha rises as 1 / V^2)."""
    alpha_rate_dps: float = 3.0
    """How fast the alpha offset may move: a step saturated the fins in turbulence."""
    blind_s: float = 1.0
    """Over the last this many seconds of flight the commands are held."""
    lead: float = 2.0
    """The heading command's lead: this times the ground track's error from the line of sight."""
    max_lead_deg: float = 15.0
    """The largest lead: it corrects the heading loop's lag of a few degrees; unbounded, a track 90 deg off the line
    of sight led the command 180 deg further, and it turned away from the aim point."""
    max_heading_error_deg: float = 15.0
    """The largest heading error handed to the LQR."""
    heading_rate_dps: float = 15.0
    """How fast the heading command may move, from the heading flown when the leg starts: a leg started by the floor
    with the aim point well off the nose stepped the command by the whole 15 deg, and the fins saturated into an
    alpha exit. On ten turbulent tuning runs per launch (seed 300, ``mpc``): at 15 deg/s one left the envelope and
    the largest other miss was 932 m; at 5 deg/s one and 2,396 m; unlimited two and 2,336 m (medians 14-15 m)."""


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
    final: FinalApproachConfig = field(default_factory=FinalApproachConfig)
    """The last leg (:class:`FinalApproach`)."""
    wind_filter_s: float = 10.0
    """Time constant of the filter on the wind estimate."""
    max_heading_error_deg: float = 15.0
    """The largest heading error handed to the LQR (its Bryson limit is 5 deg: more saturates the fins)."""


@dataclass(frozen=True)
class PredictiveGuidanceConfig:
    """Model-predictive guidance: how often it re-plans, how the plan is flown, when it stops planning."""

    replan_s: float = 10.0
    """Flight time between plans (each solve warm-starts from the last plan shifted by it)."""
    lead_s: float = 7.0
    """The plan's heading is commanded this far ahead of now: the LQR's course hold follows a ramp about this far
    behind (10.5 deg behind a 1.5 deg/s ramp at LC2), so the aircraft flies the plan's heading of now."""
    final: FinalApproachConfig = field(default_factory=lambda: FinalApproachConfig(distance_m=3000.0))
    """The last leg (:class:`FinalApproach`), from 3 km: on five calm LC2 tuning runs (seed 300) it missed by
    0.3-2.9 m against 0.7-3.4 m from 1.5 km, and by as little or less on ten turbulent runs per launch (measured
    before the lead and the floor were added)."""
    wind_filter_s: float = 10.0
    """Time constant of the filter on the wind estimate."""
    max_heading_error_deg: float = 15.0
    """The largest heading error handed to the LQR."""
    command_rate_dps: float = 3.0
    """The heading command moves toward the plan's at most this fast: a re-plan starts from the sensed heading,
    which turbulence moves by degrees, and a step in the command saturated the fins into a roll oscillation (bank
    +-50 deg in 0.3 s, then a beta exit). Six tuning runs per launch in turbulence (seed 300): 11 of 12 reach the
    ground at 2 or 3 deg/s, 4 of 12 without; calm, the largest LC2 miss is 1458 m at 2 and 608 m at 3."""


def _fly(inner: LQRController | LQGController, launch: LaunchCondition, sim: GliderSim | None,
         turn_rate_dps: float = 0.0, lead_s: float = 0.0, limit_deg: float = 0.0) -> dict[str, np.ndarray]:
    """The inner loop's glide from the nominal launch in calm air (the nominal aircraft), straight or in a steady turn
    (heading mode, the command ``lead_s`` ahead of a ramp at ``turn_rate_dps``, its error held to ``limit_deg``):
    time, altitude, the ground distance
    flown (straight: along the course; turning: along the path) and the energy height, per step."""
    from glider_rl.envs.glider_env import GliderEnv

    env = GliderEnv(launch=launch, observation="extended", root=None if sim is None else str(sim.root),
                    aircraft=AIRCRAFT_NAME if sim is None else sim.aircraft)
    policy = copy.deepcopy(inner)
    policy.reset()
    rate = math.radians(turn_rate_dps)
    obs, info = env.reset(seed=0)
    rows, path = [_record(obs, info, 0.0, info["downrange_m"] * M_TO_FT)], 0.0
    while True:
        x = obs.tolist()
        if rate:
            steer_heading(policy, x, math.radians(launch.heading_deg) + rate * (rows[-1][0] + lead_s), limit_deg)
            north, east, _ = _to_ned(x, x[:3])
            path += math.hypot(north, east) / env.config.control_hz
        obs, _, terminated, truncated, info = env.step(policy(obs))
        rows.append(_record(obs, info, info["time_s"], path if rate else info["downrange_m"] * M_TO_FT))
        if terminated or truncated:
            break
    return dict(zip(("time_s", "h_ft", "distance_ft", "energy_ft"),
                    (np.array(column) for column in zip(*rows, strict=True)), strict=True))


def _record(obs: np.ndarray, info: dict, time_s: float, distance_ft: float) -> tuple[float, ...]:
    x = obs.tolist()
    speed = math.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)  # over the ground, which is the air's in calm air
    return time_s, info["h_ft"], distance_ft, energy_height_ft(x[_H], speed)


def flown_table(inner: LQRController | LQGController, launch: LaunchCondition,
                sim: GliderSim | None = None) -> dict[str, np.ndarray]:
    """The inner loop's own straight glide: flown once in JSBSim (the nominal aircraft, calm air, from the nominal
    launch), as a guidance engineer calibrates a reach table in simulation.

    Tabulated in altitude (ascending, 250 ft apart, up to the highest point flown): the ground distance
    ``distance_ft`` and time ``time_s`` still to fly to touchdown from there; ``sound_fps`` is the atmosphere's
    speed of sound (the guidance's airspeed is Mach times it).
    """
    glide = _fly(inner, launch, sim)
    h, x, t = glide["h_ft"], glide["distance_ft"], glide["time_s"]
    grid = np.append(np.arange(0.0, float(h.max()), _TABLE_STEP_FT), float(h.max()))
    descending = np.maximum.accumulate(h[::-1])  # altitude seen from the ground up (a zoom is flown through)
    left_x, left_t = x[-1] - x[::-1], t[-1] - t[::-1]
    return {"h_ft": grid, "distance_ft": np.interp(grid, descending, left_x),
            "time_s": np.interp(grid, descending, left_t), "sound_fps": _sound_speeds(grid, sim)}


def _sound_speeds(h_ft: np.ndarray, sim: GliderSim | None) -> np.ndarray:
    polar = load_polar(sim)
    return np.array([polar.atmosphere(float(h))[1] for h in h_ft])


def flown_glide_tables(inner: LQRController | LQGController, launch: LaunchCondition, sim: GliderSim | None = None,
                       turn_rate_dps: float = PlannerConfig.max_turn_rate_dps,
                       guidance: PredictiveGuidanceConfig | None = None, step_ft: float = 250.0) -> GlideTables:
    """The model-predictive guidance's glide (``dynamics.glide_to_point``): the inner loop flown twice in JSBSim.

    Straight, for the horizontal speed and the energy rate against the energy height; and in a steady turn at
    ``turn_rate_dps``, flown as ``guidance`` flies a plan (its lead and heading-error limit), for the turn factor
    ``c = (s_turn / s_straight - 1) / tan^2 mu`` with ``tan mu = r v / g``.
    Both are averaged over energy bands ``step_ft`` wide (250 ft against 1,000 ft: CEP50 49 m against 55 m at LC2 on
    10 calm tuning runs). Measured at LC2 in 10,000 ft bands at 0.5, 1.0 and 1.5 deg/s, c changed little with the
    turn rate (0.56-0.63 at 10,000-30,000 ft): the form holds across turn rates.
    """
    cfg = guidance or PredictiveGuidanceConfig()
    straight = _fly(inner, launch, sim)
    turn = _fly(inner, launch, sim, turn_rate_dps, cfg.lead_s, cfg.max_heading_error_deg)
    top = min(straight["energy_ft"].max(), turn["energy_ft"].max())
    edges = np.arange(max(straight["energy_ft"][-1], turn["energy_ft"][-1]), top, step_ft)
    edges = np.append(edges, top) if top - edges[-1] > 0.5 * step_ft else np.append(edges[:-1], top)
    speed, rate = _banded(straight, edges)
    _, turning = _banded(turn, edges)
    tan2 = (math.radians(turn_rate_dps) * speed / G0_FT_S2) ** 2
    factor = np.clip((turning / rate - 1.0) / tan2, 0.0, None)
    middle = 0.5 * (edges[1:] + edges[:-1])
    return GlideTables(middle, speed, rate, factor, float(straight["energy_ft"][-1]))


def _banded(glide: dict[str, np.ndarray], edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mean horizontal speed and energy rate in each energy band (the time spent between its edges)."""
    energy = np.minimum.accumulate(glide["energy_ft"])  # falling: a transient climb is flown through
    t = np.interp(edges, energy[::-1], glide["time_s"][::-1])
    x = np.interp(edges, energy[::-1], glide["distance_ft"][::-1])
    spent = t[:-1] - t[1:]
    return (x[:-1] - x[1:]) / spent, np.diff(edges) / spent


class WindEstimator:
    """The wind as autopilots estimate it: the ground velocity less the air velocity, low-pass filtered.

    Both are rotated from body axes to north-east by the attitude: the ground velocity from the body
    velocities U, V, W (which JSBSim and a GNSS-aided INS give over the ground), the air velocity from
    the airspeed along alpha and beta.
    """

    def __init__(self, filter_s: float, control_dt_s: float) -> None:
        self._gain = control_dt_s / (filter_s + control_dt_s)
        self.reset()

    def reset(self) -> None:
        self.ne_fps = (0.0, 0.0)  # the estimated wind, toward north and east, ft/s

    def update(self, x: list[float], airspeed_fps: float) -> None:
        """Filter in one observation's wind (``x`` the target task's observation as a list)."""
        north, east, _ = _to_ned(x, [g - a for g, a in zip(x[:3], _air_velocity(x, airspeed_fps), strict=True)])
        k = self._gain
        self.ne_fps = (self.ne_fps[0] + k * (north - self.ne_fps[0]), self.ne_fps[1] + k * (east - self.ne_fps[1]))


def _air_velocity(x: list[float], airspeed_fps: float) -> tuple[float, float, float]:
    """The air velocity in body axes, from the airspeed, alpha and beta."""
    alpha, beta = x[_ALPHA], x[_BETA]
    return (airspeed_fps * math.cos(alpha) * math.cos(beta), airspeed_fps * math.sin(beta),
            airspeed_fps * math.sin(alpha) * math.cos(beta))


def _to_ned(x: list[float], body: list[float]) -> tuple[float, float, float]:
    """A body-axis vector in north, east, down, by the observation's Euler angles."""
    return tuple(float(c) for c in body_to_ned(x[3], x[4], x[5], *body))


def sight_rad(x: list[float], launch_course_rad: float) -> float:
    """The aim point's bearing from north: the ground track (the launch course plus the course error) plus the
    target channel's bearing off the track."""
    return launch_course_rad + x[_COURSE_ERROR] + x[-2]


def aim_ne_ft(x: list[float], launch_course_rad: float) -> tuple[float, float]:
    """The aim point (P_N, P_E ft from the launch) from the target channels: its distance and bearing off the track."""
    distance_ft, sight = x[-3], sight_rad(x, launch_course_rad)
    return x[_P_N] + distance_ft * math.cos(sight), x[_P_E] + distance_ft * math.sin(sight)


class FinalApproach:
    """The last leg to the aim point, flown alike by both guidance laws over the LQR.

    Laterally, the heading is pointed at the aim point, ahead of the line of sight by ``lead`` times the ground
    track's error from it, and crabbed into the estimated wind,

        psi_c = sigma + lead (sigma - chi) - asin(w_cross / V),

    ``sigma`` the aim point's bearing, ``chi`` the ground track, ``w_cross`` the estimated wind across the line of
    sight (handed to the LQR in heading mode, its error held to ``max_heading_error_deg``). The lead is there
    because the LQR's heading loop lags a turning command: pointed at the aim point alone (``lead`` 0) the track
    trailed the line of sight by 2-4 deg, and a line held from the gate through the aim point was 30-300 m off it
    at touchdown in turbulence (the cross-range integral is too slow for a leg of 10-20 s). Vertically, the flight
    path is pointed at the aim point (on the ground, 0 ft): the LQR is handed the line of sight's angle ``lambda``
    below the horizon as its path, and an alpha offset from the path's error (a PI law: the path moves with alpha,
    through the lift),

        d_alpha = k_p (lambda - gamma) + k_i * integral of (lambda - gamma) dt,    lambda = -atan(h / d),

    ``d`` the aim point's distance and ``gamma`` the path over the ground (the body velocities rotated to
    north-east-down); the offset is rate-limited and bounded, and its integral stops at a bound. Over the last
    ``blind_s`` of flight the commands are held: the line of sight turns as ``1 / d`` there, faster than the
    airframe follows.

    The settings were chosen on tuning runs (seed 300: six calm and ten ``random-wind+turbulence`` runs per launch,
    ``mpc``): ``lead`` 2 against 1 and 0, a floor of 250 m against 150 and 400 (400 started the last leg while the
    plan still had height to burn: misses of 2-5 km), the lower alpha bound -2 deg against -4 (-4 left the envelope
    once in turbulence).
    """

    def __init__(self, config: FinalApproachConfig, wind: WindEstimator, control_dt_s: float) -> None:
        self.config, self._wind, self._dt = config, wind, control_dt_s
        self.commands = LimitedCommands(config, control_dt_s)
        self.reset()

    def reset(self) -> None:
        self._integral = 0.0
        self.commands.reset()
        self.wanted: tuple[float | None, float] = (None, 0.0)  # the commands before their rate limits

    def starts(self, x: list[float]) -> bool:
        """Whether the last leg starts at this observation: inside ``distance_m`` or below ``floor_m``."""
        return final_leg_starts(self.config, x)

    def __call__(self, inner: LQRController | LQGController, x: list[float], airspeed_fps: float,
                 sight_rad: float) -> None:
        """Steer ``inner`` for this step; ``sight_rad`` is the aim point's bearing from north."""
        north, east, down = _to_ned(x, x[:3])
        ground_speed = math.hypot(north, east)
        if _within_blind(self.config, x, ground_speed):
            return
        self._point_heading(inner, x, airspeed_fps, sight_rad, math.atan2(east, north))
        self._point_path(inner, x, math.atan2(-down, ground_speed))

    def _point_heading(self, inner: LQRController | LQGController, x: list[float], airspeed_fps: float,
                       sight_rad: float, track_rad: float) -> None:
        wind_north, wind_east = self._wind.ne_fps
        across = -wind_north * math.sin(sight_rad) + wind_east * math.cos(sight_rad)
        crab = math.asin(min(max(across / max(airspeed_fps, 1.0), -0.5), 0.5))
        bound = math.radians(self.config.max_lead_deg)
        lead = min(max(self.config.lead * wrap_pi(sight_rad - track_rad), -bound), bound)
        self.wanted = (sight_rad + lead - crab, self.wanted[1])
        heading = self.commands.turn_toward(self.wanted[0], x[_PSI])
        steer_heading(inner, x, heading, self.config.max_heading_error_deg)

    def _point_path(self, inner: LQRController | LQGController, x: list[float], gamma_rad: float) -> None:
        elevation = sight_elevation_rad(x)
        error = elevation - gamma_rad
        step = self.config.path_integral_gain * error * self._dt
        wanted = self.config.path_gain * error + self._integral + step
        self.wanted = (self.wanted[0], wanted)
        if self.commands.offset_toward(wanted) == wanted:  # no wind-up while the offset is at a bound
            self._integral += step
        inner.hold_path(elevation, self.commands.alpha_offset_rad)


class LimitedCommands:
    """What a last leg hands the LQR, each step: a heading command that turns at most ``heading_rate_dps`` (from the
    heading flown when it starts) and an alpha offset that moves at most ``alpha_rate_dps`` inside
    ``alpha_limits_deg`` (:class:`FinalApproachConfig`)."""

    def __init__(self, config: FinalApproachConfig, control_dt_s: float) -> None:
        self._limits = tuple(math.radians(a) for a in config.alpha_limits_deg)
        self._rate = math.radians(config.alpha_rate_dps) * control_dt_s
        self._turn = math.radians(config.heading_rate_dps) * control_dt_s
        self.reset()

    def reset(self) -> None:
        self.heading_rad: float | None = None  # rad from north; None before the first step
        self.alpha_offset_rad = 0.0

    def turn_toward(self, heading_rad: float, psi_rad: float, step_rad: float | None = None) -> float:
        """The heading command moved toward ``heading_rad`` (starting from ``psi_rad``, the heading flown), by at most
        ``step_rad`` (default: ``heading_rate_dps``'s step)."""
        current = psi_rad if self.heading_rad is None else self.heading_rad
        turn = self._turn if step_rad is None else step_rad
        self.heading_rad = current + min(max(wrap_pi(heading_rad - current), -turn), turn)
        return self.heading_rad

    def offset_toward(self, wanted_rad: float) -> float:
        """The alpha offset moved toward ``wanted_rad``, inside its bounds."""
        low, high = self._limits
        offset = self.alpha_offset_rad
        self.alpha_offset_rad = min(max(wanted_rad, low, offset - self._rate), high, offset + self._rate)
        return self.alpha_offset_rad


def final_leg_starts(config: FinalApproachConfig, x: list[float]) -> bool:
    """Whether a last leg of ``config`` starts at the target task's observation ``x``: inside ``distance_m`` of the
    aim point or below ``floor_m``."""
    return x[-3] < config.distance_m * M_TO_FT or x[_H] < config.floor_m * M_TO_FT


def is_blind(config: FinalApproachConfig, x: list[float]) -> bool:
    """Whether the aim point is within the last ``blind_s`` of flight over the ground, where the commands are held."""
    north, east, _ = _to_ned(x, x[:3])
    return _within_blind(config, x, math.hypot(north, east))


def _within_blind(config: FinalApproachConfig, x: list[float], ground_speed_fps: float) -> bool:
    return x[-3] < config.blind_s * ground_speed_fps


def sight_elevation_rad(x: list[float]) -> float:
    """The line of sight's angle to the aim point (on the ground) below the horizon, ``lambda`` (negative, rad)."""
    return -math.atan2(max(x[_H], 0.0), x[-3])


def steer_heading(inner: LQRController | LQGController, x: list[float], heading_rad: float, limit_deg: float) -> None:
    """Hold ``heading_rad``, with the heading error the LQR sees kept inside what it was designed for."""
    error = wrap_pi(heading_rad - x[_PSI])
    limit = math.radians(limit_deg)
    inner.steer(x[_PSI] + min(max(error, -limit), limit))


class _Commanding:
    """What a guidance law last handed its LQR (both laws keep ``final``, ``_final`` and ``_heading``)."""

    final: bool
    _final: FinalApproach
    _heading: float | None
    _wanted: float | None

    @property
    def commands(self) -> tuple[float | None, float]:
        """What it last handed the LQR: the heading (rad from north; None before its first step) and the alpha
        offset (rad; 0 before the last leg): the labels of a policy that commands the LQR
        (``controllers.commanded``)."""
        if self.final:
            return self._final.commands.heading_rad, self._final.commands.alpha_offset_rad
        return self._heading, 0.0

    @property
    def targets(self) -> tuple[float | None, float]:
        """The commands it last moved toward, before their rate limits: the labels of a commanding policy, whose
        inner loop applies the same limits (``controllers.commanded``). A label of the limited command itself is
        nearly the heading flown, and a policy that clones it copies its own heading back (its heading output
        destabilised the lateral loop: stop 38's two seeds)."""
        if self.final:
            return self._final.wanted
        return self._wanted, 0.0


class EnergyGuidance(_Commanding):
    """Energy-management guidance over an LQR: a :class:`~glider_rl.controllers.policy.Policy` of the target task."""

    def __init__(self, inner: LQRController | LQGController, table: dict[str, np.ndarray], course_deg: float,
                 config: EnergyGuidanceConfig | None = None, control_dt_s: float = 0.1) -> None:
        self.config = config or EnergyGuidanceConfig()
        self._inner = copy.deepcopy(inner)  # steered per episode: the memoised design is shared
        self._launch_course = math.radians(course_deg)
        self._dt = control_dt_s
        self._wind = WindEstimator(self.config.wind_filter_s, control_dt_s)
        self._final = FinalApproach(self.config.final, self._wind, control_dt_s)
        self._table = table
        self.reset()

    def reset(self) -> None:
        self._inner.reset()
        self._inner.steer(self._launch_course, (0.0, 0.0))
        self._wind.reset()
        self._final.reset()
        self._command: float | None = None  # the course command (ground track), rad
        self._heading: float | None = None  # the heading that makes it good, rad
        self._side = 0.0  # which way the spiral turns, fixed once it starts
        self.final = False

    @property
    def _wanted(self) -> float | None:
        """The heading it wants is its own command: it turns no faster than a commanding policy's limit
        (``controllers.commanded``), so it passes through that limit unchanged."""
        return self._heading

    @property
    def wind_ne_fps(self) -> tuple[float, float]:
        """The estimated wind, toward north and east, ft/s."""
        return self._wind.ne_fps

    def reach_ft(self, h_ft: float, bearing_rad: float = 0.0) -> float:
        """How far the inner loop's straight glide goes from here toward ``bearing_rad``, in the estimated wind (ft)."""
        t = self._table
        h = min(max(h_ft, 0.0), float(t["h_ft"][-1]))
        distance, time_s = (float(np.interp(h, t["h_ft"], t[k])) for k in ("distance_ft", "time_s"))
        north, east = self._wind.ne_fps
        along = north * math.cos(bearing_rad) + east * math.sin(bearing_rad)
        return max(distance + along * time_s, 0.0)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = obs.tolist()
        airspeed = x[_MACH] * float(np.interp(x[_H], self._table["h_ft"], self._table["sound_fps"]))
        self._wind.update(x, airspeed)
        if not self.final:
            self._guide(x, airspeed)
        if self.final:
            self._final(self._inner, x, airspeed, sight_rad(x, self._launch_course))
        return self._inner(obs)

    # ----------------------------------------------------------------- internals
    def _guide(self, x: list[float], airspeed_fps: float) -> None:
        """Set the LQR's course for this step: off the line of sight while there is height to spare."""
        distance_ft, off_track = x[-3], x[-2]
        track = self._launch_course + x[_COURSE_ERROR]
        sight = track + off_track  # the aim point's bearing, from north
        if self._final.starts(x):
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
        self._heading = self._command - crab
        steer_heading(self._inner, x, self._heading, self.config.max_heading_error_deg)


class PredictiveGuidance(_Commanding):
    """Model-predictive guidance over an LQR: the glide to the aim point re-planned from the sensed state.

    Every ``replan_s`` it solves :class:`~glider_rl.dynamics.glide_to_point.GlideToPoint` (the inner
    loop's own glide, flown once straight and once turning: :func:`flown_glide_tables`) from what the
    observation says (position, the energy height from the height and the airspeed, Mach times the
    speed of sound, and the heading in the air mass from the ground velocity less the estimated wind),
    to the aim point of the target channels, in the estimated wind, warm-started from the previous
    plan. Between plans the LQR holds the plan's heading ``lead_s`` ahead; the last leg is
    :class:`FinalApproach`, as the energy guidance's. A solve that fails keeps the previous plan
    (``failures`` counts them); ``solve_times_s`` keeps every solve's wall time, for the re-plan timing.
    """

    def __init__(self, inner: LQRController | LQGController, planner: GlideToPoint, sound: dict[str, np.ndarray],
                 course_deg: float, config: PredictiveGuidanceConfig | None = None, control_dt_s: float = 0.1) -> None:
        self.config = config or PredictiveGuidanceConfig()
        self._inner = copy.deepcopy(inner)
        self._planner = planner
        self._sound = (sound["h_ft"], sound["sound_fps"])
        self._course = math.radians(course_deg)
        self._dt = control_dt_s
        self._wind = WindEstimator(self.config.wind_filter_s, control_dt_s)
        self._final = FinalApproach(self.config.final, self._wind, control_dt_s)
        self.solve_times_s: list[float] = []
        self.reset()

    def reset(self) -> None:
        self._inner.reset()
        self._inner.steer(self._course, (0.0, 0.0))
        self._wind.reset()
        self._final.reset()
        self.plan: Plan | None = None
        self._t, self._planned_at, self._next_plan_s = 0.0, 0.0, 0.0
        self._heading: float | None = None  # the heading command, rad
        self._wanted: float | None = None  # the plan's heading it turns toward, rad
        self.final, self.failures = False, 0

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = obs.tolist()
        airspeed = x[_MACH] * float(np.interp(x[_H], *self._sound))
        self._wind.update(x, airspeed)
        if not self.final:
            self._guide(x, airspeed)
        if self.final:
            self._final(self._inner, x, airspeed, sight_rad(x, self._course))
        self._t += self._dt
        return self._inner(obs)

    # ----------------------------------------------------------------- internals
    def _guide(self, x: list[float], airspeed_fps: float) -> None:
        sight = sight_rad(x, self._course)
        if self._final.starts(x):
            self.final = True
            return
        if self._t >= self._next_plan_s - 1e-9:
            self._replan(x, airspeed_fps)
        if self.plan is None:  # no plan yet: point at the aim point
            wanted = sight - wrap_pi(self._course + x[_COURSE_ERROR] - x[_PSI])  # less the crab: the heading
        else:
            wanted = self._course + self.plan.heading_at(self._t - self._planned_at + self.config.lead_s)
        self._wanted = wanted
        if self._heading is None:
            self._heading = x[_PSI]
        step = math.radians(self.config.command_rate_dps) * self._dt  # a re-plan's new start does not kick the fins
        self._heading += min(max(wrap_pi(wanted - self._heading), -step), step)
        steer_heading(self._inner, x, self._heading, self.config.max_heading_error_deg)

    def _replan(self, x: list[float], airspeed_fps: float) -> None:
        self._next_plan_s = self._t + self.config.replan_s
        state = self._state(x, airspeed_fps)
        aim = to_course_frame(*aim_ne_ft(x, self._course), self._course)
        wind = to_course_frame(*self._wind.ne_fps, self._course)
        try:
            plan = self._planner.solve(state, aim, wind, self.plan, self._t - self._planned_at)
        except PlanningError:
            self.failures += 1
            return  # the last plan is flown on (with none, the aim point is pointed at)
        self.plan, self._planned_at = plan, self._t
        self.solve_times_s.append(plan.solve_time_s)

    def _state(self, x: list[float], airspeed_fps: float) -> np.ndarray:
        """The plan's state in the course frame: position, the energy height from the airspeed, and the heading in the
        air mass (the ground velocity less the estimated wind), unwrapped onto the last plan's so that the warm start
        is continuous."""
        north, east, _ = _to_ned(x, x[:3])
        heading = math.atan2(east - self._wind.ne_fps[1], north - self._wind.ne_fps[0]) - self._course
        if self.plan is not None:
            planned = self.plan.heading_at(self._t - self._planned_at)
            heading = planned + wrap_pi(heading - planned)
        along, across = to_course_frame(x[_P_N], x[_P_E], self._course)
        return np.array([along, across, energy_height_ft(x[_H], airspeed_fps), heading])


INNER_LOOPS = {"energy": "lqr-glide", "energy-lqg": "lqg-glide", "mpc": "lqr-glide", "mpc-lqg": "lqg-glide"}


def make_guidance(name: str, launch: str, sim=None) -> EnergyGuidance | PredictiveGuidance:
    """A named guidance law for a launch: ``energy`` or ``mpc`` over ``lqr-glide``; ``energy-lqg`` or ``mpc-lqg``
    over ``lqg-glide`` (the same LQR behind a Kalman filter: for flights that read their sensors)."""
    from glider_rl.controllers.lqg import make_controller
    from glider_rl.sim.launch import get_launch

    if name not in GUIDANCE:
        raise ValueError(f"unknown guidance {name!r}; valid: {', '.join(GUIDANCE)}")
    lc = get_launch(launch)
    inner = make_controller(INNER_LOOPS[name], lc, sim=sim)
    if name.startswith("mpc"):
        grid = np.arange(0.0, lc.altitude_ft + 5_000.0, _TABLE_STEP_FT)
        sound = {"h_ft": grid, "sound_fps": _sound_speeds(grid, sim)}
        plan = PlannerConfig()  # its turn factor flown at the plan's largest turn rate
        tables = flown_glide_tables(inner, lc, sim, plan.max_turn_rate_dps)
        return PredictiveGuidance(inner, GlideToPoint(tables, plan), sound, lc.heading_deg)
    return EnergyGuidance(inner, flown_table(inner, lc, sim), lc.heading_deg)
