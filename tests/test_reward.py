"""Rewards against hand computations on constructed flight snapshots."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.envs.reward import (
    FT_TO_M,
    PAPER_PENALTY_TERMS,
    Flight,
    GlideReward,
    GlideRewardConfig,
    PaperReward,
    PaperRewardConfig,
    RangeReward,
    UnknownRewardError,
    calibrate_paper_weights,
    make_reward,
)

D = math.radians


def flight(**kw: float) -> Flight:
    base = dict(p=0.0, q=0.0, r=0.0, h_ft=30_000.0, downrange_ft=0.0, crossrange_ft=0.0,
                course_error_rad=0.0, vt_fps=700.0, alpha_rad=0.05, beta_rad=0.0, mach=0.7)
    return Flight(**{**base, **kw})


def test_paper_reward_matches_eqs_7_and_8_by_hand() -> None:
    weights = tuple(float(i) for i in range(1, 11))
    reward = PaperReward(PaperRewardConfig(weights=weights, ideal_rates_dps=(1.0, 2.0, -1.0)))
    prev = flight(p=D(2.0), q=D(-1.0), r=D(0.5))
    now = flight(p=D(-3.0), q=D(4.0), r=D(1.5), h_ft=20_000.0, downrange_ft=50_000.0, crossrange_ft=-700.0)
    value, terms = reward(prev, now, (0.0, 0.0), None)
    pen = (1 * 3 + 2 * 4 + 3 * 1.5 + 4 * 5 + 5 * 5 + 6 * 1.0 + 7 * 4 + 8 * 2 + 9 * 2.5 + 10 * 700)
    r = 1e-3 * 50_000.0**2 + (36_000.0 - 20_000.0)
    assert terms["pen"] == pytest.approx(pen, rel=1e-12)
    assert terms["r"] == pytest.approx(r, rel=1e-12)
    assert value == pytest.approx(r - pen, rel=1e-12)
    assert terms["w10_ydis"] == pytest.approx(7000.0)


def test_paper_reward_refuses_other_than_ten_weights() -> None:
    with pytest.raises(ValueError, match=r"takes 10 weights \(w1..w10 of eq. \(7\)\), got 9"):
        PaperRewardConfig(weights=(1.0,) * 9)


def test_calibration_gives_each_term_its_share() -> None:
    rng = np.random.default_rng(0)
    raw = rng.uniform(0.0, 5.0, size=(500, 10))
    raw[:, 3] = 0.0  # a term that never moved keeps its weight
    r_values = rng.uniform(1e4, 3e4, size=500)
    cfg = calibrate_paper_weights(raw, r_values, shares=0.02)
    weighted_means = np.asarray(cfg.weights) * raw.mean(axis=0)
    expected = 0.02 * np.abs(r_values).mean()
    for i, name in enumerate(PAPER_PENALTY_TERMS):
        if i == 3:
            assert cfg.weights[i] == 1.0
        else:
            assert weighted_means[i] == pytest.approx(expected, rel=1e-12), name


def test_calibration_rejects_wrong_shape() -> None:
    with pytest.raises(ValueError, match="N x 10"):
        calibrate_paper_weights(np.zeros((5, 9)), np.ones(5))


def test_range_progress_is_one_minus_k_over_glide_ratio() -> None:
    reward = RangeReward()
    k = reward.config.glide_ratio_reference
    prev = flight(downrange_ft=0.0, h_ft=30_000.0, vt_fps=700.0)
    for glide_ratio in (6.0, 10.0, 12.0):
        # 800 ft along the course, 600 ft across: 1000 ft flown; energy spent 1000 / (L/D)
        now = flight(downrange_ft=800.0, crossrange_ft=600.0, h_ft=30_000.0 - 1000.0 / glide_ratio, vt_fps=700.0)
        progress = reward(prev, now, (0.0, 0.0), None)[1]["progress"]
        assert progress == pytest.approx((800.0 - k * 1000.0 / glide_ratio) / 1000.0, rel=1e-12)
    fast = flight(downrange_ft=1000.0, h_ft=30_000.0 - 100.0, vt_fps=700.0)
    slow = flight(downrange_ft=500.0, h_ft=30_000.0 - 50.0, vt_fps=700.0)
    fast_progress = reward(prev, fast, (0, 0), None)[1]["progress"]
    assert fast_progress == pytest.approx(reward(prev, slow, (0, 0), None)[1]["progress"])  # speed alone earns nothing
    diving = flight(downrange_ft=1000.0, h_ft=30_000.0 - 100.0, vt_fps=702.0)
    assert reward(prev, diving, (0, 0), None)[1]["acceleration"] == pytest.approx(0.3 * 2.0)


def test_range_reward_penalties_by_hand() -> None:
    reward = RangeReward()
    cfg = reward.config
    now = flight(crossrange_ft=3280.84, course_error_rad=-0.1, p=0.2, r=-0.1, beta_rad=0.02)
    value, terms = reward(now, now, (0.0, 0.0), "alpha")
    assert terms["crossrange"] == pytest.approx(cfg.crossrange_weight * 3280.84 * FT_TO_M / 1000.0)
    assert terms["rates"] == pytest.approx(cfg.rate_weight * 0.05)
    assert terms["termination"] == cfg.envelope_penalty
    assert value == pytest.approx(-(terms["crossrange"] + 0.1 * cfg.course_error_weight + terms["rates"]
                                    + 0.02 * cfg.sideslip_weight + cfg.envelope_penalty))
    assert reward(now, now, (0.0, 0.0), "ground")[1]["termination"] == 0.0


def test_range_margin_penalty_grows_toward_the_envelope() -> None:
    reward = RangeReward()
    margin = [reward(flight(), flight(mach=m), (0, 0), None)[1]["margin"] for m in (0.85, 0.90, 0.925, 0.95, 0.99)]
    assert margin == pytest.approx([0.0, 0.0, 0.5, 1.0, 1.0])
    assert reward(flight(), flight(alpha_rad=math.radians(-8.0)), (0, 0), None)[1]["margin"] == pytest.approx(0.5)


def test_rewards_by_name_and_unknown() -> None:
    assert isinstance(make_reward("paper"), PaperReward)
    assert make_reward("range", crossrange_weight=2.0).config.crossrange_weight == 2.0
    with pytest.raises(UnknownRewardError, match="unknown reward 'speed'; valid: paper, range, glide"):
        make_reward("speed")


def test_glide_reward_pays_range_less_its_energy_at_the_reference_ratio() -> None:
    reward = GlideReward(GlideRewardConfig(potential="linear"))
    k, c = reward.config.glide_ratio, reward.config.crossrange_weight
    prev = flight(downrange_ft=0.0, crossrange_ft=100.0, h_ft=30_000.0)
    for glide_ratio in (8.0, 11.0, 14.0):
        now = flight(downrange_ft=1000.0, crossrange_ft=100.0, h_ft=30_000.0 - 1000.0 / glide_ratio)
        value = reward(prev, now, (0.0, 0.0), None)[0]
        assert value == pytest.approx(1000.0 * (1.0 - k / glide_ratio) * FT_TO_M / 1000.0, rel=1e-9, abs=1e-12)
    wider = flight(downrange_ft=1000.0, crossrange_ft=-400.0, h_ft=30_000.0 - 1000.0 / k)
    assert reward(prev, wider, (0, 0), None)[0] == pytest.approx(-c * 300.0 * FT_TO_M / 1000.0)


def test_glide_reward_forfeits_the_potential_at_any_end() -> None:
    reward = GlideReward()
    prev = flight(h_ft=30_000.0, vt_fps=700.0)
    now = flight(downrange_ft=70.0, h_ft=29_990.0, vt_fps=700.0)
    for end in ("alpha", "ground", "mach"):
        value, terms = reward(prev, now, (0, 0), end)
        assert terms["energy"] == pytest.approx(-reward.potential_ft(prev.energy_height_ft) * FT_TO_M / 1000.0)
        assert value == pytest.approx(70.0 * FT_TO_M / 1000.0 + terms["energy"])


def test_the_limit_potential_is_the_range_the_optimum_still_flies() -> None:
    from glider_rl.dynamics.optimal import limit

    reward = GlideReward()
    lc2 = limit("LC2")  # LC2's launch energy lies on LC1's limit: the two optima share their glide below it
    assert reward.potential_ft(flight(h_ft=35_000.0, vt_fps=lc2.schedule["tas_fps"].iloc[0]).energy_height_ft) \
        * FT_TO_M / 1000.0 == pytest.approx(lc2.range_km, rel=0.02)
    slope = (reward.potential_ft(21_000.0 + 10_400.0) - reward.potential_ft(21_000.0 + 8_400.0)) / 2_000.0
    assert 11.0 < slope < 13.0  # the optimum's own glide ratio at altitude (AERO.md: trimmed L/D 8.5-12)
    assert reward.potential_ft(0.0) == 0.0
    with pytest.raises(ValueError, match="unknown potential 'cubic'; valid: limit, linear"):
        GlideReward(GlideRewardConfig(potential="cubic"))
