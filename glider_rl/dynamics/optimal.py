"""The range limit: the maximum-range glide of a point mass on the JSBSim polar, by direct collocation (CasADi, IPOPT).

The vehicle is a point mass flying the trimmed polar (``glider_rl.dynamics.polar``) through JSBSim's
standard atmosphere and gravity, over a spherical Earth, in a steady uniform wind of
``w_along`` (tailwind positive) and ``w_cross`` along and across the course:

    dx/dt     = R/(R+h) (sqrt((V cos g)^2 - w_cross^2) + w_along)    ground distance along the course
    dh/dt     = V sin g
    dV/dt     = -D/m - g_eff(h) sin g
    dgamma/dt = L/(m V) - (g_eff(h)/V - V/(R+h)) cos g

with L, D = 1/2 rho(h) V^2 S (CL, CD)(alpha, M), M = V / a(h), the airspeed V and the
flight-path angle g in the air mass, the crab angle that holds the course against the
crosswind implied, and the control alpha. It maximises x(t_f) from the launch (level,
``gamma_deg``), subject to the polar's alpha span (the env's envelope), Mach inside the
envelope, h >= 0 and h(t_f) = 0, t_f free. The polar, the atmosphere and gravity are
cubic B-spline interpolants (``casadi.interpolant``) of the JSBSim-read tables; the
collocation is Legendre-Gauss-Radau of degree 3 on ``nodes`` intervals with alpha constant
over each, solved by IPOPT. Mesh refinement: 80 and 160 intervals agree to 0.05 % (LC1 0.04 %, LC2 0.045 %).

The final flare is the pull-up before the ground and the float along it to touchdown
(:func:`flare_start`). ``flare_share`` is the fraction of the range flown in it.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from glider_rl.common.cache import cache_dir, keep, remembered, store_text
from glider_rl.common.units import DEG_TO_RAD, EARTH_RADIUS_FT, FT_TO_M, KT_TO_FPS, RAD_TO_DEG
from glider_rl.sim.conditions import Conditions, get_conditions
from glider_rl.sim.launch import LaunchCondition, get_launch

if TYPE_CHECKING:  # CasADi and the polar (SciPy) load with the first solve, not with the module (--help)
    import casadi as ca

    from glider_rl.dynamics.polar import Polar

OPTIMAL_FORMAT = 3  # bump when the problem or the stored result changes: old cache files are then never read (3: on
# format-2 polars, computed on a private calm sim; the schedule stored with every digit)
SCHEDULE_COLUMNS = ("t_s", "downrange_m", "h_ft", "tas_fps", "mach", "alpha_deg", "gamma_deg")
SCALE = np.array([1.0e5, 1.0e4, 1.0e3, 1.0])  # x ft, h ft, V ft/s, gamma rad: decision variables are O(1)
DEGREE = 3


class OptimalControlError(RuntimeError):
    """IPOPT did not find the optimum: names its return status and what to try."""


@dataclass(frozen=True)
class SteadyWind:
    """A steady wind as the point mass sees it: components along (tailwind +) and across the course, ft/s."""

    along_fps: float = 0.0
    cross_fps: float = 0.0

    @classmethod
    def from_speed(cls, speed_fps: float, from_deg: float) -> SteadyWind:
        """A wind of ``speed_fps`` blowing from ``from_deg`` off the course (0: headwind, 90: from the right)."""
        toward = math.radians(from_deg) + math.pi
        return cls(speed_fps * math.cos(toward), speed_fps * math.sin(toward))

    @classmethod
    def of(cls, conditions: str | Conditions) -> SteadyWind:
        """The steady part of a condition; turbulence and gusts have zero mean and are left out."""
        wind = get_conditions(conditions).wind
        if wind is not None and wind.max_speed_fps is not None:
            raise ValueError(f"{get_conditions(conditions).name} draws its wind per run: give the wind itself "
                             "(--wind-kt, --wind-from-deg) or the run's drawn conditions")
        return cls() if wind is None else cls.from_speed(wind.speed_fps, wind.from_deg)


@dataclass(frozen=True)
class OptimalConfig:
    """The discretisation and the solver's settings."""

    nodes: int = 80  # collocation intervals; 160 changes the range by < 0.05 %
    tolerance: float = 1e-9  # IPOPT's tol
    max_iterations: int = 3000


@dataclass(frozen=True)
class OptimalGlide:
    """The solution: the range limit, the schedule (SCHEDULE_COLUMNS) and how it was found."""

    launch: str
    range_km: float
    flight_time_s: float
    flare_share: float  # fraction of the range flown in the final pull-up
    flare_start_km: float
    status: str  # IPOPT's return status
    iterations: int
    solve_time_s: float
    nodes: int
    wind_along_fps: float
    wind_cross_fps: float
    schedule: pd.DataFrame

    def report(self) -> dict:
        """Everything but the schedule, for ``--json`` and the cache."""
        return {k: v for k, v in asdict(self).items() if k != "schedule"}


# ---------------------------------------------------------------------------- the model
def interpolants(polar: Polar) -> dict[str, ca.Function]:
    import casadi as ca

    grid = [polar.alpha_deg.tolist(), polar.mach.tolist()]
    flat = {"cl": polar.cl.ravel(order="F"), "cd": polar.cd.ravel(order="F")}  # CasADi: first axis fastest
    out = {name: ca.interpolant(name, "bspline", grid, values) for name, values in flat.items()}
    for name in ("density_slugs_ft3", "sound_speed_fps", "gravity_eff_ft_s2"):
        out[name] = ca.interpolant(name, "bspline", [polar.altitude_ft.tolist()], getattr(polar, name))
    return out


def _dynamics(polar: Polar, wind: SteadyWind) -> ca.Function:
    """The scaled point-mass ODE: d(state/scale)/dt as a CasADi function of (state/scale, alpha_deg)."""
    import casadi as ca

    f = interpolants(polar)
    xs, alpha = ca.MX.sym("xs", 4), ca.MX.sym("alpha_deg")
    _, h, v, gamma = (xs[i] * SCALE[i] for i in range(4))
    # Clamped into the tables (a B-spline is 0 outside them): IPOPT may step outside before it converges.
    table_h = ca.fmin(ca.fmax(h, polar.altitude_ft[0]), polar.altitude_ft[-1])
    rho, a, g = f["density_slugs_ft3"](table_h), f["sound_speed_fps"](table_h), f["gravity_eff_ft_s2"](table_h)
    mach = v / a
    cl_cd = ca.vertcat(ca.fmin(ca.fmax(alpha, polar.alpha_deg[0]), polar.alpha_deg[-1]),
                       ca.fmin(ca.fmax(mach, polar.mach[0]), polar.mach[-1]))
    qs = 0.5 * rho * v**2 * polar.wing_area_sqft
    lift, drag = qs * f["cl"](cl_cd), qs * f["cd"](cl_cd)
    r = EARTH_RADIUS_FT + h
    ground = ca.sqrt((v * ca.cos(gamma)) ** 2 - wind.cross_fps**2) + wind.along_fps
    rates = ca.vertcat(EARTH_RADIUS_FT / r * ground, v * ca.sin(gamma), -drag / polar.mass_slugs - g * ca.sin(gamma),
                       lift / (polar.mass_slugs * v) - (g / v - v / r) * ca.cos(gamma))
    return ca.Function("glide", [xs, alpha], [rates / SCALE, mach])


def radau() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Collocation coefficients C (derivatives), D (end values) of the degree-3 Radau points (CasADi's recipe)."""
    import casadi as ca

    tau = np.append(0.0, ca.collocation_points(DEGREE, "radau"))
    C, D = np.zeros((DEGREE + 1, DEGREE + 1)), np.zeros(DEGREE + 1)
    for j in range(DEGREE + 1):
        basis = np.poly1d([1.0])
        for r in range(DEGREE + 1):
            if r != j:
                basis *= np.poly1d([1.0, -tau[r]]) / (tau[j] - tau[r])
        D[j] = basis(1.0)
        derivative = np.polyder(basis)
        for r in range(DEGREE + 1):
            C[j, r] = derivative(tau[r])
    return tau, C, D


# ---------------------------------------------------------------------------- the problem
def solve(launch: str | LaunchCondition, wind: SteadyWind | None = None, polar: Polar | None = None,
          config: OptimalConfig | None = None) -> OptimalGlide:
    """The maximum-range glide from a launch (level flight at its altitude and Mach) to h = 0.

    Raises :class:`OptimalControlError` when IPOPT does not report success.
    """
    import casadi as ca

    from glider_rl.dynamics.polar import load_polar

    lc, wind, cfg = get_launch(launch), wind or SteadyWind(), config or OptimalConfig()
    polar = polar or load_polar()
    _, a0, _ = polar.atmosphere(lc.altitude_ft)
    v0 = lc.mach * a0
    ode = _dynamics(polar, wind)
    tau, C, D = radau()
    n = cfg.nodes

    opti = ca.Opti()
    X = opti.variable(4, n + 1)  # scaled state at the interval ends
    Xc = opti.variable(4, n * DEGREE)  # scaled state at the collocation points
    U = opti.variable(1, n)  # alpha, deg, per interval
    tf = opti.variable()  # flight time in 1000 s
    dt = tf * 1000.0 / n
    mach_low, mach_high = polar.mach[0], polar.mach[-1]
    for k in range(n):
        points = [X[:, k]] + [Xc[:, k * DEGREE + j] for j in range(DEGREE)]
        for j in range(1, DEGREE + 1):
            slope = sum(C[r, j] * points[r] for r in range(DEGREE + 1))
            rates, mach = ode(points[j], U[k])
            opti.subject_to(slope == dt * rates)
            opti.subject_to(opti.bounded(mach_low, mach, mach_high))
            opti.subject_to(points[j][1] >= 0.0)
        opti.subject_to(X[:, k + 1] == sum(D[r] * points[r] for r in range(DEGREE + 1)))
    opti.subject_to(opti.bounded(polar.alpha_deg[0], U, polar.alpha_deg[-1]))
    opti.subject_to(X[:, 0] == np.array([0.0, lc.altitude_ft, v0, math.radians(lc.gamma_deg)]) / SCALE)
    opti.subject_to(X[1, n] == 0.0)
    opti.subject_to(X[2, :] * SCALE[2] * ca.cos(X[3, :]) >= abs(wind.cross_fps) + 50.0)  # can hold the course
    opti.subject_to(opti.bounded(0.05, tf, 5.0))
    opti.minimize(-X[0, n])
    _initial_guess(opti, X, Xc, U, tf, lc, v0, tau, n)
    opti.solver("ipopt", {"print_time": False},
                {"print_level": 0, "sb": "yes", "tol": cfg.tolerance, "max_iter": cfg.max_iterations})
    started = time.perf_counter()
    try:
        sol = opti.solve()
    except RuntimeError:
        stats = opti.stats()
        raise OptimalControlError(
            f"IPOPT did not converge for {lc.name} ({stats.get('return_status', 'unknown status')} after "
            f"{stats.get('iter_count', '?')} iterations); try more --nodes, a launch inside the envelope, "
            f"or a weaker wind") from None
    stats = sol.stats()
    return _result(lc, wind, cfg, sol.value(X), sol.value(U), sol.value(tf) * 1000.0, polar, stats,
                   time.perf_counter() - started)


def _initial_guess(opti: ca.Opti, X, Xc, U, tf, lc: LaunchCondition, v0: float, tau: np.ndarray, n: int) -> None:
    """A straight 5-degree glide at constant speed: feasible enough for IPOPT to start from."""
    gamma = math.radians(-5.0)
    t_f = lc.altitude_ft / (0.8 * v0 * math.sin(-gamma))
    s = np.linspace(0.0, 1.0, n + 1)
    sc = np.concatenate([(k + tau[1:]) / n for k in range(n)])

    def states(frac: np.ndarray) -> np.ndarray:
        return np.vstack([frac * 0.8 * v0 * math.cos(gamma) * t_f, lc.altitude_ft * (1.0 - frac),
                          np.full_like(frac, 0.8 * v0), np.full_like(frac, gamma)]) / SCALE[:, None]

    opti.set_initial(X, states(s))
    opti.set_initial(Xc, states(sc))
    opti.set_initial(U, 2.0)
    opti.set_initial(tf, t_f / 1000.0)


def _result(lc: LaunchCondition, wind: SteadyWind, cfg: OptimalConfig, X: np.ndarray, U: np.ndarray, tf: float,
            polar: Polar, stats: dict, solve_s: float) -> OptimalGlide:
    x, h, v, gamma = (X.T * SCALE).T
    t = np.linspace(0.0, tf, cfg.nodes + 1)
    alpha = np.append(U, U[-1])  # each interval's alpha, the last repeated at touchdown
    sound = np.array([polar.atmosphere(float(hi))[1] for hi in h])
    schedule = pd.DataFrame({"t_s": t, "downrange_m": x * FT_TO_M, "h_ft": h, "tas_fps": v, "mach": v / sound,
                             "alpha_deg": alpha, "gamma_deg": gamma * RAD_TO_DEG}, columns=SCHEDULE_COLUMNS)
    start = flare_start(h, gamma)
    return OptimalGlide(
        launch=lc.name, range_km=float(x[-1]) * FT_TO_M / 1000.0, flight_time_s=float(tf),
        flare_share=float((x[-1] - x[start]) / x[-1]), flare_start_km=float(x[start]) * FT_TO_M / 1000.0,
        status=str(stats["return_status"]), iterations=int(stats["iter_count"]), solve_time_s=solve_s,
        nodes=cfg.nodes, wind_along_fps=wind.along_fps, wind_cross_fps=wind.cross_fps, schedule=schedule)


def flare_start(h_ft: np.ndarray, gamma: np.ndarray) -> int:
    """Where the final flare starts: the last minimum of the flight-path angle before the ground.

    "The ground" is the first node below 1 % of the launch altitude; from the minimum before it
    the glide pulls up, floats along the ground and touches down.
    """
    low = np.flatnonzero(h_ft < 0.01 * h_ft[0])
    i = int(low[0]) if len(low) else len(h_ft) - 1
    while i > 0 and gamma[i - 1] <= gamma[i]:
        i -= 1
    return i


# ---------------------------------------------------------------------------- cached solutions
def limit(launch: str | LaunchCondition, wind: SteadyWind | None = None, polar: Polar | None = None,
          config: OptimalConfig | None = None) -> OptimalGlide:
    """:func:`solve`, through the on-disk cache (keyed by the polar's hash, the launch, the wind and the mesh)."""
    from glider_rl.dynamics.polar import load_polar

    lc, wind, cfg = get_launch(launch), wind or SteadyWind(), config or OptimalConfig()
    polar = polar or load_polar()
    # What the point mass sees of the launch (not its name, heading or initial alpha)
    state = [lc.altitude_ft, lc.mach, lc.gamma_deg, lc.latitude_deg]
    text = json.dumps([OPTIMAL_FORMAT, polar.key, state, asdict(wind), asdict(cfg)], sort_keys=True)
    key = hashlib.sha256(text.encode()).hexdigest()[:20]
    root = cache_dir()
    folder = root / f"optimal-{key}"
    report, table = folder / "report.json", folder / "schedule.csv"
    if (kept := remembered(folder)) is not None:
        return kept
    if report.is_file() and table.is_file():
        try:
            return OptimalGlide(**json.loads(report.read_text()), schedule=_read_schedule(table))
        except (ValueError, TypeError, OSError):
            pass  # unreadable: solved again and replaced
    glide = solve(lc, wind, polar, cfg)
    text = glide.schedule.to_csv(index=False)  # every digit (repr): a cached glide is the solved one, bit for bit
    # what a later reader of the cache gets, so the first process to solve flies the same plan as the others
    glide = replace(glide, schedule=_read_schedule(io.StringIO(text)))
    if not (store_text(root, table, text) and store_text(root, report, json.dumps(glide.report(), indent=2) + "\n")):
        keep(folder, glide)
    return glide


def _read_schedule(path: Path | io.StringIO) -> pd.DataFrame:
    """A cached schedule.csv, or ValueError if it is not one (other columns, text or missing values)."""
    schedule = pd.read_csv(path)  # pandas >= 3 reads floats back exactly (round trip)
    if tuple(schedule.columns) != SCHEDULE_COLUMNS or len(schedule) < 2:
        raise ValueError(f"{path} is not a schedule (columns {list(schedule.columns)})")
    values = schedule.to_numpy(dtype=float)  # ValueError on a text cell
    if not np.isfinite(values).all():
        raise ValueError(f"{path} holds values that are not finite numbers")
    return schedule


def wind_for(condition: str | Conditions | None, wind_kt: float | None = None,
             wind_from_deg: float | None = None) -> SteadyWind:
    """The steady wind of a condition, or of an explicit speed (kt) and direction (deg off the course)."""
    if wind_kt is None and wind_from_deg is None:
        return SteadyWind.of(condition or "calm")
    base = get_conditions(condition or "calm").wind
    speed = wind_kt * KT_TO_FPS if wind_kt is not None else (base.speed_fps if base else 0.0)
    direction = wind_from_deg if wind_from_deg is not None else (base.from_deg if base else 0.0)
    return SteadyWind.from_speed(speed, direction)


def reference_body_states(schedule: pd.DataFrame) -> pd.DataFrame:
    """The schedule as the 6-DoF sees it in still air: U, W (ft/s), theta (rad) and its rate Q (rad/s)."""
    alpha, gamma = schedule.alpha_deg.to_numpy() * DEG_TO_RAD, schedule.gamma_deg.to_numpy() * DEG_TO_RAD
    v = schedule.tas_fps.to_numpy()
    theta = gamma + alpha
    q = np.gradient(gamma, schedule.t_s.to_numpy())
    return pd.DataFrame({"U_fps": v * np.cos(alpha), "W_fps": v * np.sin(alpha), "theta_rad": theta, "Q_rad_s": q})
