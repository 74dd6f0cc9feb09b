"""Where the JSBSim root (aircraft/, scripts/) lives, in a checkout and in an installed wheel."""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from pathlib import Path

AIRCRAFT_NAME = "vtail_glider"
_PACKAGE_DIR = Path(__file__).resolve().parents[1]  # glider_rl/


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


def aircraft_digest(root: str | Path | None = None, aircraft: str = AIRCRAFT_NAME) -> str:
    """SHA-256 of every XML file of an aircraft (path and content, in path order): what its models depend on."""
    folder = (Path(root) if root is not None else jsbsim_root()) / "aircraft" / aircraft
    digest = hashlib.sha256()
    for path in sorted(folder.rglob("*.xml")):
        digest.update(path.relative_to(folder).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def file_digest(path: str | Path) -> str:
    """SHA-256 of a file's bytes (a policy checkpoint, a VecNormalize file)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def flightgear_directive(port: int, rate_hz: float, folder: Path) -> Path:
    """A JSBSim output file sending FlightGear's native-fdm packets to UDP localhost:``port``."""
    if not (isinstance(port, int) and 1 <= port <= 65535):
        raise ValueError(f"flightgear_port must be an integer port 1-65535, got {port!r}")
    path = Path(folder) / f"flightgear-{port}.xml"
    path.write_text(f'<?xml version="1.0"?>\n<output name="localhost" type="FLIGHTGEAR" port="{port}" '
                    f'protocol="UDP" rate="{rate_hz:g}"/>\n')
    return path


def stock_scripts(root: Path | None = None) -> list[str]:
    """The script names under ``root/scripts`` (without .xml)."""
    return sorted(p.stem for p in ((root or jsbsim_root()) / "scripts").glob("*.xml"))


def _shipped_dir(in_wheel: str, in_checkout: Path, what: str) -> Path:
    """A folder the wheel carries inside the package and a checkout keeps at the repository root."""
    for candidate in (_PACKAGE_DIR / in_wheel, _PACKAGE_DIR.parent / in_checkout):
        if candidate.is_dir():
            return candidate
    raise AircraftNotFoundError(f"no shipped {what} under {_PACKAGE_DIR / in_wheel}; reinstall glider-rl")


def _stems(folder: Callable[[], Path], pattern: str) -> list[str]:
    """The names of a shipped folder's files (none if the folder is missing)."""
    try:
        return sorted(p.stem for p in folder().glob(pattern))
    except AircraftNotFoundError:
        return []


def policies_dir() -> Path:
    """The shipped trained policies: the wheel's ``glider_rl/policies``, else the checkout's results/policies."""
    return _shipped_dir("policies", Path("results") / "policies", "policies")


def configs_dir() -> Path:
    """The shipped training recipes: the wheel's ``glider_rl/configs``, else the checkout's configs/."""
    return _shipped_dir("configs", Path("configs"), "configs")


def shipped_configs() -> list[str]:
    """Names ``glider-train --config`` accepts for the shipped recipes (e.g. ``ddpg``, ``paper``)."""
    return _stems(configs_dir, "*.json")


def config_file(spec: str | Path) -> Path:
    """A --config argument as a file: a JSON file's path, or the name of a shipped recipe."""
    path = Path(spec)
    if path.is_file():
        return path
    if path.suffix == "" and str(spec) in shipped_configs():
        return configs_dir() / f"{spec}.json"
    raise FileNotFoundError(f"--config {spec}: no such file, nor a shipped recipe ({', '.join(shipped_configs())})")


def shipped_policies() -> list[str]:
    """Names ``glider-compare --policy`` accepts for the shipped checkpoints (e.g. ``ddpg_lc1``)."""
    return _stems(policies_dir, "*.pt")
