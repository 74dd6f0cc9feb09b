"""``glider-aero``: regenerate the aero section of the aircraft XML from the generator, or check it is current."""

from __future__ import annotations

import sys
from pathlib import Path

from glider_rl.cli.runner import argument_parser, command


@command("glider-aero")
def main(argv: list[str] | None = None) -> int:
    """``glider-aero``: regenerate the aero section of the aircraft XML (or check it is current).

    Exit status: 0 written or up to date, 1 the file differs from the generator (--check), 2 the
    ``aero`` extra (AeroSandbox) is missing.
    """
    parser = argument_parser("glider-aero", main.__doc__)
    parser.add_argument("--xml", type=Path, default=None, help="aircraft file (default: the shipped one)")
    parser.add_argument("--check", action="store_true", help="exit 1 if the file differs from the generator")
    args = parser.parse_args(argv)
    try:
        import aerosandbox  # noqa: F401
    except ImportError:
        print("glider-aero: needs the 'aero' extra: pip install 'glider-rl[aero]'", file=sys.stderr)
        return 2
    from glider_rl.common.records import write_text
    from glider_rl.dynamics import aero
    from glider_rl.sim.assets import aircraft_xml

    path = args.xml or aircraft_xml()
    old = path.read_text()
    new = aero.splice(old, aero.aerodynamics_xml(aero.compute_tables()))
    if args.check:
        same = new == old
        print(f"{path}: {'up to date' if same else 'differs from the generator'}")
        return 0 if same else 1
    write_text(path, new)
    print(f"wrote the aerodynamics of {path}")
    return 0
