"""The observation layouts (named indices, bounds, the one mode check) and the network features read from them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.observations import (
    INDEX,
    OBSERVATIONS,
    bounds,
    check_observation,
    energy_height_of,
    feature_names,
    features,
    observation_names,
)


@pytest.mark.parametrize("observation", OBSERVATIONS)
def test_the_named_layout_is_the_env_s_observation(observation: str) -> None:
    """Every named index reads what the env's info says is there, and the bounds are the env's space."""
    env = GliderEnv(launch="LC2", observation=observation, condition="wind")
    obs, info = env.reset(seed=0)
    for _ in range(20):
        obs, *_, info = env.step(np.array([0.1, -0.05], dtype=np.float32))
    names = observation_names(observation)
    assert len(obs) == len(names) and names[:12] == ("U", "V", "W", "phi", "theta", "psi", "P", "Q", "R", "h",
                                                     "P_N", "P_E")
    assert obs[INDEX["h"]] == pytest.approx(info["h_ft"], rel=1e-6)
    low, high = bounds(observation)
    np.testing.assert_array_equal(env.observation_space.low, low.astype(np.float32))
    np.testing.assert_array_equal(env.observation_space.high, high.astype(np.float32))
    if observation != "state":
        assert math.degrees(obs[INDEX["alpha"]]) == pytest.approx(info["alpha_deg"], abs=1e-4)
        assert obs[INDEX["crossrange"]] == pytest.approx(info["crossrange_m"] / 0.3048, rel=1e-5)
        assert tuple(obs[[INDEX["prev_RCF"], INDEX["prev_LCF"]]]) == pytest.approx((0.1, -0.05))


def test_one_check_names_the_valid_modes() -> None:
    assert check_observation("extended") == "extended"
    with pytest.raises(ValueError, match="unknown observation 'pixels'; valid: state, extended, navigation"):
        check_observation("pixels")
    with pytest.raises(ValueError, match="unknown observation 'pixels'"):
        GliderEnv(observation="pixels")


def test_features_wrap_heading_and_rotate_position() -> None:
    obs = np.zeros(12, np.float32)
    obs[5], obs[10], obs[11] = 2 * math.pi - 0.1, 1000.0, -50.0
    x = features(obs, 0.0)
    assert x.shape == (11,) and x[5] == pytest.approx(-0.1, abs=1e-6) and x[10] == pytest.approx(-50.0)
    assert features(obs, math.pi / 2)[10] == pytest.approx(-1000.0, rel=1e-6)


def test_extended_features_end_with_the_energy_height() -> None:
    """alpha, beta, Mach, the course error, then h + V^2 / 2 g0 (ft): 600 ft/s at 10,000 ft is 15,594.4 ft."""
    obs = np.zeros(19, np.float32)
    obs[0], obs[1], obs[2], obs[9] = 480.0, 0.0, 360.0, 10_000.0  # |V| = 600 ft/s
    obs[12], obs[13], obs[14], obs[16] = 0.1, 0.02, 0.6, -0.05
    x = features(obs, 0.0)
    assert x.shape == (16,)
    np.testing.assert_allclose(x[11:15], [0.1, 0.02, 0.6, -0.05], rtol=1e-6)
    assert x[15] == pytest.approx(10_000.0 + 600.0**2 / (2 * 32.174), rel=1e-6)


@pytest.mark.parametrize(("h_ft", "low_ft"), [(10_000.0, 2_500.0), (420.0, 420.0)])
def test_navigation_features_end_with_the_integral_and_the_low_altitude(h_ft: float, low_ft: float) -> None:
    obs = np.zeros(20, np.float32)
    obs[0], obs[9], obs[19] = 600.0, h_ft, -1234.5
    x = features(obs, 0.0)
    assert x.shape == (len(feature_names("navigation")),) == (18,)
    np.testing.assert_array_equal(x[:16], features(obs[:19], 0.0))
    assert x[16:].tolist() == pytest.approx([-1234.5, low_ft])


@pytest.mark.parametrize(("h_ft", "low_ft"), [(10_000.0, 2_500.0), (420.0, 420.0)])
def test_target_features_end_with_the_aim_point_the_low_altitude_and_its_elevation(h_ft: float, low_ft: float) -> None:
    """The target task's 22 values: "extended" and its three channels; the features add the low altitude and the
    aim point's angle below the horizon, atan(h / distance)."""
    obs = np.zeros(22, np.float32)
    obs[0], obs[9], obs[19:] = 600.0, h_ft, [20_000.0, -0.3, 1_500.0]
    x = features(obs, 0.0)
    assert x.shape == (len(feature_names("extended", task="target")),) == (21,)
    np.testing.assert_array_equal(x[:16], features(obs[:19], 0.0))
    assert x[16:].tolist() == pytest.approx([20_000.0, -0.3, 1_500.0, low_ft, math.atan(h_ft / 20_000.0)], rel=1e-6)


def test_guidance_features_read_the_aim_point_the_energy_and_the_velocity_over_the_ground_not_the_attitude() -> None:
    """A commanding policy's 12 inputs: 600 ft/s over the ground, 60 ft/s of it down (path -0.0997 rad), pitched
    0.05 rad up and heading 0.2 rad right of a course 0.5 rad from north, its track 0.15 rad right of the course:
    a drift of -0.05 rad."""
    obs = np.zeros(22, np.float32)
    theta, psi = 0.05, 0.7
    down = (-math.sin(theta), 0.0, math.cos(theta))  # the body axes' down components at zero bank
    u, w = np.linalg.solve([[math.cos(theta), math.sin(theta)], [down[0], down[2]]], [math.sqrt(600**2 - 60**2), 60.0])
    obs[[0, 2, 4, 5, 9]] = u, w, theta, psi, 1_000.0
    obs[[INDEX["mach"], INDEX["course_error"]]] = 0.6, 0.15
    obs[19:] = 20_000.0, -0.3, 1_500.0
    x = features(obs, 0.5, guidance=True)
    names = feature_names("extended", task="target", guidance=True)
    assert x.shape == (len(names),) == (12,) and x.dtype == np.float32
    got = dict(zip(names, x.tolist(), strict=True))
    elevation, path = math.atan(1_000.0 / 20_000.0), -math.atan(60.0 / math.sqrt(600**2 - 60**2))
    expected = {"target_distance": 20_000.0, "target_bearing": -0.3, "energy_margin": 1_500.0, "low_altitude": 1_000.0,
                "aim_elevation": elevation, "h": 1_000.0, "energy_height": 1_000.0 + 600.0**2 / (2 * 32.174),
                "mach": 0.6, "speed": 600.0, "path_angle": path, "path_error": -elevation - path, "drift": -0.05}
    assert got == pytest.approx(expected, rel=1e-5, abs=1e-6)
    with pytest.raises(ValueError, match="guidance features need the target task's observation, got 19 values"):
        features(obs[:19], 0.5, guidance=True)


@pytest.mark.parametrize(("observation", "length"), [("extended", 17), ("navigation", 18), ("state", 10)])
def test_an_observation_without_position_is_refused_not_misread(observation: str, length: int) -> None:
    """exclude_position drops P_N, P_E: the cross-range cannot be formed, and a 17 is not a shorter 19."""
    env = GliderEnv(launch="LC2", observation=observation, exclude_position=True)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (length,)
    with pytest.raises(ValueError, match=f"features need a full observation of 12, 19, 20, 22 values .*got {length}"):
        features(obs, 0.0)


def test_the_energy_height_is_one_function_of_the_observation() -> None:
    obs = np.zeros((2, 19), np.float32)
    obs[:, 0], obs[:, 2], obs[:, INDEX["h"]] = 480.0, 360.0, [10_000.0, 0.0]
    np.testing.assert_allclose(energy_height_of(obs), [10_000.0 + 600.0**2 / (2 * 32.174), 600.0**2 / (2 * 32.174)])
    assert features(obs, 0.0)[:, feature_names("extended").index("energy_height")] == pytest.approx(
        energy_height_of(obs), rel=1e-7)
