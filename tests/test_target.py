"""The target task: aim points in the footprint, what the observation says of them, the miss on the WGS84 ground."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from geographiclib.geodesic import Geodesic
from gymnasium.utils.env_checker import check_env

import glider_rl
from glider_rl.dynamics.footprint import FootprintConfig
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.reward import Flight
from glider_rl.envs.target import TargetConfig, TargetEnv
from glider_rl.sim import properties as prop

TARGET = TargetConfig(footprint=FootprintConfig(bearings=8, nodes=30))  # test_footprint's: one solve per session


@pytest.fixture(scope="module")
def env() -> TargetEnv:
    return TargetEnv(launch="LC2", target=TARGET)


def test_the_target_env_is_registered_and_passes_gymnasiums_checker() -> None:
    made = gym.make(glider_rl.TARGET_ENV_ID, launch="LC2", target=TARGET)
    assert isinstance(made.unwrapped, TargetEnv)
    check_env(made.unwrapped, skip_render_check=True)
    assert made.observation_space.shape == (22,)  # the extended glide observation and three target channels


def test_a_given_aim_point_is_observed_as_distance_bearing_and_energy_margin(env) -> None:
    calm = env.footprint_of()
    ahead = 0.5 * calm.range_at(0.0)
    obs, info = env.reset(seed=1, options={"aim": {"downrange_m": ahead, "crossrange_m": 0.0}})
    distance_ft, bearing, margin_ft = obs[-3:].tolist()
    assert distance_ft * 0.3048 == pytest.approx(ahead, rel=1e-4)
    assert abs(bearing) < math.radians(0.5)  # straight ahead along the launch track
    assert margin_ft * 0.3048 == pytest.approx(calm.range_at(0.0) - ahead, rel=1e-3)  # at launch: the footprint's
    assert info["aim_range_share"] == pytest.approx(0.5) and info["aim_reachable"] is True
    _, info = env.reset(seed=1, options={"aim": {"downrange_m": 0.0, "crossrange_m": -ahead}})
    assert env.reset(seed=1, options={"aim": {"downrange_m": 0.0, "crossrange_m": -ahead}})[0][-2] == pytest.approx(
        -math.pi / 2, abs=0.01)  # to the left


def test_drawn_aim_points_leave_the_glide_tasks_scenario_as_it_was(env) -> None:
    glide = GliderEnv(launch="LC2", observation="extended", condition="random-wind")
    windy = TargetEnv(launch="LC2", target=TARGET, condition="random-wind")
    shares = []
    for seed in range(6):
        obs, info = windy.reset(seed=seed)
        base_obs, base_info = glide.reset(seed=seed)
        assert np.array_equal(obs[:-3], base_obs) and info["jsbsim_seed"] == base_info["jsbsim_seed"]
        assert info["wind_kt"] == base_info["wind_kt"]
        again = windy.reset(seed=seed)[1]
        assert (again["aim_downrange_m"], again["aim_crossrange_m"]) == (info["aim_downrange_m"],
                                                                          info["aim_crossrange_m"])
        shares.append(info["aim_range_share"])
    assert all(0.15 <= s <= 0.90 for s in shares) and len(set(shares)) == 6


def test_an_aim_point_beyond_the_footprint_is_reported_unreachable(env) -> None:
    side = env.footprint_of().range_at(math.pi / 2)
    assert env.reset(seed=0, options={"aim": {"downrange_m": 0.0, "crossrange_m": 1.05 * side}})[1][
        "aim_reachable"] is False
    assert env.reset(seed=0, options={"aim": {"downrange_m": 0.0, "crossrange_m": 0.95 * side}})[1][
        "aim_reachable"] is True
    with pytest.raises(ValueError, match="the aim point must be finite"):
        env.reset(seed=0, options={"aim": {"downrange_m": math.nan, "crossrange_m": 0.0}})


def test_the_miss_is_the_wgs84_geodesic_from_jsbsims_latitude_and_longitude() -> None:
    env = TargetEnv(launch={"altitude_ft": 35_000.0, "mach": 0.7, "alpha_deg": 2.0, "latitude_deg": 45.0,
                            "heading_deg": 30.0}, target=TARGET)
    env.reset(seed=2, options={"aim": {"downrange_m": 3000.0, "crossrange_m": 1000.0}})
    for _ in range(10):
        _, _, _, _, info = env.step(np.zeros(2))
    lat, lon = (math.degrees(env.sim.get(name)) for name in (prop.LAT_GEOD_RAD, prop.LONG_GC_RAD))
    aim_lat, aim_lon = (math.degrees(a) for a in env.sim.geodetic_of(
        *_north_east(3000.0 / 0.3048, 1000.0 / 0.3048, math.radians(30.0))))
    expected = Geodesic.WGS84.Inverse(lat, lon, aim_lat, aim_lon)["s12"]
    assert info["miss_m"] == pytest.approx(expected, abs=1e-6)
    # The launch's local frame (P_N, P_E) holds the launch latitude's scales; a point 3 km away at 45 deg N has
    # meridians closer by 1e-4 (the convergence, tan(lat) dlat): the ellipsoid's distance is that much shorter.
    assert info["miss_m"] == pytest.approx(info["target_distance_m"], rel=3e-4)
    assert info["miss_m"] < info["target_distance_m"] - 0.05
    assert 1000.0 < info["miss_m"] < 3000.0  # a second of flight closes on the aim point


def _north_east(along_ft: float, across_ft: float, course: float) -> tuple[float, float]:
    return (along_ft * math.cos(course) - across_ft * math.sin(course),
            along_ft * math.sin(course) + across_ft * math.cos(course))


def test_the_reward_is_progress_then_a_hit_or_an_envelope_penalty(env) -> None:
    env.reset(seed=0, options={"aim": {"downrange_m": 10_000.0, "crossrange_m": 0.0}})
    start = Flight(0, 0, 0, 1000.0, 0.0, 0.0, 0.0, 600.0, 0.0, 0.0, 0.6)
    halfway = start._replace(downrange_ft=5000.0 / 0.3048)
    on_target = start._replace(downrange_ft=10_000.0 / 0.3048, h_ft=0.0)
    reward, terms = env._reward(start, halfway, (0.0, 0.0), None)
    assert terms == {"progress": pytest.approx(0.5), "hit": 0.0, "envelope": 0.0} and reward == pytest.approx(0.5)
    reward, terms = env._reward(halfway, on_target, (0.0, 0.0), "ground")
    assert terms["hit"] == pytest.approx(10.0) and reward == pytest.approx(10.5)
    short = on_target._replace(downrange_ft=9900.0 / 0.3048)  # 100 m short: exp(-1) of the hit
    assert env._reward(halfway, short, (0.0, 0.0), "ground")[1]["hit"] == pytest.approx(10.0 / math.e)
    assert env._reward(start, halfway, (0.0, 0.0), "alpha")[1]["envelope"] == -10.0
