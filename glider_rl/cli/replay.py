"""``glider-replay``: trajectory CSVs as Tacview ACMI files."""

from __future__ import annotations

from pathlib import Path

from glider_rl.cli.runner import argument_parser, command, fail
from glider_rl.sim.launch import (
    LAUNCH_CONDITIONS,
    UnknownLaunchConditionError,
    get_launch,
)


@command("glider-replay")
def main(argv: list[str] | None = None) -> int:
    """``glider-replay CSV... --acmi``: trajectory CSVs as Tacview ACMI files (open them in Tacview)."""
    from glider_rl.viz.acmi import ReplayError, write_acmi

    parser = argument_parser("glider-replay", main.__doc__)
    parser.add_argument("csv", nargs="+", type=Path, help="trajectory CSVs written by glider-compare")
    parser.add_argument("--acmi", action="store_true", required=True, help="write <csv stem>.acmi (Tacview)")
    parser.add_argument("--launch", default=None,
                        help="the launch whose latitude and longitude place the glide (default: read from the "
                             "file name <controller>_<launch>_..., else LC1)")
    parser.add_argument("--out", type=Path, default=None, help="folder for the .acmi files (default: beside each CSV)")
    args = parser.parse_args(argv)
    written = []
    try:
        if args.out is not None and args.out.exists() and not args.out.is_dir():
            raise ReplayError(f"--out {args.out} is a file, not a folder")
        for csv in args.csv:
            if not csv.is_file():
                raise ReplayError(f"{csv} does not exist")
            launch = get_launch(args.launch or _launch_in_name(csv.stem))
            target = (args.out / f"{csv.stem}.acmi") if args.out is not None else None
            written.append(write_acmi(csv, launch, target))
    except (ReplayError, UnknownLaunchConditionError) as error:
        return fail("glider-replay", error)
    for path in written:
        print(f"glider-replay: wrote {path}")
    return 0


def _launch_in_name(stem: str) -> str:
    """The launch in a comparison trajectory's name (``<controller>_<launch>_<condition>_<run>``), else LC1."""
    names = [part for part in stem.split("_") if part.upper() in LAUNCH_CONDITIONS]
    return names[-1].upper() if names else "LC1"
