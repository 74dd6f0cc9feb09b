"""Where the JSBSim root (aircraft/, scripts/) lives, in a checkout and in an installed wheel."""

from __future__ import annotations

import hashlib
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


def run_script(script: str, out: Path, root: Path | None = None, flightgear: bool = False) -> list[Path]:
    """Run a JSBSim script to its end with its output in ``out``; the files it wrote.

    ``script`` is a stock name (``vtail_glider_lc2``) or a script file. The output path is made
    absolute: JSBSim resolves a relative one against the root and silently writes nothing.
    """
    import jsbsim

    from glider_rl.sim.simulator import SimulationError

    base = root or jsbsim_root()
    path = Path(script) if Path(script).is_file() else base / "scripts" / f"{Path(script).stem}.xml"
    if not path.is_file():
        raise AircraftNotFoundError(f"no script {script!r}: not a file, nor one of {', '.join(stock_scripts(base))}")
    out = Path(out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    before = {p: p.stat().st_mtime_ns for p in out.iterdir()}
    jsbsim.FGJSBBase().debug_lvl = 0
    fdm = jsbsim.FGFDMExec(str(base), None)
    fdm.set_debug_level(0)
    fdm.set_output_path(str(out))
    if not fdm.load_script(str(path.resolve())):
        raise SimulationError(f"JSBSim could not load the script {path}")
    if flightgear and not fdm.set_output_directive(str(base / "data_output" / "flightgear.xml")):
        raise SimulationError(f"JSBSim refused {base / 'data_output' / 'flightgear.xml'}")
    fdm.run_ic()
    while fdm.run():
        pass
    del fdm  # flushes and closes the output files
    return sorted(p for p in out.iterdir() if p.is_file() and before.get(p) != p.stat().st_mtime_ns)


def policies_dir() -> Path:
    """The shipped trained policies: the wheel's ``glider_rl/policies``, else the checkout's results/policies."""
    for candidate in (_PACKAGE_DIR / "policies", _PACKAGE_DIR.parent / "results" / "policies"):
        if candidate.is_dir():
            return candidate
    raise AircraftNotFoundError(f"no shipped policies under {_PACKAGE_DIR / 'policies'}; reinstall glider-rl")


def shipped_policies() -> list[str]:
    """Names ``glider-compare --policy`` accepts for the shipped checkpoints (e.g. ``ddpg_lc1``)."""
    try:
        return sorted(p.stem for p in policies_dir().glob("*.pt"))
    except AircraftNotFoundError:
        return []
