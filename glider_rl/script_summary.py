"""Summarise the CSV of a stock-JSBSim script glide: ``python -m glider_rl.script_summary FILE``."""

from __future__ import annotations

import sys

import pandas as pd


def summarise(path: str) -> dict[str, float]:
    """Flight time, range and the alpha / bank held, from a ``scripts/*.xml`` output CSV."""
    df = pd.read_csv(path)
    return {
        "flight_time_s": float(df["Time"].iloc[-1]),
        "range_km": float(df["north_m"].iloc[-1]) / 1000.0,
        "crossrange_m": float(df["east_m"].iloc[-1]),
        "median_alpha_deg": float(df["alpha_deg"].median()),
        "max_abs_phi_deg": float(df["phi_deg"].abs().max()),
        "final_h_ft": float(df["h_ft"].iloc[-1]),
    }


if __name__ == "__main__":
    for key, value in summarise(sys.argv[1]).items():
        print(f"{key:<18} {value:10.3f}")
