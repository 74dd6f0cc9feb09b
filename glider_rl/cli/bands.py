"""Where along a glide the range is won or lost: ``python -m glider_rl.cli.bands TRAJECTORY.csv [...]``.

Each ``glider-compare`` trajectory is cut into altitude bands (``glider_rl.evaluation.bands``):
time, downrange, the energy-height glide ratio, alpha and Mach held, the fins' change per step,
and the ``glide`` reward wasted against the range limit; then what the glide forfeited at its end.
Give a learned controller's and ``lqr-optimal``'s trajectory of the same run to see where they part.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd
from tabulate import tabulate

from glider_rl.cli.runner import HelpFormatter, command
from glider_rl.common.records import write_text
from glider_rl.evaluation.bands import bands, ending

PROG = "python -m glider_rl.cli.bands"


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=HelpFormatter)
    parser.add_argument("trajectories", nargs="+", type=Path, help="glider-compare trajectories/*.csv")
    parser.add_argument("--band-ft", type=float, default=4000.0, help="the altitude band's height (ft)")
    parser.add_argument("--out", type=Path, help="also write every band of every trajectory to this CSV")
    return parser


@command("bands")
def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    tables = []
    for path in args.trajectories:
        try:
            trajectory = pd.read_csv(path)
            table, end = bands(trajectory, args.band_ft), ending(trajectory)
        except (OSError, ValueError, pd.errors.ParserError) as error:
            print(f"bands: error: {path}: {error}", file=sys.stderr)
            return 2
        tables.append(table.assign(trajectory=path.stem))
        print(f"{path.stem}: {end['range_km']:.1f} km; the glide reward's return {end['return_km']:+.2f} km, of "
              f"which {end['forfeited_km']:.2f} km forfeited at the end ({end['end_energy_ft']:.0f} ft of energy "
              f"height left)")
        print(tabulate(table, headers="keys", showindex=False, floatfmt=".2f"), end="\n\n")
    if args.out:
        write_text(args.out, pd.concat(tables, ignore_index=True).to_csv(index=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
