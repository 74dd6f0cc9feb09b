"""The comparison's statistics: CEP50 on known patterns, and the one definition of success on every path."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from glider_rl.evaluation.reports import markdown
from glider_rl.evaluation.rollout import Summary
from glider_rl.evaluation.statistics import cep50, judge, per_cell


def test_cep50_on_a_known_pattern():
    # four points at radius 1 and four at radius 3 about (5, -2): the median radius is 2
    angles = np.linspace(0, 2 * np.pi, 4, endpoint=False)
    ring = np.c_[np.cos(angles), np.sin(angles)]
    points = np.vstack([ring, 3 * ring]) + np.array([5.0, -2.0])
    assert cep50(points) == pytest.approx(2.0)
    assert cep50(points, center=[5.0, -2.0]) == pytest.approx(2.0)
    assert cep50(np.array([[0.0, 0.0], [0.0, 4.0], [3.0, 0.0]]), center=[0.0, 0.0]) == pytest.approx(3.0)


def test_success_is_judged_alike_on_a_summary_and_on_a_table() -> None:
    """The ground and the course, at the tolerance, strictly inside: one rule for a rollout and for summary.csv."""
    ends = [("ground", 0.99), ("ground", -1.0), ("ground", 1.5), ("alpha", 0.0), ("truncated", 0.2)]
    table = pd.DataFrame({"controller": "lqr", "launch": "LC2", "condition": "calm", "run": range(len(ends)),
                          "termination": [e[0] for e in ends], "crosstrack_km": [e[1] for e in ends]})
    judged = judge(table)
    assert list(judged.success) == [True, False, False, False, False]
    assert list(judged.reached_ground) == [True, True, True, False, False]
    assert list(judged.on_course) == [True, False, False, True, True]
    blank = dict.fromkeys(("range_km", "flight_time_s", "impact_north_km", "impact_east_km", "mean_alpha_deg",
                           "max_abs_beta_deg", "rms_p_dps", "rms_r_dps", "fin_effort", "episode_return"), 0.0)
    singles = [Summary(**blank, crosstrack_km=cross, termination=end).succeeded() for end, cross in ends]
    assert singles == list(judged.success)
    assert list(judge(table, course_tolerance_km=2.0).success) == [True, True, True, False, False]


def test_per_cell_counts_failures_by_cause() -> None:
    table = pd.DataFrame({"controller": "lqr", "launch": "LC2", "condition": "calm", "run": [0, 1, 2, 3],
                          "termination": ["ground", "ground", "alpha", "error: boom"],
                          "crosstrack_km": [0.1, 3.0, 0.0, np.nan]})
    for column in ("range_km", "impact_north_km", "impact_east_km", "flight_time_s", "limit_km",
                   "range_pct_of_limit"):
        table[column] = [100.0, 90.0, 10.0, np.nan]
    table.loc[2:, "range_pct_of_limit"] = np.nan  # the alpha exit and the error reached no ground: no share
    cell = per_cell(table).iloc[0]
    assert cell.runs == 4 and cell.success_rate == pytest.approx(0.25)
    assert cell.failures == "alpha 1, error 1, off course 1"
    assert cell.range_pct_of_limit_mean == pytest.approx(95.0) and cell.range_pct_of_limit_runs == 2
    shown = [cell.strip() for cell in markdown(per_cell(table)).splitlines()[2].split("|")]
    assert "95.0 (2 of 4 runs)" in shown
