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
    from glider_rl.sim.uncertainty import level_rank

    cells = list(dict.fromkeys(zip(stats.launch, stats.condition, strict=True)))
    controllers = {name: i for i, name in enumerate(dict.fromkeys(stats.controller))}  # in the stats' order
    rows = []
    keys = sorted(dict.fromkeys(zip(stats.controller, stats.uncertainty, strict=True)),
                  key=lambda k: (controllers[k[0]], level_rank(k[1])))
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


def seed_row(seed: int, wall_min: float, summary: pd.DataFrame) -> dict[str, float]:
    """One seed of a recipe on the degradation matrix (its ``summary.csv``): per level, the success pooled over the
    cells' runs, and the mean and least % of each run's own limit over the runs that reached the ground; and
    ``pct_of_limit_none_calm``, that mean over the calm-air runs at ``none`` (issue 24's no-regression figure), where
    the comparison flew that cell."""
    from glider_rl.evaluation.statistics import NOMINAL_RUN, judge
    from glider_rl.sim.uncertainty import level_rank

    runs = judge(summary[summary.run != NOMINAL_RUN])
    row: dict[str, float] = {"seed": seed, "wall_min": round(wall_min, 1)}
    for level, group in sorted(runs.groupby("uncertainty"), key=lambda kv: level_rank(kv[0])):
        landed = group[group.reached_ground].range_pct_of_limit
        row.update({f"success_{level}": group.success.mean(), f"pct_of_limit_{level}": round(landed.mean(), 2),
                    f"min_pct_{level}": round(landed.min(), 2)})
    calm = runs[(runs.uncertainty == "none") & (runs.condition == "calm") & runs.reached_ground]
    if len(calm):
        row["pct_of_limit_none_calm"] = round(calm.range_pct_of_limit.mean(), 2)
    return row


def seed_table(runs: list[tuple[str, str]]) -> pd.DataFrame:
    """``--seeds RUN_DIR=SUMMARY.csv ...``: a row per training run (its ``config.json`` seed, its wall minutes from
    the last row of its ``progress.csv``), flown in the comparison whose ``summary.csv`` is paired with it."""
    import json
    from pathlib import Path

    rows = []
    for run_dir, summary in runs:
        seed = json.loads((Path(run_dir) / "config.json").read_text())["seed"]
        wall_s = pd.read_csv(Path(run_dir) / "progress.csv").wall_s.iloc[-1]
        rows.append(seed_row(seed, wall_s / 60.0, pd.read_csv(summary)))
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    """``python -m glider_rl.evaluation.reports STATS.csv...``: the degradation table of comparisons flown on the same
    scenarios (the same ``--seed``, ``--runs``, launches, conditions and levels), each adding its controllers.

    ``... --seeds RUN_DIR=SUMMARY.csv...``: the seed table of a recipe (:func:`seed_table`) as CSV.
    """
    import sys

    paths = sys.argv[1:] if argv is None else argv
    if paths[:1] == ["--seeds"] and len(paths) > 1 and all("=" in p for p in paths[1:]):
        print(seed_table([tuple(p.split("=", 1)) for p in paths[1:]]).to_csv(index=False), end="")
        return 0
    if not paths or paths[0].startswith("--"):
        print("usage: python -m glider_rl.evaluation.reports STATS.csv [STATS.csv ...] | --seeds RUN_DIR=SUMMARY.csv "
              "[...]", file=sys.stderr)
        return 2
    print(degradation(pd.concat([pd.read_csv(p) for p in paths], ignore_index=True)), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
