"""Rollout: trajectory columns and a summary consistent with the trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from glider_rl.controllers.lqr import make_lqr
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.evaluation.rollout import TRAJECTORY_COLUMNS, fly


def test_trajectory_and_summary_agree() -> None:
    env = GliderEnv(launch="LC2", max_flight_time_s=5.0)
    episode = fly(env, make_lqr("lqr", "LC2", sim=env.sim), seed=0)
    t, s = episode.trajectory, episode.summary
    assert tuple(t.columns) == TRAJECTORY_COLUMNS
    assert len(t) == 51 and t.t_s.iloc[-1] == pytest.approx(5.0)
    assert s.termination == "truncated" and s.flight_time_s == pytest.approx(5.0)
    assert s.range_km == pytest.approx(t.downrange_m.iloc[-1] / 1000.0)
    assert s.episode_return == pytest.approx(t.reward.sum())
    assert t.h_ft.iloc[0] == pytest.approx(35_000.0) and np.isnan(t.rcf_cmd.iloc[0])
    assert s.rms_p_dps == pytest.approx(np.sqrt(np.mean(t.P_dps.iloc[1:] ** 2)))
