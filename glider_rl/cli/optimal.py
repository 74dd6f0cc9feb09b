"""``glider-optimal``: the range limit from a launch state, printed or written with its figure."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from glider_rl.cli.runner import argument_parser, command, fail
from glider_rl.sim.launch import (
    LAUNCH_CONDITIONS,
    UnknownLaunchConditionError,
    get_launch,
)


@command("glider-optimal")
def main(argv: list[str] | None = None) -> int:
    """``glider-optimal``: the maximum-range glide (the range limit) from a launch, by direct collocation."""
    from glider_rl.dynamics import optimal
    from glider_rl.sim.conditions import UnknownConditionError

    parser = argument_parser("glider-optimal", main.__doc__)
    parser.add_argument("--launch", default="LC1", help=f"launch condition: {', '.join(LAUNCH_CONDITIONS)}")
    parser.add_argument("--condition", default="calm", help="its steady wind is used: calm, wind, ...")
    parser.add_argument("--wind-kt", type=float, default=None, help="steady wind speed, kt (default: the condition's)")
    parser.add_argument("--wind-from-deg", type=float, default=None,
                        help="where the wind blows from, deg off the course: 0 headwind, 90 from the right, "
                             "180 tailwind (default: the condition's)")
    parser.add_argument("--nodes", type=int, default=optimal.OptimalConfig.nodes, help="collocation intervals")
    parser.add_argument("--max-iterations", type=int, default=optimal.OptimalConfig.max_iterations,
                        help="IPOPT's iteration limit")
    parser.add_argument("--footprint", action="store_true",
                        help="the reachable footprint instead: the maximum range along each of --bearings bearings")
    parser.add_argument("--bearings", type=int, default=36, help="--footprint: bearings, evenly spaced (default 36)")
    parser.add_argument("--max-bank-deg", type=float, default=60.0, help="--footprint: the largest bank, deg")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--out", type=Path, default=None,
                        help="write schedule.csv, report.json and optimal_glide.png (--footprint: footprint.csv, "
                             "report.json and footprint.png)")
    args = parser.parse_args(argv)
    try:
        launch, wind = _checked(args)
    except (UnknownLaunchConditionError, UnknownConditionError, ValueError) as error:
        return fail("glider-optimal", error)
    if args.footprint:
        return _footprint(args, launch, wind, argv)
    try:
        config = optimal.OptimalConfig(nodes=args.nodes, max_iterations=args.max_iterations)
        glide = optimal.limit(launch, wind, config=config)
    except optimal.OptimalControlError as error:
        print(f"glider-optimal: error: {error}", file=sys.stderr)
        return 1
    report = glide.report()
    if args.out is not None:
        try:
            _write(args.out, glide, {**report, "argv": argv if argv is not None else sys.argv[1:]},
                   f"{launch.name}, {args.condition}")
        except OSError as error:
            return fail("glider-optimal", OSError(f"cannot write --out {args.out}: {error.strerror or error}"))
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"Maximum-range glide from {launch.name} ({launch.altitude_ft:.0f} ft, Mach {launch.mach:.2f}), wind "
          f"{wind.along_fps:+.1f} ft/s along, {wind.cross_fps:+.1f} ft/s across the course:")
    print(f"  range_km        {glide.range_km:10.3f}")
    print(f"  flight_time_s   {glide.flight_time_s:10.1f}")
    print(f"  flare_share     {glide.flare_share:10.3f}   (range flown after the final pull-up starts, "
          f"at {glide.flare_start_km:.1f} km)")
    print(f"  solver          {glide.status} ({glide.iterations} iterations, {glide.solve_time_s:.1f} s, "
          f"{glide.nodes} intervals)")
    if args.out is not None:
        print(f"  wrote {args.out}/schedule.csv, report.json, optimal_glide.png")
    return 0


def _checked(args: argparse.Namespace):
    """The launch and the steady wind the options name (ValueError naming the option)."""
    from glider_rl.dynamics import optimal
    from glider_rl.sim.conditions import get_conditions

    launch = get_launch(args.launch)
    get_conditions(args.condition)
    if args.nodes < 10:
        raise ValueError(f"--nodes must be at least 10, got {args.nodes}")
    if args.max_iterations < 1:
        raise ValueError(f"--max-iterations must be at least 1, got {args.max_iterations}")
    if args.wind_kt is not None and not 0.0 <= args.wind_kt < 200.0:
        raise ValueError(f"--wind-kt must be in [0, 200), got {args.wind_kt}")
    if args.bearings < 4:
        raise ValueError(f"--bearings must be at least 4, got {args.bearings}")
    if not 0.0 < args.max_bank_deg < 90.0:
        raise ValueError(f"--max-bank-deg must be in (0, 90), got {args.max_bank_deg}")
    if args.out is not None and args.out.exists() and not args.out.is_dir():
        raise ValueError(f"--out {args.out} is a file, not a folder")
    return launch, optimal.wind_for(args.condition, args.wind_kt, args.wind_from_deg)


def _write(out: Path, glide, report: dict, title: str) -> None:
    """schedule.csv, report.json (with the run's metadata) and optimal_glide.png in ``out``."""
    from glider_rl.common.records import run_metadata, write_json, write_text
    from glider_rl.viz import plots

    write_text(out / "schedule.csv", glide.schedule.to_csv(index=False, float_format="%.6g"))
    write_json(out / "report.json", {**report, **run_metadata(None)})
    plots.optimal_glide(glide.schedule, out / "optimal_glide.png", title)


def _footprint(args: argparse.Namespace, launch, wind, argv: list[str] | None) -> int:
    """``--footprint``: solve (or read from the cache), write, print."""
    from glider_rl.common.records import run_metadata, write_json, write_text
    from glider_rl.dynamics import footprint, optimal
    from glider_rl.viz import plots

    config = footprint.FootprintConfig(bearings=args.bearings, nodes=args.nodes, max_bank_deg=args.max_bank_deg,
                                       max_iterations=args.max_iterations)
    try:
        found = footprint.footprint(launch, wind, config=config)
    except optimal.OptimalControlError as error:
        print(f"glider-optimal: error: {error}", file=sys.stderr)
        return 1
    report = found.report()
    if args.out is not None:
        try:
            write_text(args.out / "footprint.csv", found.boundary.to_csv(index=False, float_format="%.6g"))
            write_json(args.out / "report.json", {**report, "argv": argv if argv is not None else sys.argv[1:],
                                                  **run_metadata(None)})
            calm = footprint.footprint(launch, config=config).boundary if wind != optimal.SteadyWind() else None
            plots.footprint(found.boundary, args.out / "footprint.png", f"{launch.name}, {args.condition}",
                            wind.along_fps, wind.cross_fps, calm)
        except OSError as error:
            return fail("glider-optimal", OSError(f"cannot write --out {args.out}: {error.strerror or error}"))
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"Reachable footprint from {launch.name} ({launch.altitude_ft:.0f} ft, Mach {launch.mach:.2f}), wind "
          f"{wind.along_fps:+.1f} ft/s along, {wind.cross_fps:+.1f} ft/s across the course, bank up to "
          f"{args.max_bank_deg:g} deg:")
    print(f"  along the course  {report['along_course_km']:10.3f} km")
    print(f"  shortest bearing  {report['min_range_km']:10.3f} km")
    print(f"  area              {report['area_km2']:10.0f} km2")
    print(f"  solver            {report['bearings']} bearings, {report['solve_time_s']:.1f} s, {found.nodes} intervals")
    if args.out is not None:
        print(f"  wrote {args.out}/footprint.csv, report.json, footprint.png")
    return 0
