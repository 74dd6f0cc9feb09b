"""Summarise the CSV of a stock-JSBSim script glide: ``python -m glider_rl.cli.script_summary FILE``."""

from __future__ import annotations

import argparse
import sys

import pandas as pd

COLUMNS = ("Time", "north_m", "east_m", "alpha_deg", "phi_deg", "h_ft")


def summarise(path: str) -> dict[str, float]:
    """Flight time, range and the alpha / bank held, from a ``scripts/*.xml`` output CSV."""
    df = pd.read_csv(path)
    missing = [c for c in COLUMNS if c not in df.columns]
    if missing or df.empty:
        raise ValueError(f"{path} is not a stock-script output CSV (missing {', '.join(missing) or 'rows'})")
    return {
        "flight_time_s": float(df["Time"].iloc[-1]),
        "range_km": float(df["north_m"].iloc[-1]) / 1000.0,
        "crossrange_m": float(df["east_m"].iloc[-1]),
        "median_alpha_deg": float(df["alpha_deg"].median()),
        "max_abs_phi_deg": float(df["phi_deg"].abs().max()),
        "final_h_ft": float(df["h_ft"].iloc[-1]),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m glider_rl.cli.script_summary", description=__doc__)
    parser.add_argument("csv", help="the output CSV of scripts/vtail_glider_lc1.xml or _lc2.xml")
    args = parser.parse_args(argv)
    try:
        summary = summarise(args.csv)
    except (OSError, ValueError) as error:
        print(f"script_summary: error: {error}", file=sys.stderr)
        return 2
    for key, value in summary.items():
        print(f"{key:<18} {value:10.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
