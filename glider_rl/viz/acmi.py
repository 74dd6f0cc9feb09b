"""Tacview ACMI export of a trajectory CSV: watch a glide in Tacview (or any ACMI reader).

ACMI 2.2 text format (https://www.tacview.net/documentation/acmi/): a header, the global
object ``0`` (reference time and position), then one ``#<seconds>`` frame per trajectory row
with the glider's transform ``T=lon|lat|alt|roll|pitch|yaw`` (degrees, metres above sea level;
longitude and latitude relative to the reference point) and its AOA, AOS, Mach and TAS.

The CSV holds north and east feet of the launch point; they become latitude and longitude
with the WGS84 radii at the launch latitude, as ``GliderSim`` measures them. As the spec has it,
``Name`` is the aircraft type (Tacview finds its 3-D model by it) and ``Pilot`` who flies it: the
controller. Each controller of a comparison gets its own object id and ``Color``, so files
loaded together tell them apart. A glide to a point (``glider-compare --task target``) adds its
aim point on the ground as a static waypoint object (id ``AIM_ID``, ``Name=aim point``).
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
# ACMI's named colours in the order of the figures' (matplotlib's tab10: blue, orange, green, red, purple, ...)
COLORS = ("Blue", "Orange", "Green", "Red", "Violet", "Grey", "Yellow", "Cyan")
NEEDED = ("t_s", "north_ft", "east_ft", "h_ft", "phi_deg", "theta_deg", "psi_deg")
AIM_ID = "100"  # hexadecimal, as ACMI ids are: above any controller's (index + 1)


class ReplayError(ValueError):
    """A CSV that is not a glider-rl trajectory."""


def to_acmi(trajectory: pd.DataFrame, launch: LaunchCondition, pilot: str = "glider-rl", title: str = "glider-rl",
            aircraft: str = AIRCRAFT_NAME, index: int = 0, aim_ne_ft: tuple[float, float] | None = None) -> str:
    """The ACMI text of one trajectory flown from ``launch`` (whose latitude and longitude place it) by ``pilot``;
    ``index`` (the controller's place in a comparison) picks the object id (``index + 1``) and the colour;
    ``aim_ne_ft``, the aim point's ft north and east of the launch point, adds it on the ground."""
    return cell_acmi({pilot: trajectory}, launch, title, aircraft, indices={pilot: index}, aim_ne_ft=aim_ne_ft)


def cell_acmi(trajectories: dict[str, pd.DataFrame], launch: LaunchCondition, title: str = "glider-rl",
              aircraft: str = AIRCRAFT_NAME, indices: dict[str, int] | None = None,
              aim_ne_ft: tuple[float, float] | None = None) -> str:
    """One ACMI file with every controller's glide of a cell as its own object, the frames merged by time, so
    Tacview replays them side by side. ``indices`` (default: their order) pick each one's id and colour;
    ``aim_ne_ft`` (ft north and east of the launch point) places the cell's aim point on the ground."""
    for trajectory in trajectories.values():
        _check(trajectory)
    lat0, lon0 = launch.latitude_deg, launch.longitude_deg
    lines = ["FileType=text/acmi/tacview", "FileVersion=2.2",
             f"0,ReferenceTime={REFERENCE_TIME},ReferenceLongitude={lon0:.7f},ReferenceLatitude={lat0:.7f},"
             f"Title={_escape(title)},DataSource=glider-rl (JSBSim)"]
    frames: dict[str, list[str]] = {}
    for order, (pilot, trajectory) in enumerate(trajectories.items()):
        index = indices[pilot] if indices is not None else order
        header = [f"Name={_escape(aircraft)}", "Type=Air+FixedWing", f"Pilot={_escape(pilot)}",
                  f"Color={COLORS[index % len(COLORS)]}"]
        for i, (time_s, fields) in enumerate(_object_lines(trajectory, launch)):
            frames.setdefault(f"{time_s:.3f}", []).append(",".join([f"{index + 1:x}", *fields[:1],
                                                                   *(header if i == 0 else []), *fields[1:]]))
    if aim_ne_ft is not None and frames:
        d_lon, d_lat = _lon_lat(*aim_ne_ft, ft_per_rad(math.radians(launch.latitude_deg)))
        frames[min(frames, key=float)].append(f"{AIM_ID},T={d_lon:.8f}|{d_lat:.8f}|0.00,Name=aim point,"
                                              "Type=Navaid+Static+Waypoint,Color=Red")
    for time_s in sorted(frames, key=float):
        lines += [f"#{time_s}", *frames[time_s]]
    return "\n".join(lines) + "\n"


def _check(trajectory: pd.DataFrame) -> None:
    missing = [c for c in NEEDED if c not in trajectory.columns]
    if missing:
        raise ReplayError(f"not a glider-rl trajectory: columns {', '.join(missing)} missing")
    for column in (*NEEDED, "alpha_deg", "beta_deg", "mach"):
        if column in trajectory.columns and not pd.api.types.is_numeric_dtype(trajectory[column]):
            row = int(pd.to_numeric(trajectory[column], errors="coerce").isna().to_numpy().argmax())
            raise ReplayError(f"not a glider-rl trajectory: column {column} holds {trajectory[column].iloc[row]!r} "
                              f"(row {row + 1}), not a number")


def _object_lines(trajectory: pd.DataFrame, launch: LaunchCondition) -> list[tuple[float, list[str]]]:
    """Per row: its time and the object's fields (the transform first, then AOA, AOS, Mach where finite)."""
    per_rad = ft_per_rad(math.radians(launch.latitude_deg))
    extra = [(c, key) for c, key in (("alpha_deg", "AOA"), ("beta_deg", "AOS"), ("mach", "Mach"))
             if c in trajectory.columns]
    out = []
    for row in trajectory.itertuples(index=False):
        d_lon, d_lat = _lon_lat(row.north_ft, row.east_ft, per_rad)
        fields = [f"T={d_lon:.8f}|{d_lat:.8f}|{row.h_ft * FT_TO_M:.2f}|{row.phi_deg:.3f}|"
                  f"{row.theta_deg:.3f}|{row.psi_deg:.3f}"]
        fields += [f"{key}={getattr(row, c):.4f}" for c, key in extra if math.isfinite(getattr(row, c))]
        out.append((float(row.t_s), fields))
    return out


def _lon_lat(north_ft: float, east_ft: float, per_rad: tuple[float, float]) -> tuple[float, float]:
    """Degrees of longitude and latitude off the launch point (the reference) of a point ft north and east of it;
    ``per_rad``: the ft per radian of latitude and of longitude there (``ft_per_rad``)."""
    return east_ft / per_rad[1] * RAD_TO_DEG, north_ft / per_rad[0] * RAD_TO_DEG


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
