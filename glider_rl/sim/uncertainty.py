"""What the aircraft really is, drawn per episode: aerodynamic model error, mass properties, actuators, a failing fin.

The controllers are designed on the nominal aircraft; an episode may fly another one. A
:class:`ModelError` is one such aircraft: JSBSim properties of ``vtail_glider.xml`` set after
each load (all at their nominal value for ``ModelError()``, which sets nothing, so the nominal
aircraft is the shipped one bit for bit):

* scale factors on the generated aerodynamics (``uncertainty/*``, AERO.md "Uncertainty"):
  lift, drag, the static pitching moment, the damping derivatives, each fin's effectiveness;
* mass, inertia and cg through seven pointmasses of weight 0 in the file: the mass at the cg,
  the cg by an unequal pair along X, the inertia by pairs along X, Y and Z (their mass taken
  back at the cg);
* the fin actuators' lag and rate limit and a fin bias (``fcs/fin-*``, ``fcs/*-bias-rad``).

A :class:`FinFailure` is one fin losing part of its effectiveness mid-glide (``severe``).

:data:`LEVELS` names the ladder ``none``, ``light``, ``moderate`` and ``severe``. ``moderate``'s
aerodynamic spreads are FW-JSBGym's (``randomize_fdm``: coefficients N(mu, 0.1|mu|) clipped to
+-20 %, damping N(mu, 0.2|mu|) clipped to +-50 %); ``light`` halves them, ``severe`` has 1.5 times
them and a failing fin, as Dally and van Kampen's (2022) failure cases (aileron effectiveness
-70 %). :func:`draw` takes the same standard normals and uniforms from an episode's seed at
every level (common random numbers: ``severe`` is ``moderate``'s aircraft, further off), and
nothing from the env's own generator, so the launch dispersions and the turbulence of a seed
stay as they were.

A level's part, ``LEVEL-PART`` (e.g. ``moderate-actuators``; :data:`PARTS`), keeps only that part's
spreads at that level and zeroes the rest, on the same numbers: flown beside the whole level, the
parts say which of what a controller does not know costs it what.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from glider_rl.sim import properties as prop

PAIR_ARM_IN = 120.0  # the inertia pointmasses' distance from the cg (vtail_glider.xml)
_AERO = (("cl_scale", prop.CL_SCALE), ("cd_scale", prop.CD_SCALE), ("cm_scale", prop.CM_SCALE),
         ("damping_scale", prop.DAMPING_SCALE), ("rcf_effectiveness", prop.RCF_EFFECTIVENESS),
         ("lcf_effectiveness", prop.LCF_EFFECTIVENESS))
EFFECTIVENESS = {"rcf": prop.RCF_EFFECTIVENESS, "lcf": prop.LCF_EFFECTIVENESS}


class UncertaintyError(ValueError):
    """An unknown level name or a factor out of its range."""


@dataclass(frozen=True)
class ModelError:
    """One aircraft: factors on the nominal one (1 and 0 are nominal)."""

    cl_scale: float = 1.0  # lift at neutral fins, CL(alpha, M)
    cd_scale: float = 1.0  # every drag term
    cm_scale: float = 1.0  # static pitching moment Cm(alpha, M)
    damping_scale: float = 1.0  # CLq, Cmq, CYp, CYr, Clp, Clr, Cnp, Cnr
    rcf_effectiveness: float = 1.0  # every force and moment of the right fin
    lcf_effectiveness: float = 1.0
    mass_scale: float = 1.0  # the weight (Table 1's 600 kg), added or taken at the cg
    inertia_scale: float = 1.0  # Ixx, Iyy and Izz about the cg
    cg_shift_in: float = 0.0  # the cg along X, positive aft (Table 1's 3.78 ft)
    fin_lag_scale: float = 1.0  # the actuators' time constant (nominal 0.02 s)
    fin_rate_scale: float = 1.0  # their rate limit (nominal 200 deg/s)
    rcf_bias_deg: float = 0.0  # a fin's zero offset (rigging)
    lcf_bias_deg: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            positive = f.name.endswith("_scale") or f.name.endswith("effectiveness")
            if not math.isfinite(value) or (positive and value <= 0.0):
                raise UncertaintyError(f"ModelError.{f.name} must be a {'positive' if positive else 'finite'} "
                                       f"number, got {value}")

    @property
    def nominal(self) -> bool:
        return self == ModelError()

    def as_dict(self) -> dict[str, float]:
        return asdict(self)

    def apply(self, sim) -> None:
        """Set the aircraft of ``sim`` (a freshly loaded ``GliderSim``) to this one; the nominal one sets nothing."""
        if self.nominal:
            return
        for name, prop_name in _AERO:
            sim.set(prop_name, getattr(self, name))
        sim.set(prop.FIN_LAG_PER_SEC, sim.get(prop.FIN_LAG_PER_SEC) / self.fin_lag_scale)
        sim.set(prop.FIN_RATE_LIMIT_RAD_SEC, sim.get(prop.FIN_RATE_LIMIT_RAD_SEC) * self.fin_rate_scale)
        sim.set(prop.RCF_BIAS_RAD, math.radians(self.rcf_bias_deg))
        sim.set(prop.LCF_BIAS_RAD, math.radians(self.lcf_bias_deg))
        for index, weight in enumerate(self.pointmass_weights_lbs(sim)):
            sim.set(prop.POINTMASS_WEIGHT_FMT.format(index), weight)

    def pointmass_weights_lbs(self, sim) -> list[float]:
        """The seven pointmasses (ballast, x-fore, x-aft, y-left, y-right, z-up, z-down) of this aircraft.

        A pair of total weight ``2w`` at ``+-d`` adds ``2 w d^2`` (slug ft^2) to the two axes across it,
        so pairs along X, Y, Z adding A, B, C give ``dIxx = B + C``, ``dIyy = A + C``, ``dIzz = A + B``.
        The X pair's imbalance ``s`` moves the cg by ``2 s d / W``; the ballast at the cg makes the total
        weight ``mass_scale W``.
        """
        sim.fdm.run_ic()  # JSBSim computes the inertia in its first run (zero after a load)
        weight = sim.get(prop.EMPTY_WEIGHT_LBS)
        slug_per_lb = sim.get(prop.MASS_SLUGS) / sim.get(prop.WEIGHT_LBS)
        d_ft = PAIR_ARM_IN / 12.0
        dixx, diyy, dizz = ((self.inertia_scale - 1.0) * sim.get(name)
                            for name in (prop.IXX_SLUGS_FT2, prop.IYY_SLUGS_FT2, prop.IZZ_SLUGS_FT2))
        pair = [(diyy + dizz - dixx) / 2.0, (dixx + dizz - diyy) / 2.0, (dixx + diyy - dizz) / 2.0]
        side = [p / (2.0 * d_ft**2) / slug_per_lb for p in pair]  # lbs on each side of X, Y, Z
        total = self.mass_scale * weight
        imbalance = total * self.cg_shift_in / (2.0 * PAIR_ARM_IN)
        ballast = total - weight - 2.0 * sum(side)
        return [ballast, side[0] - imbalance, side[0] + imbalance, side[1], side[1], side[2], side[2]]


@dataclass(frozen=True)
class FinFailure:
    """One fin's effectiveness falls to ``fraction`` of its value at ``time_s`` (and stays there)."""

    fin: str  # "rcf" or "lcf"
    fraction: float
    time_s: float

    def __post_init__(self) -> None:
        if self.fin not in EFFECTIVENESS:
            raise UncertaintyError(f"FinFailure.fin must be 'rcf' or 'lcf', got {self.fin!r}")
        if not 0.0 <= self.fraction <= 1.0:
            raise UncertaintyError(f"FinFailure.fraction must be in [0, 1], got {self.fraction}")

    def apply(self, sim, model: ModelError) -> None:
        sim.set(EFFECTIVENESS[self.fin], getattr(model, f"{self.fin}_effectiveness") * self.fraction)


@dataclass(frozen=True)
class Level:
    """The spreads of one level: one-sigma fractions (clipped at ``clip`` sigma) and uniform ranges."""

    name: str
    aero_sd: float = 0.0  # lift, drag, static pitch, fin effectiveness
    damping_sd: float = 0.0
    mass_sd: float = 0.0
    inertia_sd: float = 0.0
    cg_sd_in: float = 0.0
    lag_growth: float = 0.0  # the time constant times U(1, 1 + lag_growth)
    rate_loss: float = 0.0  # the rate limit times U(1 - rate_loss, 1)
    fin_bias_sd_deg: float = 0.0
    sensor_scale: float = 0.0  # times the sensor class's figures (glider_rl.envs.sensors)
    fin_failure: tuple[float, float] | None = None  # the failing fin keeps U(low, high) of its effectiveness
    failure_window_s: tuple[float, float] = (60.0, 240.0)  # when it fails, U(start, end)
    clip: float = 2.0  # FW-JSBGym clips at 2 sigma (+-20 % for a 10 % sigma)


LEVELS: dict[str, Level] = {
    "none": Level("none"),
    "light": Level("light", aero_sd=0.05, damping_sd=0.10, mass_sd=0.03, inertia_sd=0.05, cg_sd_in=0.1,
                   lag_growth=0.5, rate_loss=0.2, fin_bias_sd_deg=0.1, sensor_scale=0.5),
    "moderate": Level("moderate", aero_sd=0.10, damping_sd=0.20, mass_sd=0.05, inertia_sd=0.10, cg_sd_in=0.25,
                      lag_growth=1.0, rate_loss=0.4, fin_bias_sd_deg=0.25, sensor_scale=1.0),
    "severe": Level("severe", aero_sd=0.15, damping_sd=0.30, mass_sd=0.10, inertia_sd=0.20, cg_sd_in=0.5,
                    lag_growth=3.0, rate_loss=0.6, fin_bias_sd_deg=0.5, sensor_scale=2.0, fin_failure=(0.3, 0.7)),
}


# the spreads of each part of a level (LEVEL-PART): what it keeps, the rest zeroed
_AERO_PART, _MASS_PART = ("aero_sd", "damping_sd"), ("mass_sd", "inertia_sd", "cg_sd_in")
_ACTUATOR_PART = ("lag_growth", "rate_loss", "fin_bias_sd_deg", "fin_failure")
PARTS: dict[str, tuple[str, ...]] = {
    "aero": _AERO_PART,
    "mass": _MASS_PART,
    "actuators": _ACTUATOR_PART,
    "aircraft": _AERO_PART + _MASS_PART + _ACTUATOR_PART,
    "sensors": ("sensor_scale",),
}
_SPREADS = PARTS["aircraft"] + PARTS["sensors"]


def get_level(level: str | Level) -> Level:
    """A level by name: one of :data:`LEVELS`, or ``LEVEL-PART`` (that level's :data:`PARTS` entry only)."""
    if isinstance(level, Level):
        return level
    if level in LEVELS:
        return LEVELS[level]
    base, _, part = level.rpartition("-")
    if base not in LEVELS or part not in PARTS:
        raise UncertaintyError(f"unknown uncertainty level {level!r}; valid: {', '.join(LEVELS)}, or LEVEL-PART "
                               f"with PART one of {', '.join(PARTS)} (e.g. moderate-sensors)")
    zeroed = {name: None if name == "fin_failure" else 0.0 for name in _SPREADS if name not in PARTS[part]}
    return replace(LEVELS[base], name=level, **zeroed)


def level_rank(level: str) -> tuple[int, int]:
    """Where a level sorts in a table: by its base level's place in the ladder, each whole level before its parts."""
    base, _, part = (level, "", "") if level in LEVELS else level.rpartition("-")
    return list(LEVELS).index(base), list(PARTS).index(part) + 1 if part else 0


@dataclass(frozen=True)
class Draw:
    """An episode's uncertainty: the aircraft, a failing fin (or none), and the sensors' scale and seed."""

    level: str
    model: ModelError
    failure: FinFailure | None
    sensor_scale: float
    sensor_seed: int

    def columns(self) -> dict[str, float | str]:
        """The drawn factors as ``summary.csv`` columns (``failed_fin`` empty, fraction 1 without a failure)."""
        f = self.failure
        return {**self.model.as_dict(), "failed_fin": f.fin if f else "", "failed_fraction": f.fraction if f else 1.0,
                "failure_time_s": f.time_s if f else math.nan}


def draw(level: str | Level, seed: int) -> Draw:
    """The uncertainty of the episode with JSBSim seed ``seed``, at ``level`` (the same numbers at every level)."""
    lvl = get_level(level)
    rng = np.random.default_rng([seed, 24])  # a stream of its own (24: the issue that asked for it)
    z = rng.standard_normal(11)
    u = rng.uniform(size=5)

    def spread(sd: float, zi: float) -> float:
        return sd * float(np.clip(zi, -lvl.clip, lvl.clip)) + 0.0  # + 0.0: no -0.0 in a table

    def factor(sd: float, zi: float) -> float:
        return 1.0 + spread(sd, zi)

    model = ModelError(
        cl_scale=factor(lvl.aero_sd, z[0]), cd_scale=factor(lvl.aero_sd, z[1]), cm_scale=factor(lvl.aero_sd, z[2]),
        damping_scale=factor(lvl.damping_sd, z[3]), rcf_effectiveness=factor(lvl.aero_sd, z[4]),
        lcf_effectiveness=factor(lvl.aero_sd, z[5]), mass_scale=factor(lvl.mass_sd, z[6]),
        inertia_scale=factor(lvl.inertia_sd, z[7]),
        cg_shift_in=spread(lvl.cg_sd_in, z[8]),
        fin_lag_scale=1.0 + lvl.lag_growth * float(u[0]), fin_rate_scale=1.0 - lvl.rate_loss * float(u[1]),
        rcf_bias_deg=spread(lvl.fin_bias_sd_deg, z[9]), lcf_bias_deg=spread(lvl.fin_bias_sd_deg, z[10]),
    )
    failure = None
    if lvl.fin_failure is not None:
        low, high = lvl.fin_failure
        start, end = lvl.failure_window_s
        failure = FinFailure("rcf" if u[2] < 0.5 else "lcf", low + (high - low) * float(u[3]),
                             start + (end - start) * float(u[4]))
    sensor_seed = int(rng.integers(0, 2**31 - 1))
    return Draw(lvl.name, model, failure, lvl.sensor_scale, sensor_seed)
