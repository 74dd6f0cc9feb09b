"""The report tables of comparisons: the seed table of a recipe from its runs and their comparisons."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from glider_rl.evaluation.reports import main, seed_table


def _summary(path: Path) -> Path:
    """Two cells (calm, then turbulent) of two runs at two levels, and the nominal run (-1) that the table leaves
    out."""
    rows = [(-1, "none", "alpha", 10.0), (0, "none", "ground", 98.0), (1, "none", "ground", 96.0),
            (0, "none", "ground", 90.0), (1, "none", "ground", 92.0),
            (0, "severe", "ground", 80.0), (1, "severe", "alpha", 30.0), (0, "severe", "ground", 90.0),
            (1, "severe", "ground", 85.0)]
    frame = pd.DataFrame(rows, columns=["run", "uncertainty", "termination", "range_pct_of_limit"])
    condition = ["calm"] * 3 + ["random-wind+turbulence"] * 2 + ["calm"] * 2 + ["random-wind+turbulence"] * 2
    frame.assign(crosstrack_km=0.1, condition=condition).to_csv(path, index=False)
    return path


def test_the_seed_table_pools_the_cells_of_each_level(tmp_path: Path) -> None:
    """Success over every run of a level; % of limit over those that reached the ground; the seed and wall minutes
    from the training run's own files."""
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.json").write_text(json.dumps({"seed": 7}))
    pd.DataFrame({"wall_s": [60.0, 1902.0]}).to_csv(run / "progress.csv", index=False)
    row = seed_table([(str(run), str(_summary(tmp_path / "summary.csv")))]).iloc[0]
    assert (row.seed, row.wall_min) == (7, 31.7)
    assert (row.success_none, row.pct_of_limit_none, row.min_pct_none) == (1.0, 94.0, 90.0)
    assert row.success_severe == 0.75 and row.pct_of_limit_severe == pytest.approx(85.0)
    assert row.min_pct_severe == 80.0
    assert row.pct_of_limit_none_calm == 97.0  # runs 0 and 1 of the calm cell at none
    severe = pd.read_csv(tmp_path / "summary.csv").query("uncertainty == 'severe'")
    severe.to_csv(tmp_path / "severe.csv", index=False)
    only = seed_table([(str(run), str(tmp_path / "severe.csv"))])
    assert list(only.columns) == ["seed", "wall_min", "success_severe", "pct_of_limit_severe", "min_pct_severe"]


def test_a_bare_seeds_option_is_refused_with_its_usage(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--seeds"]) == 2
    assert "usage: python -m glider_rl.evaluation.reports STATS.csv" in capsys.readouterr().err
