from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from glider_rl.cli import bands as cli
from glider_rl.common.units import FT_TO_M
from glider_rl.envs.reward import GlideReward, GlideRewardConfig
from glider_rl.evaluation.bands import bands, ending

SPEED_FPS, RATIO = 600.0, 10.0


def steady_glide(top_ft: float = 9_000.0, bottom_ft: float = 1_000.0, dt_s: float = 0.2) -> pd.DataFrame:
    """A straight glide at constant speed and glide ratio 10 (so its energy falls as its altitude does)."""
    t = np.arange(0.0, (top_ft - bottom_ft) * RATIO / SPEED_FPS + dt_s / 2, dt_s)
    x_ft = SPEED_FPS * t
    fins = np.where(np.arange(t.size) % 2 == 0, 0.1, -0.1)  # a chatter of 0.2 a step on each fin
    return pd.DataFrame({"t_s": t, "U_fps": SPEED_FPS, "V_fps": 0.0, "W_fps": 0.0, "h_ft": top_ft - x_ft / RATIO,
                         "downrange_m": x_ft * FT_TO_M, "crossrange_m": 0.0, "alpha_deg": 2.0, "mach": 0.55,
                         "rcf_cmd": fins, "lcf_cmd": -fins})


def test_bands_give_the_glide_ratio_time_and_downrange_of_each_altitude_band() -> None:
    table = bands(steady_glide(), band_ft=4_000.0)
    assert table.h_low_ft.tolist() == [8_000.0, 4_000.0, 0.0]  # from the top down
    assert table.glide_ratio.to_numpy() == pytest.approx(RATIO, rel=1e-9)
    assert table.time_s.sum() == pytest.approx(8_000.0 * RATIO / SPEED_FPS, abs=0.2)
    middle = table.iloc[1]  # 8,000 to 4,000 ft: 40,000 ft flown in 66.7 s
    assert middle.downrange_km == pytest.approx(4_000.0 * RATIO * FT_TO_M / 1000.0, abs=0.2 * SPEED_FPS * FT_TO_M / 1e3)
    assert middle.fin_change_per_step == pytest.approx(0.4)  # 0.2 on each of the two fins
    assert middle.alpha_deg_mean == 2.0 and middle.alpha_deg_std == 0.0


def test_a_glide_at_the_potentials_slope_wastes_nothing_and_forfeits_its_energy_left() -> None:
    at_slope = GlideReward(GlideRewardConfig(potential="linear", glide_ratio=RATIO))
    glide = steady_glide()
    assert bands(glide, reward=at_slope).shaped_km.to_numpy() == pytest.approx(0.0, abs=1e-9)
    end = ending(glide, reward=at_slope)
    left_ft = 1_000.0 + SPEED_FPS**2 / (2 * 32.174)
    assert end["end_energy_ft"] == pytest.approx(left_ft, rel=1e-3)
    assert end["forfeited_km"] == pytest.approx(RATIO * left_ft * FT_TO_M / 1000.0, rel=1e-3)
    assert end["return_km"] == pytest.approx(-end["forfeited_km"], abs=1e-9)
    steeper = GlideReward(GlideRewardConfig(potential="linear", glide_ratio=12.0))  # the glide is worse than 12
    assert bands(glide, reward=steeper).shaped_km.sum() == pytest.approx(-8_000.0 * 2.0 * FT_TO_M / 1000.0, rel=1e-3)


def test_bad_input_is_one_line_naming_the_file_and_exit_2(tmp_path, capsys) -> None:
    path = tmp_path / "not_a_trajectory.csv"
    steady_glide().drop(columns="mach").to_csv(path, index=False)
    assert cli.main([str(path)]) == 2
    assert capsys.readouterr().err.strip() == f"bands: error: {path}: not a glider-compare trajectory (missing mach)"
    steady_glide().to_csv(path, index=False)
    assert cli.main([str(path), "--band-ft", "0"]) == 2
    assert "band_ft must be a positive number of feet, got 0.0" in capsys.readouterr().err
    out = tmp_path / "bands.csv"
    assert cli.main([str(path), "--out", str(out)]) == 0
    assert pd.read_csv(out).trajectory.unique().tolist() == ["not_a_trajectory"]
