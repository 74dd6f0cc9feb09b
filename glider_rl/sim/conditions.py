"""Environment conditions: calm air, steady wind, JSBSim's Milspec turbulence and cosine gust.

Everything is set through JSBSim's own atmosphere properties (``FGWinds``); nothing here
makes noise of its own. Directions are given relative to the course (the launch heading),
so "a crosswind from the right" means the same thing whatever the course is. Turbulence is
random inside JSBSim; the env seeds it through ``simulation/randomseed`` from its
``np_random``, so one env seed gives one turbulence history, bit for bit.

Names combine with ``+``: ``"wind+turbulence"``, ``"turbulence+gusts"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from glider_rl.common.units import KT_TO_FPS
from glider_rl.sim import properties as prop
from glider_rl.sim.simulator import GliderSim


class UnknownConditionError(ValueError):
    """A condition name that is not one of the presets."""


@dataclass(frozen=True)
class Wind:
    """Steady, uniform wind. ``from_deg`` is where it blows from, relative to the course.

    With ``max_speed_fps`` set, each episode draws its own steady wind from the env's seed:
    the speed uniform in [0, max_speed_fps], the direction uniform over the compass
    (``speed_fps`` and ``from_deg`` are then unused); ``info`` and ``glider-compare`` report it.
    """

    speed_fps: float = 20.0 * KT_TO_FPS  # a 20 kt crosswind (10.3 m/s): a choice, see AERO.md
    from_deg: float = 90.0  # from the right of the course
    max_speed_fps: float | None = None  # None: this wind; a number: drawn per episode (random-wind: 30 kt)

    def drawn(self, rng: np.random.Generator) -> Wind:
        """The wind of one episode: itself, or a draw when it is random."""
        if self.max_speed_fps is None:
            return self
        speed, direction = rng.uniform(0.0, self.max_speed_fps), rng.uniform(0.0, 360.0)
        return Wind(float(speed), float(direction))


@dataclass(frozen=True)
class Turbulence:
    """JSBSim's MIL-F-8785C Dryden turbulence (``turb-type`` 3 Milspec, 4 Tustin).

    ``severity`` is JSBSim's probability-of-exceedance index for the high-altitude intensity
    (3: light, 1e-2; 4: moderate, 1e-3; 6: severe, 1e-5); ``w20_fps`` is the wind speed at
    20 ft that sets the low-altitude intensity (MIL-F-8785C: 15/30/45 kt light/moderate/severe).
    ``GliderSim.step`` holds it off below ``simulator.TURBULENCE_FLOOR_FT``, where JSBSim's Milspec
    roll gust diverges.
    """

    severity: int = 4  # moderate (MIL-F-8785C, probability of exceedance 1e-3)
    w20_fps: float = 30.0 * KT_TO_FPS  # moderate
    model: int = 3  # 3 Milspec, 4 Tustin


@dataclass(frozen=True)
class Gust:
    """JSBSim's "1 - cos" gust in the local frame, started at ``start_s`` of flight time."""

    start_s: float = 60.0
    magnitude_fps: float = 30.0
    startup_s: float = 2.0
    steady_s: float = 4.0
    end_s: float = 2.0
    from_deg: float = 90.0  # horizontal direction it blows from, relative to the course
    down_fraction: float = 0.0  # vertical component (positive down) relative to horizontal


@dataclass(frozen=True)
class Conditions:
    """One atmosphere: any of a steady wind, turbulence and a gust (``None`` = absent)."""

    name: str = "calm"
    wind: Wind | None = None
    turbulence: Turbulence | None = None
    gust: Gust | None = None

    def drawn(self, rng: np.random.Generator) -> Conditions:
        """The conditions of one episode (a random wind drawn; everything else as it is)."""
        if self.wind is None or self.wind.max_speed_fps is None:
            return self
        return replace(self, wind=self.wind.drawn(rng))

    def set_turbulence(self, sim: GliderSim) -> None:
        """Select JSBSim's turbulence model; after ``GliderSim.reset_models``, which rebuilds and seeds JSBSim."""
        turb = self.turbulence
        sim.set(prop.TURB_TYPE, turb.model if turb else 0)
        sim.set(prop.TURB_SEVERITY, turb.severity if turb else 0)
        sim.set(prop.TURB_W20_FPS, turb.w20_fps if turb else 0.0)

    def set_wind(self, sim: GliderSim, course_rad: float) -> None:
        """Write the steady wind into JSBSim; after ``run_ic``, which zeroes it.

        The vehicle starts pointing along the course at its launch speed over the ground, and
        the wind acts from the first frame (a crosswind shows at once as sideslip and drift).
        Setting it through JSBSim's ``ic/vw-*`` instead makes the launch depend on the
        previous flight.
        """
        north, east = _toward(self.wind.speed_fps, self.wind.from_deg, course_rad) if self.wind else (0.0, 0.0)
        sim.set(prop.WIND_NORTH_FPS, north)
        sim.set(prop.WIND_EAST_FPS, east)

    def start_gust(self, sim: GliderSim, course_rad: float) -> None:
        """Trigger the cosine gust now (the env calls this at ``gust.start_s``)."""
        gust = self.gust
        if gust is None:
            return
        north, east = _toward(1.0, gust.from_deg, course_rad)
        for name, value in ((prop.GUST_STARTUP_SEC, gust.startup_s), (prop.GUST_STEADY_SEC, gust.steady_s),
                            (prop.GUST_END_SEC, gust.end_s), (prop.GUST_MAGNITUDE_FPS, gust.magnitude_fps),
                            (prop.GUST_FRAME, 3), (prop.GUST_X_FPS, north), (prop.GUST_Y_FPS, east),
                            (prop.GUST_Z_FPS, gust.down_fraction), (prop.GUST_START, 1)):
            sim.set(name, value)


def _toward(speed: float, from_deg: float, course_rad: float) -> tuple[float, float]:
    """North and east components of air moving *from* ``from_deg`` off the course."""
    toward = course_rad + math.radians(from_deg) + math.pi
    return speed * math.cos(toward), speed * math.sin(toward)


PRESETS: dict[str, Conditions] = {
    "calm": Conditions("calm"),
    "wind": Conditions("wind", wind=Wind()),
    "random-wind": Conditions("random-wind", wind=Wind(max_speed_fps=30.0 * KT_TO_FPS)),  # 0-30 kt, any direction
    "turbulence": Conditions("turbulence", turbulence=Turbulence()),
    "gusts": Conditions("gusts", gust=Gust()),
}


def get_conditions(name: str | Conditions) -> Conditions:
    """A preset or a ``+``-combination of presets by name, or the conditions themselves."""
    if isinstance(name, Conditions):
        return name
    parts = [p.strip().lower() for p in str(name).split("+")]
    unknown = [p for p in parts if p not in PRESETS]
    if unknown:
        valid = ", ".join(PRESETS)
        raise UnknownConditionError(f"unknown condition {unknown[0]!r} in {name!r}; valid: {valid} (combine with +)")
    fields: dict = {}
    for part in parts:
        preset = PRESETS[part]
        fields.update({k: getattr(preset, k) for k in ("wind", "turbulence", "gust") if getattr(preset, k)})
    return Conditions("+".join(parts), **fields)
