"""Tacview ACMI export of a trajectory CSV: watch a glide in Tacview (or any ACMI reader).

ACMI 2.2 text format (https://www.tacview.net/documentation/acmi/): a header, the global
object ``0`` (reference time and position), then one ``#<seconds>`` frame per trajectory row
with the glider's transform ``T=lon|lat|alt|roll|pitch|yaw`` (degrees, metres above sea level;
longitude and latitude relative to the reference point) and its AOA, AOS, Mach and TAS.

The CSV holds north and east feet of the launch point; they become latitude and longitude
with the WGS84 radii at the launch latitude, as ``GliderSim`` measures them. As the spec has it,
``Name`` is the aircraft type (Tacview finds its 3-D model by it) and ``Pilot`` who flies it: the
controller. Each controller of a comparison gets its own object id and ``Color``, so files
loaded together tell them apart.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from glider_rl.common.records import write_text
from glider_rl.common.units import FT_TO_M, RAD_TO_DEG, ft_per_rad
from glider_rl.sim.assets import AIRCRAFT_NAME
from glider_rl.sim.launch import LaunchCondition

REFERENCE_TIME = "2022-04-25T00:00:00Z"  # Din et al.'s publication month; ACMI needs an absolute start
COLORS = ("Blue", "Red", "Green", "Orange", "Violet", "Cyan", "Yellow")  # ACMI's named colours, in turn
NEEDED = ("t_s", "north_ft", "east_ft", "h_ft", "phi_deg", "theta_deg", "psi_deg")


class ReplayError(ValueError):
    """A CSV that is not a glider-rl trajectory."""


def to_acmi(trajectory: pd.DataFrame, launch: LaunchCondition, pilot: str = "glider-rl", title: str = "glider-rl",
            aircraft: str = AIRCRAFT_NAME, index: int = 0) -> str:
    """The ACMI text of one trajectory flown from ``launch`` (whose latitude and longitude place it) by ``pilot``;
    ``index`` (the controller's place in a comparison) picks the object id (``index + 1``) and the colour."""
    missing = [c for c in NEEDED if c not in trajectory.columns]
    if missing:
        raise ReplayError(f"not a glider-rl trajectory: columns {', '.join(missing)} missing")
    for column in (*NEEDED, "alpha_deg", "beta_deg", "mach"):
        if column in trajectory.columns and not pd.api.types.is_numeric_dtype(trajectory[column]):
            row = int(pd.to_numeric(trajectory[column], errors="coerce").isna().to_numpy().argmax())
            raise ReplayError(f"not a glider-rl trajectory: column {column} holds {trajectory[column].iloc[row]!r} "
                              f"(row {row + 1}), not a number")
    lat0, lon0 = launch.latitude_deg, launch.longitude_deg
    north_per_rad, east_per_rad = ft_per_rad(math.radians(lat0))
    lines = ["FileType=text/acmi/tacview", "FileVersion=2.2",
             f"0,ReferenceTime={REFERENCE_TIME},ReferenceLongitude={lon0:.7f},ReferenceLatitude={lat0:.7f},"
             f"Title={_escape(title)},DataSource=glider-rl (JSBSim)"]
    extra = [(c, key, scale) for c, key, scale in (("alpha_deg", "AOA", 1.0), ("beta_deg", "AOS", 1.0),
                                                   ("mach", "Mach", 1.0)) if c in trajectory.columns]
    first = True
    for row in trajectory.itertuples(index=False):
        d_lat = row.north_ft / north_per_rad * RAD_TO_DEG
        d_lon = row.east_ft / east_per_rad * RAD_TO_DEG
        fields = [f"{index + 1:x}", f"T={d_lon:.8f}|{d_lat:.8f}|{row.h_ft * FT_TO_M:.2f}|{row.phi_deg:.3f}|"
                             f"{row.theta_deg:.3f}|{row.psi_deg:.3f}"]
        if first:
            fields += [f"Name={_escape(aircraft)}", "Type=Air+FixedWing", f"Pilot={_escape(pilot)}",
                       f"Color={COLORS[index % len(COLORS)]}"]
            first = False
        fields += [f"{key}={getattr(row, c) * scale:.4f}" for c, key, scale in extra if math.isfinite(getattr(row, c))]
        lines += [f"#{row.t_s:.3f}", ",".join(fields)]
    return "\n".join(lines) + "\n"


def write_acmi(csv: Path, launch: LaunchCondition, out: Path | None = None, pilot: str | None = None,
               index: int = 0) -> Path:
    """``<csv stem>.acmi`` beside the CSV (or at ``out``), written atomically; the pilot is the CSV's stem unless
    named."""
    try:
        trajectory = pd.read_csv(csv)
    except (OSError, ValueError, pd.errors.ParserError) as error:
        raise ReplayError(f"cannot read {csv}: {error}") from None
    target = out if out is not None else Path(csv).with_suffix(".acmi")
    text = to_acmi(trajectory, launch, pilot or Path(csv).stem, title=Path(csv).stem, index=index)
    try:
        write_text(target, text)
    except OSError as error:
        raise ReplayError(f"cannot write {target}: {error.strerror or error}") from None
    return target


def _escape(text: str) -> str:
    return text.replace(",", "\\,")
