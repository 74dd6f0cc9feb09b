"""The trimmed polar of any aircraft ``GliderSim`` loads, read from JSBSim: CL, CD and pitch-trim fin over alpha x Mach.

At each grid point (alpha, Mach) the vehicle is set in JSBSim (wings level, zero sideslip,
zero body rates, at ``reference_altitude_ft``), the symmetric fin command that zeroes the
pitch acceleration ``qdot`` is found by a secant iteration, and there

    CL = L / (qbar S),    CD = D / (qbar S)

are read from JSBSim's wind-axis forces, so the fins' drag and the tail's download are in
them. Nothing comes from the AeroSandbox generator: a user's own aircraft gets its own
polar. The same pass samples the air it flies in: JSBSim's standard-atmosphere density and
speed of sound, and its gravity less the centrifugal term of the Earth's rotation (what a
steady glide in JSBSim balances: 0.35 % of the weight at the equator).

A steady glide at altitude h and Mach M then follows from the polar alone,

    sqrt(CL^2 + CD^2) qbar S = m g_eff(h),    tan(gamma) = -CD / CL,    L/D = CL / CD,

and reproduces :func:`glider_rl.dynamics.trim.trim_glide` (alpha to 1e-5 deg at LC1 and LC2 with
the default grid). The polar is cached on disk keyed by a hash of the aircraft's XML files
and the grid, so an edited aircraft is never paired with an old polar.

The polar is a function of that key alone: it is computed on a private, freshly built sim of
the aircraft, in calm air, never on a caller's sim (one that has flown in turbulence keeps its
wind and turbulence models, and would put them in every coefficient). Before a table is
kept it is checked (:func:`check_polar`): CL and CD finite everywhere, the trim fin missing
only beyond the fins' travel at the ends of an alpha column, and the steady glides it predicts
at the named launches equal to ``glider-trim``'s.
"""

from __future__ import annotations

import hashlib
import io
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import brentq, minimize_scalar

from glider_rl.common.cache import cache_dir, keep, remembered, store
from glider_rl.common.units import EARTH_RADIUS_FT, EARTH_ROTATION_RAD_S
from glider_rl.dynamics.trim import TrimError, trim_glide
from glider_rl.sim import properties as prop
from glider_rl.sim.assets import aircraft_digest
from glider_rl.sim.envelope import Envelope
from glider_rl.sim.launch import LAUNCH_CONDITIONS, LaunchCondition
from glider_rl.sim.simulator import GliderSim, launch_ic
from glider_rl.sim.uncertainty import ModelError

POLAR_FORMAT = 2  # bump when what is stored changes: old cache files are then never read (2: computed on a private
# calm sim; format 1 files may hold a polar read on a sim that had flown in turbulence)
TRIM_CHECK_ALPHA_DEG = 1e-3  # the polar's steady glide against glider-trim at the named launches (1e-5 seen)
_FIN_PROBE = 0.2  # second secant point (normalised fin)
_FIN_TOL_RAD_S2 = 1e-10


class PolarError(ValueError):
    """No steady glide in the polar: names the altitude and Mach."""


@dataclass(frozen=True)
class PolarConfig:
    """The grid of the polar and of the atmosphere table."""

    alpha_step_deg: float = 0.25  # 4 points between the aero tables' 1-deg nodes (their nodes are on it)
    mach_step: float = 0.01  # the tables' Mach nodes (0.05 apart) are on it
    reference_altitude_ft: float = 20_000.0  # where coefficients are read; this model's do not depend on it
    atmosphere_bottom_ft: float = -2_000.0  # below sea level, so a solver's trial step stays inside
    atmosphere_top_ft: float = 60_000.0
    atmosphere_step_ft: float = 250.0
    latitude_deg: float = 0.0  # the launches' (launch.py); sets gravity and the Earth-rotation term
    envelope: Envelope = field(default_factory=Envelope)


@dataclass(frozen=True)
class GlidePoint:
    """A steady, straight, wings-level glide read from the polar."""

    altitude_ft: float
    mach: float
    alpha_deg: float
    l_over_d: float
    gamma_deg: float
    fin_norm: float
    tas_fps: float


@dataclass(frozen=True, eq=False)
class Polar:
    """CL, CD and the trim fin on an alpha x Mach grid, with the atmosphere in altitude (ft, slug, s)."""

    alpha_deg: np.ndarray  # (n_alpha,)
    mach: np.ndarray  # (n_mach,)
    cl: np.ndarray  # (n_alpha, n_mach)
    cd: np.ndarray
    fin_norm: np.ndarray  # symmetric fin command that zeroes qdot; NaN beyond the fins' travel
    altitude_ft: np.ndarray  # (n_h,)
    density_slugs_ft3: np.ndarray
    sound_speed_fps: np.ndarray
    gravity_eff_ft_s2: np.ndarray  # JSBSim's gravity less the Earth-rotation centrifugal term
    mass_slugs: float
    wing_area_sqft: float
    key: str

    def __post_init__(self) -> None:
        grid = (self.alpha_deg, self.mach)
        object.__setattr__(self, "_cl", RegularGridInterpolator(grid, self.cl))
        object.__setattr__(self, "_cd", RegularGridInterpolator(grid, self.cd))
        object.__setattr__(self, "_fin", RegularGridInterpolator(grid, self.fin_norm))

    # ------------------------------------------------------------ point queries (linear, as JSBSim's tables)
    def coefficients(self, alpha_deg: float, mach: float) -> tuple[float, float]:
        """CL, CD at a point (linear interpolation)."""
        point = (alpha_deg, mach)
        return float(self._cl(point)), float(self._cd(point))

    def fin(self, alpha_deg: float, mach: float) -> float:
        """The symmetric fin command that trims the pitching moment there."""
        return float(self._fin((alpha_deg, mach)))

    def atmosphere(self, altitude_ft: float) -> tuple[float, float, float]:
        """Density (slug/ft^3), speed of sound (ft/s) and effective gravity (ft/s^2) at an altitude."""
        h = self.altitude_ft
        return (float(np.interp(altitude_ft, h, self.density_slugs_ft3)),
                float(np.interp(altitude_ft, h, self.sound_speed_fps)),
                float(np.interp(altitude_ft, h, self.gravity_eff_ft_s2)))

    # ------------------------------------------------------------ steady glides
    def steady_glide(self, altitude_ft: float, mach: float) -> GlidePoint:
        """The steady glide at an altitude and Mach: the lowest alpha whose lift and drag carry the weight."""
        rho, a, g = self.atmosphere(altitude_ft)
        qs = 0.5 * rho * (mach * a) ** 2 * self.wing_area_sqft
        weight = self.mass_slugs * g

        def excess(alpha_deg: float) -> float:
            cl, cd = self.coefficients(alpha_deg, mach)
            return math.hypot(cl, cd) * qs - weight

        grid = np.column_stack([self.alpha_deg, np.full(len(self.alpha_deg), mach)])
        values = np.hypot(self._cl(grid), self._cd(grid)) * qs - weight
        for i in range(len(values) - 1):
            if values[i] <= 0.0 < values[i + 1] and math.isfinite(self.fin(self.alpha_deg[i + 1], mach)):
                alpha = brentq(excess, self.alpha_deg[i], self.alpha_deg[i + 1], xtol=1e-12)
                cl, cd = self.coefficients(alpha, mach)
                return GlidePoint(altitude_ft, mach, alpha, cl / cd, -math.degrees(math.atan2(cd, cl)),
                                  self.fin(alpha, mach), mach * a)
        raise PolarError(f"no steady glide in the polar at {altitude_ft:.0f} ft, Mach {mach:.3f}")

    def best_glide(self, altitude_ft: float) -> GlidePoint:
        """The steady glide of largest L/D at an altitude (the speed for best glide), Mach inside the envelope."""
        candidates = []
        for mach in self.mach:
            try:
                candidates.append(self.steady_glide(altitude_ft, float(mach)))
            except PolarError:
                continue
        if not candidates:
            raise PolarError(f"no steady glide in the polar at {altitude_ft:.0f} ft at any Mach")
        best = max(candidates, key=lambda p: p.l_over_d)
        step = float(self.mach[1] - self.mach[0])
        low, high = max(best.mach - step, self.mach[0]), min(best.mach + step, self.mach[-1])
        found = minimize_scalar(lambda m: -self._l_over_d_or_zero(altitude_ft, m), bounds=(low, high),
                                method="bounded", options={"xatol": 1e-5})
        refined = self.steady_glide(altitude_ft, float(found.x))
        return refined if refined.l_over_d >= best.l_over_d else best

    def _l_over_d_or_zero(self, altitude_ft: float, mach: float) -> float:
        try:
            return self.steady_glide(altitude_ft, mach).l_over_d
        except PolarError:
            return 0.0

    def table(self) -> dict[str, np.ndarray]:
        """Everything stored, for the cache file."""
        out = {k: v for k, v in self.__dict__.items() if isinstance(v, np.ndarray)}
        return {**out, "mass_slugs": np.array(self.mass_slugs), "wing_area_sqft": np.array(self.wing_area_sqft)}


# ---------------------------------------------------------------------------- computing it from JSBSim
def cache_key(sim: GliderSim, config: PolarConfig, model: ModelError | None = None) -> str:
    text = f"{POLAR_FORMAT}|{aircraft_digest(sim.root, sim.aircraft)}|{sim.aircraft}|{asdict(config)}"
    if model is not None and not model.nominal:  # the nominal aircraft keeps the key it always had
        text += f"|{sorted(model.as_dict().items())}"
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _probe(sim: GliderSim, ic: dict[str, float], fin: float) -> float:
    sim.initialise(ic, (fin, fin))
    return sim.get(prop.QDOT_RAD_SEC2)


def _trim_point(sim: GliderSim, ic: dict[str, float]) -> tuple[float, float, float]:
    """(fin, CL, CD) with the fin that zeroes qdot (secant iteration); fin NaN beyond +-1."""
    f0, f1 = 0.0, _FIN_PROBE
    q0, q1 = _probe(sim, ic, f0), _probe(sim, ic, f1)
    for _ in range(8):
        if q1 == q0:
            break
        f0, f1, q0 = f1, f1 - q1 * (f1 - f0) / (q1 - q0), q1
        q1 = _probe(sim, ic, f1)
        if abs(q1) < _FIN_TOL_RAD_S2:
            break
    qbar_s = sim.get(prop.QBAR_PSF) * sim.get(prop.WING_AREA_SQFT)
    fin = f1 if abs(f1) <= 1.0 and abs(q1) < 1e3 * _FIN_TOL_RAD_S2 else math.nan
    return fin, sim.get(prop.LIFT_LBS) / qbar_s, sim.get(prop.DRAG_LBS) / qbar_s


def compute_polar(sim: GliderSim, config: PolarConfig | None = None) -> Polar:
    """Sweep the grid in JSBSim (about 2 s for the default grid) on ``sim`` as it is; leaves it at the last point.

    :func:`load_polar` calls it on a fresh sim: on one that has flown, the result carries its wind.
    """
    cfg = config or PolarConfig()
    env = cfg.envelope
    alphas = np.round(np.arange(env.alpha_deg[0], env.alpha_deg[1] + 1e-9, cfg.alpha_step_deg), 9)
    machs = np.round(np.arange(env.mach[0], env.mach[1] + 1e-9, cfg.mach_step), 9)
    fin, cl, cd = (np.empty((len(alphas), len(machs))) for _ in range(3))
    for i, alpha in enumerate(alphas):
        for j, mach in enumerate(machs):
            lc = LaunchCondition("polar", cfg.reference_altitude_ft, float(mach), float(alpha),
                                 latitude_deg=cfg.latitude_deg)
            fin[i, j], cl[i, j], cd[i, j] = _trim_point(sim, launch_ic(lc))
    heights = np.arange(cfg.atmosphere_bottom_ft, cfg.atmosphere_top_ft + 1e-9, cfg.atmosphere_step_ft)
    air = np.array([_air(sim, float(h), cfg.latitude_deg) for h in heights])
    return Polar(alphas, machs, cl, cd, fin, heights, air[:, 0], air[:, 1], air[:, 2],
                 sim.get(prop.MASS_SLUGS), sim.get(prop.WING_AREA_SQFT), cache_key(sim, cfg, sim.model))


def _air(sim: GliderSim, altitude_ft: float, latitude_deg: float) -> tuple[float, float, float]:
    sim.initialise(launch_ic(LaunchCondition("air", altitude_ft, 0.5, 0.0, latitude_deg=latitude_deg)))
    radius = EARTH_RADIUS_FT + altitude_ft
    centrifugal = EARTH_ROTATION_RAD_S**2 * radius * math.cos(math.radians(latitude_deg)) ** 2
    return (sim.get(prop.DENSITY_SLUGS_FT3), sim.get(prop.SOUND_SPEED_FPS),
            sim.get(prop.GRAVITY_FT_SEC2) - centrifugal)


def check_polar(polar: Polar, sim: GliderSim) -> Polar:
    """The polar itself, if it can be trusted; else :class:`PolarError` naming the first bad grid point.

    CL and CD must be finite everywhere. The trim fin is NaN only beyond the fins' travel, which
    lies at the ends of an alpha column: a NaN between two trimmed alphas is a failed trim. At
    each named launch that ``glider-trim`` trims on ``sim`` (a fresh, calm sim of the aircraft),
    the polar's steady glide has its alpha to ``TRIM_CHECK_ALPHA_DEG``.
    """
    for name, table in (("CL", polar.cl), ("CD", polar.cd)):
        bad = np.argwhere(~np.isfinite(table))
        if len(bad):
            raise PolarError(f"the polar's {name} is not finite at {_grid_point(polar, *bad[0])}")
    trimmed = np.isfinite(polar.fin_norm)
    for j in range(len(polar.mach)):
        rows = np.flatnonzero(trimmed[:, j])
        holes = np.setdiff1d(np.arange(rows[0], rows[-1] + 1), rows) if len(rows) else []
        if len(holes):
            raise PolarError(f"the polar has no trim fin at {_grid_point(polar, holes[0], j)}, between trimmed "
                             "alphas (a failed trim, not the fins' travel)")
    for launch in LAUNCH_CONDITIONS.values():
        try:
            trim = trim_glide(sim, launch)
        except TrimError:
            continue  # outside this aircraft's steady glides: nothing to compare
        glide = polar.steady_glide(trim.altitude_ft, trim.mach)
        if abs(glide.alpha_deg - trim.alpha_deg) > TRIM_CHECK_ALPHA_DEG:
            raise PolarError(f"the polar's steady glide at {launch.name} ({trim.altitude_ft:.0f} ft, Mach "
                             f"{trim.mach:.3f}) has alpha {glide.alpha_deg:.5f} deg, glider-trim "
                             f"{trim.alpha_deg:.5f} deg")
    return polar


def _grid_point(polar: Polar, i: int, j: int) -> str:
    return f"alpha {polar.alpha_deg[i]:g} deg, Mach {polar.mach[j]:g}"


def load_polar(sim: GliderSim | None = None, config: PolarConfig | None = None, cache: Path | None = None,
               model: ModelError | None = None) -> Polar:
    """The polar of ``sim``'s aircraft (its root and name; its state is never read) as ``model`` makes it (default:
    the nominal aircraft; ``glider_rl.sim.uncertainty``) from the cache, computed on a private calm sim, checked and
    stored there when missing, stale or unreadable."""
    sim, cfg = sim or GliderSim(), config or PolarConfig()
    key = cache_key(sim, cfg, model)
    root = cache or cache_dir()
    path = root / f"polar-{sim.aircraft}-{key}.npz"
    if (kept := remembered(path)) is not None:
        return kept
    if path.is_file():
        try:
            with np.load(path) as data:
                stored = {k: data[k] for k in data.files}
            return Polar(**{k: v for k, v in stored.items() if k not in ("mass_slugs", "wing_area_sqft")},
                         mass_slugs=float(stored["mass_slugs"]), wing_area_sqft=float(stored["wing_area_sqft"]),
                         key=key)
        except (OSError, ValueError, KeyError, TypeError):
            pass  # an unreadable cache file is recomputed and replaced
    private = GliderSim(sim.root, sim.aircraft, model=model)
    polar = check_polar(compute_polar(private, cfg), GliderSim(sim.root, sim.aircraft, model=model))

    def save(f) -> None:
        buffer = io.BytesIO()
        np.savez(buffer, **polar.table())
        f.write(buffer.getvalue())

    if not store(root, path, save):
        keep(path, polar)
    return polar
