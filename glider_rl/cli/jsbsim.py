"""``glider-jsbsim``: a stock JSBSim script of the installed aircraft, flown with no project code."""

from __future__ import annotations

from pathlib import Path

from glider_rl.cli.runner import argument_parser, command, fail
from glider_rl.sim.assets import AircraftNotFoundError
from glider_rl.sim.simulator import SimulationError


@command("glider-jsbsim")
def main(argv: list[str] | None = None) -> int:
    """``glider-jsbsim SCRIPT --out DIR``: fly a stock JSBSim script of the installed aircraft, no project code.

    What ``jsbsim --root <root> scripts/SCRIPT.xml`` does from a checkout, for an installed package: the
    script runs in JSBSim against the bundled root, and its output files land in --out.
    """
    from glider_rl.sim.assets import jsbsim_root, stock_scripts
    from glider_rl.sim.simulator import run_script

    parser = argument_parser("glider-jsbsim", main.__doc__)
    parser.add_argument("script", nargs="?", default=None,
                        help=f"a stock script name or file: {', '.join(stock_scripts())}")
    parser.add_argument("--out", type=Path, default=Path("."), help="folder for the script's output files")
    parser.add_argument("--flightgear", action="store_true",
                        help="also stream to FlightGear (data_output/flightgear.xml: UDP localhost:5550, watch with "
                             "fgfs --fdm=null --native-fdm=socket,in,60,,5550,udp)")
    parser.add_argument("--list", action="store_true", help="list the stock scripts and the JSBSim root, and exit")
    args = parser.parse_args(argv)
    if args.list or args.script is None:
        print(f"JSBSim root: {jsbsim_root()}\nscripts: {', '.join(stock_scripts())}")
        return 0 if args.list else 2
    try:
        written = run_script(args.script, args.out, flightgear=args.flightgear)
    except (AircraftNotFoundError, SimulationError, OSError) as error:
        return fail("glider-jsbsim", error)
    for path in written:
        print(f"glider-jsbsim: wrote {path}")
    return 0
