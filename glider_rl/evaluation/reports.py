"""``stats.csv`` as tables: Markdown for ``summary.md`` and the README, aligned text for the terminal.

The cells (formats, ``n/a``, the range's ``mean ± std``) are ours; the layout is ``tabulate``'s.
"""

from __future__ import annotations

import math
from typing import Any

import pandas as pd
from tabulate import tabulate

_TABLE = (  # (header, stats column, format); None: the range's "mean ± std" cell
    ("controller", "controller", "{}"), ("launch", "launch", "{}"), ("condition", "condition", "{}"),
    ("runs", "runs", "{}"), ("success", "success_rate", "{:.0%}"),
    ("range km (mean ± std)", None, None), ("% of limit", "range_pct_of_limit_mean", "{:.1f}"),
    ("|cross-track| km", "abs_crosstrack_mean_km", "{:.2f}"), ("CEP50 about mean km", "cep50_about_mean_km", "{:.2f}"),
    ("CEP50 about nominal km", "cep50_about_nominal_km", "{:.2f}"), ("flight s", "flight_time_mean_s", "{:.0f}"),
    ("failures", "failures", "{}"),
)


_LEVEL = ("uncertainty", "uncertainty", "{}")


def _layout(stats: pd.DataFrame) -> tuple[tuple[str, str | None, str | None], ...]:
    """The table's columns: the uncertainty level's only where a level other than ``none`` was flown."""
    if "uncertainty" in stats and (stats.uncertainty != "none").any():
        return (*_TABLE[:3], _LEVEL, *_TABLE[3:])
    return _TABLE


def _cells(r: Any, layout: tuple = _TABLE) -> list[str]:
    cells = []
    for _, column, fmt in layout:
        if column is None:
            std = f"{r.range_std_km:.1f}" if math.isfinite(r.range_std_km) else "n/a"
            cells.append(f"{r.range_mean_km:.1f} ± {std}" if math.isfinite(r.range_mean_km) else "n/a")
            continue
        value = getattr(r, column)
        missing = isinstance(value, float) and not math.isfinite(value)
        cells.append("n/a" if missing else (fmt.format(value) if value != "" else "none"))
        if column == "range_pct_of_limit_mean" and not missing and 0 < r.range_pct_of_limit_runs < r.runs:
            cells[-1] += f" ({r.range_pct_of_limit_runs} of {r.runs} runs)"  # the mean is of those that reached ground
    return cells


def markdown(stats: pd.DataFrame) -> str:
    """stats.csv as the Markdown table summary.md and the README show (n/a where a statistic needs two runs)."""
    layout = _layout(stats)
    header = [h.replace("|", "\\|") for h, _, _ in layout]  # tabulate leaves a cell's pipe as it is
    return tabulate([_cells(r, layout) for r in stats.itertuples()], headers=header, tablefmt="github",
                    disable_numparse=True) + "\n"


def text_table(stats: pd.DataFrame) -> str:
    """stats.csv as a plain-text table for the terminal: aligned columns, no Markdown escapes."""
    layout = _layout(stats)
    return tabulate([_cells(r, layout) for r in stats.itertuples()], headers=[h for h, _, _ in layout],
                    tablefmt="simple", disable_numparse=True) + "\n"


def degradation(stats: pd.DataFrame) -> str:
    """The degradation table (``robustness.md``): a row per controller and uncertainty level, a column per launch x
    condition, each cell ``success · mean % of limit``."""
    from glider_rl.sim.uncertainty import LEVELS

    cells = list(dict.fromkeys(zip(stats.launch, stats.condition, strict=True)))
    controllers = {name: i for i, name in enumerate(dict.fromkeys(stats.controller))}  # in the stats' order
    levels = {name: i for i, name in enumerate(LEVELS)}
    rows = []
    keys = sorted(dict.fromkeys(zip(stats.controller, stats.uncertainty, strict=True)),
                  key=lambda k: (controllers[k[0]], levels[k[1]]))
    for controller, level in keys:
        row = [controller, level]
        for launch, condition in cells:
            cell = stats[(stats.controller == controller) & (stats.uncertainty == level) & (stats.launch == launch)
                         & (stats.condition == condition)]
            if not len(cell):
                row.append("")
                continue
            r = cell.iloc[0]
            pct = f"{r.range_pct_of_limit_mean:.1f}" if math.isfinite(r.range_pct_of_limit_mean) else "n/a"
            row.append(f"{r.success_rate:.0%} · {pct}")
        rows.append(row)
    header = ["controller", "uncertainty", *(f"{launch} {condition}" for launch, condition in cells)]
    return tabulate(rows, headers=header, tablefmt="github", disable_numparse=True) + "\n"


def main(argv: list[str] | None = None) -> int:
    """``python -m glider_rl.evaluation.reports STATS.csv...``: the degradation table of comparisons flown on the same
    scenarios (the same ``--seed``, ``--runs``, launches, conditions and levels), each adding its controllers."""
    import sys

    paths = sys.argv[1:] if argv is None else argv
    if not paths:
        print("usage: python -m glider_rl.evaluation.reports STATS.csv [STATS.csv ...]", file=sys.stderr)
        return 2
    print(degradation(pd.concat([pd.read_csv(p) for p in paths], ignore_index=True)), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
