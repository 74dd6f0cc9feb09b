"""Where the JSBSim root (aircraft/, scripts/) lives, in a checkout and in an installed wheel."""

from __future__ import annotations

from pathlib import Path

AIRCRAFT_NAME = "vtail_glider"
_PACKAGE_DIR = Path(__file__).resolve().parent


class AircraftNotFoundError(FileNotFoundError):
    """The JSBSim root or the aircraft file is missing."""


def jsbsim_root() -> Path:
    """The directory JSBSim is pointed at: the wheel's bundled copy, else the repository root."""
    for candidate in (_PACKAGE_DIR / "jsbsim_root", _PACKAGE_DIR.parent):
        if (candidate / "aircraft" / AIRCRAFT_NAME / f"{AIRCRAFT_NAME}.xml").is_file():
            return candidate
    raise AircraftNotFoundError(
        f"no JSBSim root with aircraft/{AIRCRAFT_NAME}/{AIRCRAFT_NAME}.xml under "
        f"{_PACKAGE_DIR / 'jsbsim_root'} or {_PACKAGE_DIR.parent}; reinstall glider-rl"
    )


def aircraft_xml(root: Path | None = None, aircraft: str = AIRCRAFT_NAME) -> Path:
    """Path of an aircraft's XML file under a JSBSim root, checked to exist."""
    base = Path(root) if root is not None else jsbsim_root()
    path = base / "aircraft" / aircraft / f"{aircraft}.xml"
    if not path.is_file():
        raise AircraftNotFoundError(f"aircraft file not found: {path}")
    return path
