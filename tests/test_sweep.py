"""The sweep's table: the time to policy read off a trial's progress rows."""

from __future__ import annotations

import math

import pandas as pd

from glider_rl.sweep import time_to_policy


def rows(*evaluations: tuple[int, float]) -> pd.DataFrame:
    """progress.csv rows: a training row between evaluations of (successes, wall_s)."""
    out = []
    for successes, wall_s in evaluations:
        out += [{"kind": "train", "successes": 1, "wall_s": wall_s - 1.0},
                {"kind": "eval", "successes": successes, "wall_s": wall_s}]
    return pd.DataFrame(out)


def test_time_to_policy_is_the_first_evaluation_where_every_glide_succeeded() -> None:
    progress = rows((2, 100.0), (4, 250.0), (3, 300.0), (4, 400.0))
    assert time_to_policy(progress, eval_episodes=4) == 250.0
    assert time_to_policy(progress, eval_episodes=1) == 100.0  # not the training row at 99 s, a success too
    assert math.isnan(time_to_policy(rows((3, 100.0)), eval_episodes=4))
