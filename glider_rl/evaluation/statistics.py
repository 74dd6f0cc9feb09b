"""A comparison's statistics: each run judged, then per controller x launch x condition x uncertainty level; and
the statistics across seeds that the sweep and the benchmark tables share (IQM, bootstrap intervals).

A run succeeds when it reaches the ground inside the envelope, on course
(:func:`glider_rl.evaluation.rollout.succeeded`). CEP50 is measured about the runs' mean impact
and about the controller's nominal (undispersed, calm) glide.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from glider_rl.evaluation.rollout import COURSE_TOLERANCE_KM, on_course, reached_ground, succeeded
from glider_rl.evaluation.scenarios import NOMINAL_RUN
from glider_rl.sim.uncertainty import level_rank


def cep50(points: np.ndarray, center: np.ndarray | None = None) -> float:
    """Circular error probable: the median distance of the points from ``center`` (default their mean)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        return math.nan
    c = pts.mean(axis=0) if center is None else np.asarray(center, dtype=float)
    return float(np.median(np.linalg.norm(pts - c, axis=1)))


JUDGEMENT_COLUMNS = ("reached_ground", "on_course", "success")


def judge(summary: pd.DataFrame, course_tolerance_km: float = COURSE_TOLERANCE_KM) -> pd.DataFrame:
    """The summary with ``reached_ground`` (ended on the ground, inside the envelope), ``on_course``
    (abs(cross-track) < ``course_tolerance_km`` at the end) and ``success``, their conjunction."""
    return summary.assign(reached_ground=reached_ground(summary.termination),
                          on_course=on_course(summary.crosstrack_km, course_tolerance_km),
                          success=succeeded(summary.termination, summary.crosstrack_km, course_tolerance_km))


def failure_counts(group: pd.DataFrame) -> str:
    """Why runs failed, most common first: ``alpha 2, off course 1`` (errors count as ``error``)."""
    reasons = group.termination.astype(str).where(~group.termination.astype(str).str.startswith("error"), "error")
    reasons = reasons.where(~group.reached_ground, "off course").where(~group.success, None).dropna()
    counts = reasons.value_counts()
    return ", ".join(f"{reason} {n}" for reason, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))


def per_cell(summary: pd.DataFrame, course_tolerance_km: float = COURSE_TOLERANCE_KM) -> pd.DataFrame:
    """Per controller x launch x condition x uncertainty level: success (and its parts), failures, range,
    cross-track, CEP50, time.

    Spreads are sample statistics (std with ddof=1, CEP50 about the mean) and NaN for a single run.
    """
    if "success" not in summary:
        summary = judge(summary, course_tolerance_km)
    rows = []
    runs = summary[summary.run != NOMINAL_RUN]
    if "uncertainty" not in runs:
        runs = runs.assign(uncertainty="none")
    keys = ["controller", "launch", "condition", "uncertainty"]
    for (controller, launch, condition, level), group in sorted(runs.groupby(keys, sort=False),
                                                                 key=lambda kv: (*kv[0][:3], level_rank(kv[0][3]))):
        nominal = summary[(summary.controller == controller) & (summary.launch == launch)
                          & (summary.run == NOMINAL_RUN)]
        impacts = group[["impact_north_km", "impact_east_km"]].dropna().to_numpy()
        center = nominal[["impact_north_km", "impact_east_km"]].dropna().to_numpy()
        rows.append({
            "controller": controller, "launch": launch, "condition": condition, "uncertainty": level,
            "runs": len(group),
            "success_rate": float(group.success.mean()),
            "reached_ground_rate": float(group.reached_ground.mean()),
            "on_course_rate": float(group.on_course.mean()),
            "failures": failure_counts(group),
            "range_mean_km": group.range_km.mean(), "range_std_km": group.range_km.std(ddof=1),
            "crosstrack_mean_km": group.crosstrack_km.mean(),
            "abs_crosstrack_mean_km": group.crosstrack_km.abs().mean(),
            "cep50_about_mean_km": cep50(impacts) if len(impacts) > 1 else math.nan,
            "cep50_about_nominal_km": cep50(impacts, center[0]) if len(center) else math.nan,
            "flight_time_mean_s": group.flight_time_s.mean(),
            "limit_mean_km": group.limit_km.mean(),
            "range_pct_of_limit_mean": group.range_pct_of_limit.mean(),
            "range_pct_of_limit_runs": int(group.range_pct_of_limit.notna().sum()),  # those that reached the ground
        })
    return pd.DataFrame(rows)


def iqm(values: np.ndarray, axis: int = -1) -> np.ndarray:
    """The interquartile mean, the mean of the middle 50 % (rliable's ``aggregate_iqm``: SciPy's 25 % trimmed
    mean); vectorised over ``axis`` for :func:`bootstrap_interval`."""
    from scipy import stats as scipy_stats  # SciPy's statistics load only when a table is written, not for --help

    return scipy_stats.trim_mean(values, 0.25, axis=axis)


def bootstrap_interval(values: np.ndarray, statistic, n_resamples: int = 9999) -> tuple[float, float] | None:
    """The 95 % percentile-bootstrap interval of ``statistic`` over ``values`` (seeds), from a fixed generator;
    None for fewer than two values or values all alike, where resampling says nothing."""
    if len(values) < 2 or np.ptp(values) == 0:
        return None
    from scipy import stats as scipy_stats

    ci = scipy_stats.bootstrap((values,), statistic, confidence_level=0.95, method="percentile",
                               n_resamples=n_resamples, random_state=np.random.default_rng(0)).confidence_interval
    return float(ci.low), float(ci.high)
