"""The LQR baseline: designed with python-control on JSBSim's trim and linearisation, gain-scheduled.

At design points along the glide (altitudes from the launch down to near the ground, each
trimmed at the launch's dynamic pressure, so the schedule keeps the launch's lift
coefficient and alpha), the 12-state model of eq. (2) is reduced to the regulated states

    z = [U, V, W, phi, theta, psi - course, P, Q, R, y]     (ft/s, rad, rad/s, ft)

with ``y`` the cross-range from the course, and ``control.lqr`` gives the gain ``K`` that
minimises

    J = integral of (dz' Q dz + du' R du) dt,    u = u0(h) - K(h) (z - z0(h)),

with Q and R from Bryson's rule (``Q_ii = 1 / dz_max_i^2``, ``R_jj = 1 / du_max_j^2``). K, the
trim state z0 and the trim fins u0 are interpolated linearly in altitude between design
points. ``lqr-decoupled`` is the paper's architecture (Sec. 4): the same design without the
psi and y states, so nothing steers the glide back to the course. ``lqr-integral`` adds the
integral of y, which cancels the cross-range offset that a steady crosswind leaves
(1.1-1.2 km at impact for ``lqr`` in the 20 kt ``wind`` condition, 5 m with the integral).

Two variants hold better set-points, both with the cross-range integral:

* ``lqr-glide`` is scheduled on the speed for best glide: at each design altitude the steady
  glide of largest L/D, read from the trimmed polar (``glider_rl.dynamics.polar``).
* ``lqr-optimal`` tracks the maximum-range glide of ``glider_rl.dynamics.optimal``, flare included. Its
  design points are the optimal trajectory's nodes, linearised at the reference state
  (airspeed, alpha, flight-path angle and its rate, fin from the polar), and it is scheduled on
  the energy height ``E = h + V^2 / 2 g0`` (it falls monotonically, unlike the altitude in a
  zoom); it regulates the altitude error from the reference at the current energy as well,
  which pins the split between height and speed that the optimum chose.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import control
import numpy as np

from glider_rl.common.units import DEG_TO_RAD, energy_height_ft, to_course_frame, wrap_pi
from glider_rl.controllers.variants import LQR_VARIANTS, ORACLE, ORACLES, SET_POINTS
from glider_rl.dynamics.linearise import LinearModel, linearise, linearise_at
from glider_rl.dynamics.optimal import OptimalControlError, OptimalGlide, SteadyWind, limit, reference_body_states
from glider_rl.dynamics.polar import load_polar
from glider_rl.dynamics.trim import TrimResult, trim_glide
from glider_rl.envs.observations import INDEX
from glider_rl.sim import properties as prop
from glider_rl.sim.launch import LaunchCondition, get_launch
from glider_rl.sim.simulator import GliderSim, launch_ic
from glider_rl.sim.uncertainty import ModelError

if TYPE_CHECKING:
    from glider_rl.envs.glider_env import GliderEnv

FULL_STATES = ("U", "V", "W", "phi", "theta", "psi", "P", "Q", "R", "y")
DECOUPLED_STATES = ("U", "V", "W", "phi", "theta", "P", "Q", "R")
INPUTS = ("RCF", "LCF")
_STATE_INDEX = {name: INDEX[name] for name in (*FULL_STATES[:-1], "h")}  # eq. (2)'s positions, the observation's
_P_N, _P_E, _PSI, _H = INDEX["P_N"], INDEX["P_E"], INDEX["psi"], INDEX["h"]
# Where each regulated state sits in the controller's per-step vector (the 12-state with psi as the course
# error, then y and its integral)
_Z_INDEX = {**_STATE_INDEX, "y": 10, "y_int": 11}


class UnknownControllerError(ValueError):
    """A controller name that is not one of the LQR variants."""


@dataclass(frozen=True)
class BrysonLimits:
    """Largest acceptable deviations from trim (Bryson's rule); angles in degrees."""

    U_fps: float = 50.0
    V_fps: float = 10.0  # about 1 deg of sideslip at 600 ft/s
    W_fps: float = 10.0  # about 1 deg of alpha
    phi_deg: float = 10.0
    theta_deg: float = 5.0
    psi_deg: float = 5.0
    P_dps: float = 20.0
    Q_dps: float = 5.0
    R_dps: float = 5.0
    y_ft: float = 1000.0
    h_ft: float = 500.0  # lqr-optimal: altitude off the reference at the current energy
    y_int_ft_s: float = 20_000.0  # the cross-range integral: 1000 ft held for 20 s
    fin_norm: float = 0.25  # 5 deg of fin

    def state_limits(self, states: Sequence[str]) -> np.ndarray:
        """The limits of ``states`` in the model's units (ft, ft/s, rad, rad/s)."""
        values = {"U": self.U_fps, "V": self.V_fps, "W": self.W_fps, "phi": math.radians(self.phi_deg),
                  "theta": math.radians(self.theta_deg), "psi": math.radians(self.psi_deg),
                  "P": math.radians(self.P_dps), "Q": math.radians(self.Q_dps), "R": math.radians(self.R_dps),
                  "y": self.y_ft, "y_int": self.y_int_ft_s, "h": self.h_ft}
        return np.array([values[s] for s in states])


@dataclass(frozen=True)
class LQRConfig:
    """The design: which states are regulated, Bryson limits, and the schedule."""

    course_hold: bool = True  # False: the paper's decoupled architecture (Sec. 4)
    limits: BrysonLimits = field(default_factory=BrysonLimits)
    scheduled: bool = True  # False: one design at the launch, held to the ground
    schedule_points: int = 6
    lowest_design_altitude_ft: float = 2000.0  # JSBSim cannot trim on the ground; held below
    alpha_deg: float | None = None  # None: the launch's trim; else the launch Mach is moved to trim at it
    crossrange_integral: bool = False  # course hold only: integral action on y, to cancel a steady crosswind
    set_point: str = "launch"  # "launch": its dynamic pressure; "best-glide": best L/D; "optimal": the max-range glide
    glide_schedule_points: int = 10  # best-glide: design altitudes (its Mach changes more along the glide)
    flare_clearance_ft: float = 5.0  # optimal: the reference altitude's floor, so the float is flown above the ground
    reference_mach_floor: float = 0.3  # optimal: the float is tracked down to this Mach, then held to touchdown
    reference_alpha_margin_deg: float = 5.0  # optimal: the reference alpha stays this far inside the envelope
    # an alpha limiter (stall protection): above alpha_limit_deg both fins get alpha_limit_gain per degree of the
    # excess, nose down (positive). Past the reference's Mach floor the held reference asks for height the glider no
    # longer has, and the law pulls toward the stall; None: off (every baseline)
    alpha_limit_deg: float | None = None
    alpha_limit_gain: float = 0.06  # fin_norm per degree: 0.1 of the robust student's actor range (action_scale 0.6)

    @property
    def states(self) -> tuple[str, ...]:
        if not self.course_hold:
            return DECOUPLED_STATES
        states = (*FULL_STATES, "h") if self.set_point == "optimal" else FULL_STATES
        return (*states, "y_int") if self.crossrange_integral else states


@dataclass(frozen=True)
class DesignPoint:
    """One LQR design: the trim, the reduced model (A, B), the weights and the gain."""

    trim: TrimResult
    A: np.ndarray
    B: np.ndarray
    Q: np.ndarray
    R: np.ndarray
    K: np.ndarray
    z0: np.ndarray
    u0: np.ndarray

    @property
    def closed_loop_eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A - self.B @ self.K)

    @property
    def open_loop_eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)


def reduce_model(model: LinearModel, states: Sequence[str], course_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """A, B of the regulated states: rows of eq. (2) and the cross-range ``y`` from P_N, P_E.

    ``T`` has orthonormal rows, so ``A_z = T A T'`` (the dynamics do not depend on the
    position, and the weak altitude dependence is left out).
    """
    T = np.zeros((len(states), 12))
    for i, name in enumerate(states):
        if name == "y":
            T[i, _P_N], T[i, _P_E] = -math.sin(course_rad), math.cos(course_rad)  # y of units.to_course_frame
        else:
            T[i, _STATE_INDEX[name]] = 1.0
    return T @ model.A @ T.T, T @ model.B


def design_point(sim: GliderSim, launch: LaunchCondition, config: LQRConfig) -> DesignPoint:
    """Trim and linearise at ``launch``, then ``control.lqr`` with Bryson weights."""
    trim, model = linearise(sim, launch)
    return _lqr(trim, model, math.radians(launch.heading_deg), config)


def _lqr(trim: TrimResult, model: LinearModel, course_rad: float, config: LQRConfig) -> DesignPoint:
    states = config.states
    A, B = reduce_model(model, [s for s in states if s != "y_int"], course_rad)
    if "y_int" in states:  # d(y_int)/dt = y
        A = np.block([[A, np.zeros((len(A), 1))], [np.eye(1, len(A), states.index("y")), np.zeros((1, 1))]])
        B = np.vstack([B, np.zeros((1, B.shape[1]))])
    Q = np.diag(1.0 / config.limits.state_limits(states) ** 2)
    R = np.diag(np.full(len(INPUTS), 1.0 / config.limits.fin_norm**2))
    K, _, _ = control.lqr(A, B, Q, R)
    z0 = np.array([0.0 if s in ("psi", "y", "y_int") else model.x0[_STATE_INDEX[s]] for s in states])
    return DesignPoint(trim, A, B, Q, R, np.asarray(K), z0, model.u0.copy())


def schedule_altitudes(launch: LaunchCondition, config: LQRConfig) -> list[float]:
    """Design altitudes from the launch down to ``lowest_design_altitude_ft``."""
    if not config.scheduled:
        return [launch.altitude_ft]
    return list(np.linspace(launch.altitude_ft, config.lowest_design_altitude_ft, config.schedule_points))


def static_pressure_psf(sim: GliderSim, launch: LaunchCondition, altitude_ft: float) -> float:
    sim.initialise(launch_ic(replace(launch, altitude_ft=altitude_ft)))
    return sim.get(prop.STATIC_PRESSURE_PSF)


def design(launch: str | LaunchCondition, config: LQRConfig | None = None,
           sim: GliderSim | None = None, wind: SteadyWind | None = None,
           model: ModelError | None = None) -> list[DesignPoint]:
    """The design points of the schedule, highest first (``optimal``: in the order flown).

    ``sim`` names the aircraft (its root and name); the design is trimmed and linearised on a private,
    freshly built sim of it in calm air, so the gains are a function of the aircraft and the
    arguments alone, never of what a caller's sim has flown. ``model`` is the aircraft as
    ``glider_rl.sim.uncertainty`` makes it (default nominal): only an oracle is designed on a drawn one.
    """
    lc, cfg = get_launch(launch), config or LQRConfig()
    sim = GliderSim(sim.root, sim.aircraft, model=model) if sim is not None else GliderSim(model=model)
    if cfg.set_point not in SET_POINTS:
        raise ValueError(f"unknown LQR set_point {cfg.set_point!r}; valid: {', '.join(SET_POINTS)}")
    if cfg.set_point == "optimal":
        return tracking_design(lc, limit(lc, wind, load_polar(sim, model=sim.model)), cfg, sim)
    if cfg.set_point == "best-glide":
        polar = load_polar(sim, model=sim.model)
        altitudes = np.linspace(lc.altitude_ft, cfg.lowest_design_altitude_ft, cfg.glide_schedule_points)
        return [design_point(sim, replace(lc, altitude_ft=float(h), mach=polar.best_glide(float(h)).mach), cfg)
                for h in altitudes]
    if cfg.alpha_deg is not None:
        lc = replace(lc, mach=mach_for_alpha(sim, lc, cfg.alpha_deg))
    p0 = static_pressure_psf(sim, lc, lc.altitude_ft)
    points = []
    for h in schedule_altitudes(lc, cfg):
        mach = lc.mach * math.sqrt(p0 / static_pressure_psf(sim, lc, h))  # qbar = 0.7 p M^2 held
        points.append(design_point(sim, replace(lc, altitude_ft=h, mach=mach), cfg))
    return points


def tracking_design(launch: LaunchCondition, glide: OptimalGlide, config: LQRConfig,
                    sim: GliderSim) -> list[DesignPoint]:
    """One design point per node of the optimal glide, linearised at its reference state.

    The reference is the point-mass optimum as a 6-DoF state in still air: U, W from the airspeed
    and alpha, theta = gamma + alpha, Q = d(gamma)/dt, wings level on the course, the fin that trims
    the pitching moment at that alpha and Mach (from the polar). Its altitude is floored at
    ``flare_clearance_ft``, its alpha kept ``reference_alpha_margin_deg`` inside the envelope, and
    it ends where the airspeed falls below ``reference_mach_floor``.
    """
    polar = load_polar(sim, model=sim.model)
    # Below the floor the float's last seconds trade sideslip margin (beta grows as 1/V in turbulence) for
    # little range: the reference ends there and its last point is held to touchdown.
    schedule = glide.schedule[glide.schedule.mach >= config.reference_mach_floor].copy()
    high = polar.alpha_deg[-1] - config.reference_alpha_margin_deg
    schedule["alpha_deg"] = schedule.alpha_deg.clip(polar.alpha_deg[0], high)
    schedule["h_ft"] = schedule.h_ft.clip(lower=config.flare_clearance_ft)
    body = reference_body_states(schedule)
    course = launch.heading_deg * DEG_TO_RAD
    points = []
    for row, ref in zip(schedule.itertuples(), body.itertuples(), strict=True):
        mach = float(np.clip(row.mach, polar.mach[0], polar.mach[-1]))
        fin = polar.fin(row.alpha_deg, mach)
        x0 = np.array([ref.U_fps, 0.0, ref.W_fps, 0.0, ref.theta_rad, course, 0.0, ref.Q_rad_s, 0.0,
                       row.h_ft, 0.0, 0.0])
        linear_at = x0.copy()
        linear_at[9] = max(row.h_ft, config.lowest_design_altitude_ft / 10.0)  # no ground contact in the Jacobian
        model = linearise_at(sim, launch, linear_at, np.array([fin, fin]))
        model = LinearModel(model.A, model.B, x0, model.u0)
        trim = TrimResult(launch.name, row.h_ft, mach, row.alpha_deg, math.degrees(ref.theta_rad), row.gamma_deg,
                          math.nan, fin, fin, fin, math.nan, math.nan, math.nan, math.nan, 0)
        points.append(_lqr(trim, model, course, config))
    return points


def mach_for_alpha(sim: GliderSim, launch: LaunchCondition, alpha_deg: float) -> float:
    """The Mach at which the launch altitude trims at ``alpha_deg`` (bisection; trim alpha falls with Mach)."""
    low, high = 0.3, 0.94
    for _ in range(30):
        mid = 0.5 * (low + high)
        if trim_glide(sim, launch, mach=mid).alpha_deg > alpha_deg:
            low = mid
        else:
            high = mid
    return 0.5 * (low + high)


class LQRController:
    """The scheduled LQR as a :class:`~glider_rl.controllers.policy.Policy` over ``GliderEnv``'s observation.

    Reads the 12-state observation (eq. 2), forms ``z`` for the designed states and returns
    ``clip(u0(s) - K(s) (z - z0(s)), -1, 1)`` with K, z0, u0 interpolated linearly in the
    schedule variable ``s``: the altitude (``schedule_on="altitude"``) or the energy height
    (``"energy"``, for a schedule along a trajectory). With ``y_int`` among the states it
    integrates the cross-range over ``control_dt_s`` steps (the env's 10 Hz by default), and
    ``reset()`` clears that integral.
    """

    def __init__(self, points: Sequence[DesignPoint], states: Sequence[str], course_deg: float = 0.0,
                 control_dt_s: float = 0.1, schedule_on: str = "altitude",
                 alpha_limit: tuple[float, float] | None = None) -> None:
        if schedule_on not in ("altitude", "energy"):
            raise ValueError(f"schedule_on must be 'altitude' or 'energy', got {schedule_on!r}")
        self._alpha_limit = alpha_limit  # (alpha_deg, gain per degree) of LQRConfig.alpha_limit_deg, or None
        self._energy = schedule_on == "energy"
        self.states = tuple(states)
        keyed = [(self._schedule_value(p), p) for p in points]
        keyed.sort(key=lambda kp: kp[0])
        self.points = tuple(p for _, p in keyed)
        self._h = [k for k, _ in keyed]
        K, z0, u0 = (np.stack([getattr(p, k) for p in self.points]) for k in ("K", "z0", "u0"))
        # Per segment: value at its lower end and its change across it (one point: no change).
        self._K, self._dK = K, np.diff(K, axis=0, append=K[-1:])
        self._z0, self._dz0 = z0, np.diff(z0, axis=0, append=z0[-1:])
        self._u0, self._du0 = u0, np.diff(u0, axis=0, append=u0[-1:])
        self._course, self._origin, self._line = math.radians(course_deg), (0.0, 0.0), True
        self._order = [_Z_INDEX[s] for s in self.states]
        self._integrate, self._dt, self._y_int = "y_int" in self.states, control_dt_s, 0.0
        self._u, self._w, self._theta = (self.states.index(s) for s in ("U", "W", "theta"))
        self._path: tuple[float | None, float] | None = None  # hold_path's flight-path angle and alpha offset, rad

    def _schedule_value(self, point: DesignPoint) -> float:
        if not self._energy:
            return point.trim.altitude_ft
        z = dict(zip(self.states, point.z0, strict=True))
        return energy_height_ft(point.trim.altitude_ft, math.hypot(z["U"], z["W"]))

    def reset(self) -> None:
        """Clear the cross-range integral and a flight-path command (the only state the controller keeps)."""
        self._y_int = 0.0
        self._path = None

    @property
    def course_rad(self) -> float:
        """The course (heading mode: the heading) the law holds, rad from north (:meth:`steer` moves it)."""
        return self._course

    def steer(self, course_rad: float, through_ft: tuple[float, float] | None = None) -> None:
        """Hold another course: along the line through ``through_ft`` (P_N, P_E), or, with None, the heading alone.

        The design's course error becomes ``psi - course_rad``. On a line the cross-range is measured from it; in
        heading mode it is held at 0 (and its integral cleared), so the law holds the heading and a guidance law
        that re-aims every step corrects the drift. Guidance (``controllers.guidance``) steers the LQR this way.
        """
        self._course = course_rad
        self._line = through_ft is not None
        if self._line:
            self._origin = through_ft
        else:
            self._y_int = 0.0

    def hold_path(self, gamma_rad: float | None, alpha_offset_rad: float = 0.0) -> None:
        """Fly the flight-path angle ``gamma_rad`` (positive up) at alpha ``alpha0 + alpha_offset_rad``; with None,
        the schedule's own path (``theta0 - alpha0``) at that alpha, which at offset 0 is the schedule's own glide.

        The references become ``theta = gamma + alpha`` and ``W = U0 tan(alpha)``, ``alpha0 = atan(W0 / U0)`` the
        schedule's trim alpha. The design holds alpha tightly (the short period) and the path loosely (the speed
        mode), so a path unlike the glide's own is flown by the offset: guidance closes that loop
        (``controllers.guidance.FinalApproach``).
        """
        self._path = None if gamma_rad is None and alpha_offset_rad == 0.0 else (gamma_rad, alpha_offset_rad)

    def segment(self, value: float) -> tuple[int, float]:
        h = self._h
        if len(h) == 1 or value <= h[0]:
            return 0, 0.0
        i = min(bisect.bisect_right(h, value) - 1, len(h) - 2)
        return i, min((value - h[i]) / (h[i + 1] - h[i]), 1.0)

    def gains(self, value: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """K, z0, u0 interpolated linearly at the schedule variable (held beyond the end points)."""
        return self.gains_at(*self.segment(value))

    def gains_at(self, i: int, f: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """K, z0, u0 at fraction ``f`` of segment ``i`` (:meth:`segment`), z0's pitch moved by :meth:`hold_path`."""
        z0 = self._z0[i] + f * self._dz0[i]
        if self._path is not None:
            gamma, offset = self._path
            trim_alpha = math.atan2(z0[self._w], z0[self._u])
            path = z0[self._theta] - trim_alpha if gamma is None else gamma
            alpha = trim_alpha + offset
            z0[self._theta], z0[self._w] = path + alpha, z0[self._u] * math.tan(alpha)
        return self._K[i] + f * self._dK[i], z0, self._u0[i] + f * self._du0[i]

    def regulated(self, obs: np.ndarray) -> tuple[list[float], float]:
        """The regulated states ``z`` of an observation and the schedule variable; advances the cross-range integral."""
        x = obs.tolist() if isinstance(obs, np.ndarray) else list(obs)
        _, y = to_course_frame(x[_P_N] - self._origin[0], x[_P_E] - self._origin[1], self._course)
        if not self._line:
            y = 0.0
        full = [*x[:5], wrap_pi(x[_PSI] - self._course), *x[6:10], y, self._y_int]
        z = [full[i] for i in self._order]
        if self._integrate:
            self._y_int += y * self._dt
        # per step: the scalar form of observations.energy_height_of (a NumPy call costs 4 of this call's 19 us)
        value = energy_height_ft(x[_H], math.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)) if self._energy else x[_H]
        return z, value

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        z, value = self.regulated(obs)
        K, z0, u0 = self.gains(value)
        rcf, lcf = (u0 - K @ (np.array(z) - z0)).tolist()
        if self._alpha_limit is not None:
            limit_deg, gain = self._alpha_limit
            push = gain * max(0.0, math.degrees(math.atan2(z[self._w], z[self._u])) - limit_deg)  # alpha = atan(W / U)
            rcf, lcf = rcf + push, lcf + push
        return np.array([min(max(rcf, -1.0), 1.0), min(max(lcf, -1.0), 1.0)], dtype=np.float32)


def make_lqr(name: str, launch: str | LaunchCondition, config: LQRConfig | None = None,
             sim: GliderSim | None = None, course_deg: float | None = None,
             wind: SteadyWind | None = None, model: ModelError | None = None) -> LQRController:
    """A named LQR variant (``variants.LQR_VARIANTS`` or the oracle) designed for ``launch``.

    ``config.alpha_deg`` designs ``lqr`` to hold another angle of attack than the launch's trim;
    ``wind`` is the steady wind ``lqr-optimal``'s reference glide is optimised for (default calm);
    ``model`` the aircraft it is trimmed, linearised and planned on (default nominal; :func:`design`).
    """
    lc, cfg = get_launch(launch), variant_config(name, config)
    points = design(lc, cfg, sim, wind, model)
    limit = None if cfg.alpha_limit_deg is None else (cfg.alpha_limit_deg, cfg.alpha_limit_gain)
    return LQRController(points, cfg.states, lc.heading_deg if course_deg is None else course_deg,
                         schedule_on="energy" if cfg.set_point == "optimal" else "altitude", alpha_limit=limit)


def oracle_tracker(env: GliderEnv, config: LQRConfig | None = None) -> LQRController:
    """``lqr-optimal-oracle``: the optimal glide's tracker planned on the truth of the episode ``env`` was just reset
    to: its true dispersed launch (on the launch's course and alpha), the condition's true steady wind, and the drawn
    aircraft (``glider_rl.sim.uncertainty``), on which it is also trimmed and linearised.

    For analysis and as a privileged teacher (``TrainConfig.demonstrator``), never a baseline row. Where
    IPOPT fails on the drawn aircraft, it tracks the nominal aircraft's plan from the same launch.
    """
    nominal = env.launch
    launched = replace(env.active_launch, heading_deg=nominal.heading_deg, alpha_deg=nominal.alpha_deg)
    wind = SteadyWind.of(env.active_conditions)
    try:
        return make_lqr(ORACLE, launched, config, sim=env.sim, course_deg=nominal.heading_deg, wind=wind,
                        model=env.active_uncertainty.model)
    except OptimalControlError:
        return make_lqr(ORACLE, launched, config, sim=env.sim, course_deg=nominal.heading_deg, wind=wind)


def variant_config(name: str, config: LQRConfig | None = None) -> LQRConfig:
    """The design of a named variant.

    ``lqr`` (course hold at the launch's dynamic pressure), ``lqr-decoupled`` (no psi, y: the
    paper's), ``lqr-integral`` (plus the cross-range integral), ``lqr-glide`` (the integral design
    at the speed for best glide) and ``lqr-optimal`` (the integral design tracking the optimal glide).
    """
    if name not in (*LQR_VARIANTS, *ORACLES):
        raise UnknownControllerError(f"unknown LQR {name!r}; valid: {', '.join((*LQR_VARIANTS, *ORACLES))} (an LQG: "
                                     "controllers.lqg.make_controller)")
    cfg = config or LQRConfig()
    set_point = {"lqr-glide": "best-glide", "lqr-optimal": "optimal", "lqr-optimal-oracle": "optimal"}.get(
        name, cfg.set_point)
    integral = name in ("lqr-integral", "lqr-glide", "lqr-optimal", "lqr-optimal-oracle") or (
        cfg.crossrange_integral and name == "lqr")
    return replace(cfg, course_hold=name != "lqr-decoupled", crossrange_integral=integral, set_point=set_point)


@dataclass(frozen=True)
class LoopMargins:
    """Stability margins of one fin loop broken at the plant input, the other loop closed."""

    loop: str
    gain_margin_db: float
    phase_margin_deg: float
    gain_crossover_rad_s: float
    phase_crossover_rad_s: float


def loop_margins(point: DesignPoint) -> list[LoopMargins]:
    """``control.stability_margins`` of ``L_j(s) = K_j (sI - A + B_o K_o)^-1 B_j`` per fin."""
    margins = []
    for j, name in enumerate(INPUTS):
        other = [k for k in range(len(INPUTS)) if k != j]
        A_closed = point.A - point.B[:, other] @ point.K[other, :]
        loop = control.ss(A_closed, point.B[:, [j]], point.K[[j], :], 0.0)
        gm, pm, _, wpc, wgc, _ = control.stability_margins(loop)
        margins.append(LoopMargins(name, 20.0 * math.log10(gm) if np.isfinite(gm) and gm > 0 else math.inf,
                                   float(pm), float(wgc), float(wpc)))
    return margins
