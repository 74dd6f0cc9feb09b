"""The reachable footprint: every ground point a launch state can glide to, by one maximum-range solve per bearing.

The range limit (``glider_rl.dynamics.optimal``) flies one course. The footprint lets the
point mass turn: it adds the heading ``psi`` (off the course, positive right) and the bank
``mu`` as a second control, so the turn's load factor acts on the polar (the lift that
banks the path is lift that does not hold it up, and its induced drag is the polar's):

    dx/dt     = R/(R+h) (V cos g cos psi + w_along)      along the course
    dy/dt     = R/(R+h) (V cos g sin psi + w_cross)      across it, positive right
    dh/dt     = V sin g
    dV/dt     = -D/m - g_eff(h) sin g
    dgamma/dt = L cos mu/(m V) - (g_eff(h)/V - V/(R+h)) cos g
    dpsi/dt   = L sin mu/(m V cos g)

For a bearing ``b`` off the course it maximises the distance ``x cos b + y sin b`` of the
touchdown point (h = 0) subject to its lying on that bearing (``-x sin b + y cos b = 0``),
with |mu| <= ``max_bank_deg`` and the polar's alpha and Mach spans, by the same degree-3
Radau collocation as the limit. This is the reachable domain of Tsuchiya (Trans. JSASS,
2006): the maximum glide with the optimal bank, solved per direction, as the extreme
downrange and crossrange trajectories of a landing footprint (Saraf et al.). The bearings
are solved outward from the course, each warm-started from its neighbour's solution, so the
boundary is one continuous family. Along the course in calm air the problem is the limit's
(bank 0), and the two agree to the solver's tolerance.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import time
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

from glider_rl.common.cache import cache_dir, keep, remembered, store_text
from glider_rl.common.units import EARTH_RADIUS_FT, FT_TO_M, RAD_TO_DEG
from glider_rl.dynamics.optimal import DEGREE, OptimalControlError, SteadyWind, interpolants, radau
from glider_rl.sim.launch import LaunchCondition, get_launch

if TYPE_CHECKING:
    import casadi as ca

    from glider_rl.dynamics.polar import Polar

FOOTPRINT_FORMAT = 1  # bump when the problem or the stored table changes
FOOTPRINT_COLUMNS = ("bearing_deg", "range_m", "downrange_m", "crossrange_m", "flight_time_s", "final_heading_deg",
                     "max_bank_deg", "iterations", "solve_time_s")
_SCALE = np.array([1.0e5, 1.0e5, 1.0e4, 1.0e3, 1.0, 1.0])  # x, y ft, h ft, V ft/s, gamma, psi rad


@dataclass(frozen=True)
class FootprintConfig:
    """The bearings, the discretisation and the bank limit."""

    bearings: int = 36
    """Bearings solved, evenly spaced from the course (issue 25 asks for at least 36: every 10 deg)."""
    nodes: int = 80
    """Collocation intervals per solve, as the limit's (``OptimalConfig.nodes``)."""
    max_bank_deg: float = 60.0
    """The largest bank: a 2 g level turn, the usual limit of a light airframe (CS-23's normal category: 3.8 g)."""
    tolerance: float = 1e-9
    """IPOPT's tol, as the limit's."""
    max_iterations: int = 3000
    """IPOPT's iteration limit per bearing."""


@dataclass(frozen=True)
class Footprint:
    """The boundary of the reachable set: one row per bearing (FOOTPRINT_COLUMNS), bearings off the course."""

    launch: str
    wind_along_fps: float
    wind_cross_fps: float
    nodes: int
    boundary: pd.DataFrame

    def range_at(self, bearing_rad: float) -> float:
        """The largest reachable ground distance (m) along ``bearing_rad`` off the course, interpolated.

        Interpolated linearly in the boundary's Cartesian points, so a straight edge between two
        solved bearings stays straight.
        """
        b = self.boundary.sort_values("bearing_deg")
        angles = np.radians(b.bearing_deg.to_numpy()) % (2.0 * math.pi)
        order = np.argsort(angles)
        angles, x, y = angles[order], b.downrange_m.to_numpy()[order], b.crossrange_m.to_numpy()[order]
        target = bearing_rad % (2.0 * math.pi)
        i = int(np.searchsorted(angles, target)) % len(angles)
        j = i - 1  # the two solved bearings either side (wrapping past 360)
        p, q = np.array([x[j], y[j]]), np.array([x[i], y[i]])
        direction = np.array([math.cos(target), math.sin(target)])
        # the ray t * direction meets the chord p + s (q - p): solve [direction, p - q] [t, s] = p
        matrix = np.column_stack([direction, p - q])
        if abs(np.linalg.det(matrix)) < 1e-9:
            return float(np.hypot(*p))
        t, _ = np.linalg.solve(matrix, p)
        return float(t)

    def reachable(self, downrange_m: float, crossrange_m: float) -> bool:
        """Whether a ground point (m along and across the course from the launch) is inside the footprint."""
        distance = math.hypot(downrange_m, crossrange_m)
        return distance <= self.range_at(math.atan2(crossrange_m, downrange_m))

    def drifted(self, wind: SteadyWind) -> Footprint:
        """This (calm) footprint carried by a steady wind: each boundary point moved by the air mass's drift over
        its own flight time.

        In the air mass a point mass reaches the calm set; the ground moves under it by the wind times the time
        aloft. The optimum's speed also shifts with the wind (faster upwind), which this leaves out: against the
        solved windy footprint it is within 1 % along and across a 20 kt wind (``tests/test_footprint.py``), and it
        costs nothing, where a solve costs minutes. Used for winds drawn per run.
        """
        b = self.boundary
        x = b.downrange_m + wind.along_fps * FT_TO_M * b.flight_time_s
        y = b.crossrange_m + wind.cross_fps * FT_TO_M * b.flight_time_s
        moved = b.assign(downrange_m=x, crossrange_m=y, range_m=np.hypot(x, y),
                         bearing_deg=np.degrees(np.arctan2(y, x)))
        return Footprint(self.launch, self.wind_along_fps + wind.along_fps, self.wind_cross_fps + wind.cross_fps,
                         self.nodes, moved.sort_values("bearing_deg", ignore_index=True))

    def scaled(self, factor: float) -> Footprint:
        """This footprint with every range and time aloft multiplied by ``factor``: another airframe's estimate from
        the ratio of its range limit to this one's (what a drag or lift error does to every bearing alike)."""
        b = self.boundary
        moved = b.assign(range_m=b.range_m * factor, downrange_m=b.downrange_m * factor,
                         crossrange_m=b.crossrange_m * factor, flight_time_s=b.flight_time_s * factor)
        return Footprint(self.launch, self.wind_along_fps, self.wind_cross_fps, self.nodes, moved)

    def area_km2(self) -> float:
        """The footprint's area (shoelace formula over the boundary in bearing order)."""
        b = self.boundary.assign(a=np.radians(self.boundary.bearing_deg) % (2 * math.pi)).sort_values("a")
        x, y = b.downrange_m.to_numpy() / 1000.0, b.crossrange_m.to_numpy() / 1000.0
        return float(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))

    def report(self) -> dict:
        """The summary figures, for ``--json``."""
        along = self.boundary.loc[self.boundary.bearing_deg.abs().idxmin()]
        return {"launch": self.launch, "wind_along_fps": self.wind_along_fps, "wind_cross_fps": self.wind_cross_fps,
                "nodes": self.nodes, "bearings": len(self.boundary), "along_course_km": along.range_m / 1000.0,
                "min_range_km": self.boundary.range_m.min() / 1000.0, "area_km2": self.area_km2(),
                "solve_time_s": float(self.boundary.solve_time_s.sum())}


def bearings(count: int) -> list[float]:
    """``count`` bearings (deg off the course), in solve order: 0, then outward alternately right and left."""
    step = 360.0 / count
    right = [k * step for k in range(0, count // 2 + 1)]
    left = [-k * step for k in range(1, count - count // 2)]
    out = [right[0]]
    for k in range(1, max(len(right), len(left) + 1)):
        out += ([right[k]] if k < len(right) else []) + ([left[k - 1]] if k - 1 < len(left) else [])
    return out


# ---------------------------------------------------------------------------- the model
def _dynamics(polar: Polar, wind: SteadyWind) -> ca.Function:
    """The scaled turning point mass: d(state/scale)/dt and Mach, as functions of (state/scale, alpha_deg, mu)."""
    import casadi as ca

    f = interpolants(polar)
    xs, alpha, mu = ca.MX.sym("xs", 6), ca.MX.sym("alpha_deg"), ca.MX.sym("mu")
    _, _, h, v, gamma, psi = (xs[i] * _SCALE[i] for i in range(6))
    table_h = ca.fmin(ca.fmax(h, polar.altitude_ft[0]), polar.altitude_ft[-1])
    rho, a, g = f["density_slugs_ft3"](table_h), f["sound_speed_fps"](table_h), f["gravity_eff_ft_s2"](table_h)
    mach = v / a
    point = ca.vertcat(ca.fmin(ca.fmax(alpha, polar.alpha_deg[0]), polar.alpha_deg[-1]),
                       ca.fmin(ca.fmax(mach, polar.mach[0]), polar.mach[-1]))
    qs = 0.5 * rho * v**2 * polar.wing_area_sqft
    lift, drag = qs * f["cl"](point), qs * f["cd"](point)
    r = EARTH_RADIUS_FT + h
    horizontal = v * ca.cos(gamma)
    rates = ca.vertcat(
        EARTH_RADIUS_FT / r * (horizontal * ca.cos(psi) + wind.along_fps),
        EARTH_RADIUS_FT / r * (horizontal * ca.sin(psi) + wind.cross_fps),
        v * ca.sin(gamma),
        -drag / polar.mass_slugs - g * ca.sin(gamma),
        lift * ca.cos(mu) / (polar.mass_slugs * v) - (g / v - v / r) * ca.cos(gamma),
        lift * ca.sin(mu) / (polar.mass_slugs * horizontal),
    )
    return ca.Function("turning_glide", [xs, alpha, mu], [rates / _SCALE, mach])


class _Problem:
    """One collocation problem for every bearing: the bearing is a parameter, so a solve warm-starts the next."""

    def __init__(self, lc: LaunchCondition, wind: SteadyWind, polar: Polar, cfg: FootprintConfig) -> None:
        import casadi as ca

        self.lc, self.cfg, n = lc, cfg, cfg.nodes
        _, a0, _ = polar.atmosphere(lc.altitude_ft)
        self.v0 = lc.mach * a0
        ode = _dynamics(polar, wind)
        self.tau, C, D = radau()
        opti = self.opti = ca.Opti()
        X, Xc = opti.variable(6, n + 1), opti.variable(6, n * DEGREE)
        U, M, tf = opti.variable(1, n), opti.variable(1, n), opti.variable()
        self.bearing = opti.parameter()
        dt = tf * 1000.0 / n
        for k in range(n):
            points = [X[:, k]] + [Xc[:, k * DEGREE + j] for j in range(DEGREE)]
            for j in range(1, DEGREE + 1):
                slope = sum(C[r, j] * points[r] for r in range(DEGREE + 1))
                rates, mach = ode(points[j], U[k], M[k])
                opti.subject_to(slope == dt * rates)
                opti.subject_to(opti.bounded(polar.mach[0], mach, polar.mach[-1]))
                opti.subject_to(points[j][2] >= 0.0)
            opti.subject_to(X[:, k + 1] == sum(D[r] * points[r] for r in range(DEGREE + 1)))
        opti.subject_to(opti.bounded(polar.alpha_deg[0], U, polar.alpha_deg[-1]))
        bank = math.radians(cfg.max_bank_deg)
        opti.subject_to(opti.bounded(-bank, M, bank))
        opti.subject_to(X[:, 0] == np.array([0.0, 0.0, lc.altitude_ft, self.v0, math.radians(lc.gamma_deg), 0.0])
                        / _SCALE)
        opti.subject_to(X[2, n] == 0.0)
        opti.subject_to(opti.bounded(0.05, tf, 5.0))
        cos_b, sin_b = ca.cos(self.bearing), ca.sin(self.bearing)
        opti.subject_to(-X[0, n] * sin_b + X[1, n] * cos_b == 0.0)  # touchdown on the bearing
        opti.minimize(-(X[0, n] * cos_b + X[1, n] * sin_b))
        opti.solver("ipopt", {"print_time": False},
                    {"print_level": 0, "sb": "yes", "tol": cfg.tolerance, "max_iter": cfg.max_iterations})
        self.X, self.Xc, self.U, self.M, self.tf = X, Xc, U, M, tf

    def cold_start(self, bearing_rad: float) -> None:
        """A straight glide at constant speed on the heading of the bearing: where the first solve starts."""
        n, gamma, v = self.cfg.nodes, math.radians(-5.0), 0.8 * self.v0
        t_f = self.lc.altitude_ft / (v * math.sin(-gamma))
        s = np.linspace(0.0, 1.0, n + 1)
        sc = np.concatenate([(k + self.tau[1:]) / n for k in range(n)])

        def states(frac: np.ndarray) -> np.ndarray:
            run = frac * v * math.cos(gamma) * t_f
            return np.vstack([run * math.cos(bearing_rad), run * math.sin(bearing_rad),
                              self.lc.altitude_ft * (1.0 - frac), np.full_like(frac, v), np.full_like(frac, gamma),
                              np.full_like(frac, bearing_rad)]) / _SCALE[:, None]

        self.opti.set_initial(self.X, states(s))
        self.opti.set_initial(self.Xc, states(sc))
        self.opti.set_initial(self.U, 2.0)
        self.opti.set_initial(self.M, 0.0)
        self.opti.set_initial(self.tf, t_f / 1000.0)

    def solve(self, bearing_deg: float, warm: dict | None) -> tuple[dict, dict]:
        """The row of one bearing, and the solution to warm-start its neighbour from."""
        b = math.radians(bearing_deg)
        self.opti.set_value(self.bearing, b)
        if warm is None:
            self.cold_start(b)
        else:
            for variable, value in warm.items():
                self.opti.set_initial(getattr(self, variable), value)
        started = time.perf_counter()
        try:
            sol = self.opti.solve()
        except RuntimeError:
            stats = self.opti.stats()
            raise OptimalControlError(
                f"IPOPT did not converge for {self.lc.name} at bearing {bearing_deg:g} deg "
                f"({stats.get('return_status', 'unknown status')} after {stats.get('iter_count', '?')} iterations); "
                "try more --nodes or a weaker wind") from None
        elapsed = time.perf_counter() - started
        X = (sol.value(self.X).T * _SCALE).T
        x_ft, y_ft = X[0, -1], X[1, -1]
        row = {"bearing_deg": bearing_deg, "range_m": math.hypot(x_ft, y_ft) * FT_TO_M, "downrange_m": x_ft * FT_TO_M,
               "crossrange_m": y_ft * FT_TO_M, "flight_time_s": sol.value(self.tf) * 1000.0,
               "final_heading_deg": X[5, -1] * RAD_TO_DEG,
               "max_bank_deg": float(np.max(np.abs(sol.value(self.M)))) * RAD_TO_DEG,
               "iterations": int(sol.stats()["iter_count"]), "solve_time_s": elapsed}
        warm = {name: sol.value(getattr(self, name)) for name in ("X", "Xc", "U", "M", "tf")}
        return row, warm


def solve(launch: str | LaunchCondition, wind: SteadyWind | None = None, polar: Polar | None = None,
          config: FootprintConfig | None = None) -> Footprint:
    """The footprint from a launch (level flight at its altitude and Mach, heading along the course).

    Raises :class:`~glider_rl.dynamics.optimal.OptimalControlError` when IPOPT fails at a bearing.
    """
    from glider_rl.dynamics.polar import load_polar

    lc, wind, cfg = get_launch(launch), wind or SteadyWind(), config or FootprintConfig()
    if cfg.bearings < 4:
        raise ValueError(f"a footprint needs at least 4 bearings, got {cfg.bearings}")
    problem = _Problem(lc, wind, polar or load_polar(), cfg)
    rows, solved = [], {}
    for bearing in bearings(cfg.bearings):
        # warm-started from the neighbour nearer the course on the same side (0 starts cold)
        step = 360.0 / cfg.bearings
        neighbour = bearing - math.copysign(step, bearing) if bearing else None
        row, solved[bearing] = problem.solve(bearing, solved.get(neighbour) if neighbour is not None else None)
        rows.append(row)
    boundary = pd.DataFrame(rows, columns=FOOTPRINT_COLUMNS).sort_values("bearing_deg", ignore_index=True)
    return Footprint(lc.name, wind.along_fps, wind.cross_fps, cfg.nodes, boundary)


def footprint(launch: str | LaunchCondition, wind: SteadyWind | None = None, polar: Polar | None = None,
              config: FootprintConfig | None = None) -> Footprint:
    """:func:`solve`, through the on-disk cache (keyed as the limit is: the polar, the launch, the wind, the config)."""
    from glider_rl.dynamics.polar import load_polar

    lc, wind, cfg = get_launch(launch), wind or SteadyWind(), config or FootprintConfig()
    polar = polar or load_polar()
    state = [lc.altitude_ft, lc.mach, lc.gamma_deg, lc.latitude_deg]
    text = json.dumps([FOOTPRINT_FORMAT, polar.key, state, asdict(wind), asdict(cfg)], sort_keys=True)
    root = cache_dir()
    folder = root / f"footprint-{hashlib.sha256(text.encode()).hexdigest()[:20]}"
    table = folder / "footprint.csv"
    if (kept := remembered(folder)) is not None:
        return kept
    if table.is_file():
        try:
            return Footprint(lc.name, wind.along_fps, wind.cross_fps, cfg.nodes, _read(table.read_text()))
        except (ValueError, OSError):
            pass  # unreadable: solved again and replaced
    found = solve(lc, wind, polar, cfg)
    text = found.boundary.to_csv(index=False)
    found = Footprint(found.launch, found.wind_along_fps, found.wind_cross_fps, found.nodes, _read(text))
    if not store_text(root, table, text):
        keep(folder, found)
    return found


def _read(text: str) -> pd.DataFrame:
    """A stored footprint.csv, or ValueError if it is not one."""
    boundary = pd.read_csv(io.StringIO(text))
    if tuple(boundary.columns) != FOOTPRINT_COLUMNS or len(boundary) < 4:
        raise ValueError(f"not a footprint (columns {list(boundary.columns)})")
    if not np.isfinite(boundary.to_numpy(dtype=float)).all():
        raise ValueError("a footprint holds values that are not finite numbers")
    return boundary
