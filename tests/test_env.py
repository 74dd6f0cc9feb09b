"""The Gymnasium env flying the real JSBSim glider: API, determinism, terminations, errors."""

from __future__ import annotations

import math
import re
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import glider_rl
from glider_rl import properties as prop
from glider_rl.conditions import Conditions, Gust
from glider_rl.env import Dispersion, GliderEnv
from glider_rl.units import RAD_TO_DEG
from glider_rl.sim import GliderSim
from glider_rl.trim import trim_glide


@pytest.fixture(scope="module")
def trim_fins(sim: GliderSim) -> tuple[float, float]:
    trim = trim_glide(sim, "LC2")
    return trim.rcf_cmd_norm, trim.lcf_cmd_norm


def actions(fins: tuple[float, float], n: int, seed: int = 7) -> np.ndarray:
    """Small random fin commands around trim: exercises both fins without leaving the envelope."""
    rng = np.random.default_rng(seed)
    return (np.asarray(fins) + rng.normal(0.0, 0.05, size=(n, 2))).astype(np.float32)


def fly(env: gym.Env, seed: int, acts: np.ndarray) -> np.ndarray:
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in acts:
        obs, _, terminated, truncated, _ = env.step(a)
        assert not (terminated or truncated)
        out.append(obs)
    return np.array(out)


def test_registered_and_spaces() -> None:
    env = gym.make(glider_rl.ENV_ID, launch="LC2")
    assert isinstance(env.unwrapped, GliderEnv)
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    assert env.observation_space.shape == (12,) and env.observation_space.dtype == np.float32
    assert np.all(np.isfinite(env.observation_space.low)) and np.all(np.isfinite(env.observation_space.high))
    obs, info = env.reset(seed=0)
    assert obs[9] == pytest.approx(35_000.0) and info["mach"] == pytest.approx(0.7, abs=1e-6)


@pytest.mark.parametrize("observation", ["state", "extended"])
def test_check_env_passes_without_warnings(observation: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(GliderEnv(observation=observation, condition="turbulence"), skip_render_check=True)


@pytest.mark.parametrize("condition", ["calm", "turbulence", "wind+turbulence+gusts"])
def test_same_seed_same_observations(condition: str, trim_fins: tuple[float, float]) -> None:
    acts = actions(trim_fins, 200)
    a = GliderEnv(launch="LC2", condition=condition, initial_fins=trim_fins)
    b = GliderEnv(launch="LC2", condition=condition, initial_fins=trim_fins)
    fly(b, 99, acts[:50])  # b has flown before: a reset must forget it
    np.testing.assert_array_equal(fly(a, 3, acts), fly(b, 3, acts))


def test_different_seed_different_turbulence(trim_fins: tuple[float, float]) -> None:
    env = GliderEnv(launch="LC2", condition="turbulence", initial_fins=trim_fins)
    acts = actions(trim_fins, 100)
    first, second = fly(env, 1, acts), fly(env, 2, acts)
    assert np.abs(first[-1] - second[-1])[[0, 1, 2]].max() > 0.1  # ft/s of body velocity
    calm = fly(GliderEnv(launch="LC2", initial_fins=trim_fins), 1, acts)
    assert np.abs(first[-1] - calm[-1])[1] > 0.1


def test_paper_reward_terms_by_hand(trim_fins: tuple[float, float]) -> None:
    env = GliderEnv(launch="LC2", initial_fins=trim_fins)
    env.reset(seed=0)
    for a in actions(trim_fins, 20):
        env.step(a)
    before = env.sim.state_values()
    _, reward, _, _, info = env.step(np.array(trim_fins, dtype=np.float32))
    after = env.sim.state_values()
    p, q, r = (after[i] * RAD_TO_DEG for i in (6, 7, 8))
    dp, dq, dr = (abs(after[i] - before[i]) * RAD_TO_DEG for i in (6, 7, 8))
    x_ft = after[10]  # course north: downrange is north
    pen = abs(p) + abs(q) + abs(r) + dp + dq + dr + abs(p) + abs(q) + abs(r) + abs(after[11])
    expected = 1e-3 * x_ft**2 + (36_000.0 - after[9]) - pen
    assert reward == pytest.approx(expected, rel=1e-9)
    assert info["reward_terms"]["w5_dQ"] == pytest.approx(dq, rel=1e-9)
    assert info["downrange_m"] == pytest.approx(x_ft * 0.3048, rel=1e-12)


def test_nan_action_raises_and_leaves_state(trim_fins: tuple[float, float]) -> None:
    env = GliderEnv(launch="LC2", initial_fins=trim_fins)
    ref = GliderEnv(launch="LC2", initial_fins=trim_fins)
    env.reset(seed=0)
    ref.reset(seed=0)
    before = env.sim.state_values()
    with pytest.raises(ValueError, match="action component LCF is nan"):
        env.step(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="action component RCF is inf"):
        env.step([np.inf, 0.0])
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step(np.zeros(3))
    assert env.sim.state_values() == before
    a = np.array(trim_fins, dtype=np.float32)
    np.testing.assert_array_equal(env.step(a)[0], ref.step(a)[0])


def test_out_of_range_action_is_clipped(trim_fins: tuple[float, float]) -> None:
    env = GliderEnv(launch="LC2")
    env.reset(seed=0)
    env.step(np.array([5.0, -7.0]))
    assert env.sim.get(prop.RCF_CMD_NORM) == 1.0 and env.sim.get(prop.LCF_CMD_NORM) == -1.0


def test_unknown_names_raise_with_valid_list() -> None:
    with pytest.raises(ValueError, match="unknown launch condition 'LC3'; valid: LC1, LC2"):
        GliderEnv(launch="LC3")
    with pytest.raises(ValueError, match=r"unknown condition 'fog'.*valid: calm, wind, turbulence, gusts"):
        GliderEnv(condition="fog")
    with pytest.raises(ValueError, match="unknown reward 'x'; valid: paper, range"):
        GliderEnv(reward="x")
    with pytest.raises(ValueError, match="unknown observation 'pixels'; valid: state, extended"):
        GliderEnv(observation="pixels")
    with pytest.raises(ValueError, match="control_hz=7 must divide"):
        GliderEnv(control_hz=7)
    env = GliderEnv()
    with pytest.raises(ValueError, match="unknown launch condition 'LC9'"):
        env.reset(options={"launch": "LC9"})
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"wind": 3})


def test_neutral_fins_at_lc1_pitch_down_out_of_the_envelope() -> None:
    env = GliderEnv(launch="LC1")
    env.reset(seed=0)
    for _ in range(100):
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        if terminated:
            break
    assert terminated and not truncated
    assert info["termination"] == "alpha" and info["termination_value"] < -10.0
    assert 0.5 < info["time_s"] < 3.0


def test_truncated_at_max_flight_time(trim_fins: tuple[float, float]) -> None:
    env = GliderEnv(launch="LC2", initial_fins=trim_fins, max_flight_time_s=2.0, control_hz=20)
    env.reset(seed=0)
    flags = [env.step(np.array(trim_fins))[2:4] for _ in range(40)]
    assert flags[-1] == (False, True) and not any(t for f in flags[:-1] for t in f)


def test_custom_launch_dispersion_and_extended_observation() -> None:
    custom = {"altitude_ft": 20_000.0, "mach": 0.6, "alpha_deg": 3.0, "heading_deg": 90.0}
    env = GliderEnv(launch=custom, observation="extended", dispersion=Dispersion())
    obs, _ = env.reset(seed=5)
    launch = env.active_launch
    assert launch.altitude_ft != 20_000.0 and obs[9] == pytest.approx(launch.altitude_ft)
    assert obs[5] == pytest.approx(math.radians(launch.heading_deg), abs=1e-6)
    env.reset(seed=5)
    assert env.active_launch == launch
    obs, _, _, _, info = env.step(np.zeros(2))
    assert obs.shape == (19,)
    assert obs[12] == pytest.approx(math.radians(info["alpha_deg"]), rel=1e-5)
    assert info["crossrange_m"] == pytest.approx(-obs[10] * 0.3048, rel=1e-5)  # course east: right is south


def test_crosswind_drifts_and_gust_fires(trim_fins: tuple[float, float]) -> None:
    gusty = Conditions("gust", gust=Gust(start_s=1.0, magnitude_fps=20.0))
    env = GliderEnv(launch="LC2", condition=gusty, initial_fins=trim_fins)
    env.reset(seed=0)
    for _ in range(10):
        env.step(np.array(trim_fins))
    assert env.sim.get(prop.TOTAL_WIND_EAST_FPS) == 0.0
    for _ in range(30):
        env.step(np.array(trim_fins))
    assert env.sim.get(prop.TOTAL_WIND_EAST_FPS) == pytest.approx(-20.0, rel=1e-9)  # from the right: toward west
    windy = GliderEnv(launch="LC2", condition="wind", initial_fins=trim_fins)
    windy.reset(seed=0)
    for _ in range(100):
        *_, info = windy.step(np.array(trim_fins))
    assert info["crossrange_m"] < -10.0


def test_vector_envs_match_single_env(trim_fins: tuple[float, float]) -> None:
    kwargs = dict(launch="LC2", condition="turbulence", initial_fins=trim_fins)
    make = [lambda: gym.make(glider_rl.ENV_ID, **kwargs)] * 2
    acts = actions(trim_fins, 10)
    single = fly(GliderEnv(**kwargs), 11, acts)
    for vec in (gym.vector.SyncVectorEnv(make), gym.vector.AsyncVectorEnv(make)):
        obs, _ = vec.reset(seed=[11, 12])
        for a in acts:
            obs, *_ = vec.step(np.stack([a, a]))
        np.testing.assert_array_equal(obs[0], single[-1])
        assert not np.array_equal(obs[1], single[-1])
        vec.close()


def test_stable_baselines3_td3_learns_on_the_env() -> None:
    from stable_baselines3 import TD3

    env = GliderEnv(launch="LC2", reward="range", max_flight_time_s=20.0)
    model = TD3("MlpPolicy", env, learning_starts=100, train_freq=1, seed=0, device="cpu",
                policy_kwargs={"net_arch": [32, 32]})
    model.learn(total_timesteps=300)
    assert model.num_timesteps == 300
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert action.shape == (2,) and np.all(np.abs(action) <= 1.0)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"launch": {"altitude_ft": -5.0, "mach": 0.7, "alpha_deg": 0.0}}, "altitude_ft -5 is outside 0..60000 ft"),
    ({"launch": {"altitude_ft": 30_000.0, "mach": 5.0, "alpha_deg": 0.0}}, "mach 5 is outside the aero tables"),
    ({"launch": {"altitude_ft": 30_000.0, "mach": 0.0, "alpha_deg": 0.0}}, "mach 0 is outside the aero tables"),
    ({"launch": {"altitude_ft": float("nan"), "mach": 0.7, "alpha_deg": 0.0}}, "altitude_ft must be finite"),
    ({"reward": 5}, "reward must be a name (paper, range) or a callable"),
    ({"dispersion": "yes"}, "dispersion must be a Dispersion or None, got 'yes'"),
    ({"max_flight_time_s": 0.0}, "max_flight_time_s must be a positive number, got 0.0"),
])
def test_bad_arguments_are_refused_at_construction(kwargs, message) -> None:
    with pytest.raises(ValueError, match=re.escape(message)):
        GliderEnv(**kwargs)


def test_a_reset_option_launch_outside_the_envelope_is_refused() -> None:
    env = GliderEnv(launch="LC2")
    with pytest.raises(ValueError, match=r"launch custom: mach 1\.5 is outside"):
        env.reset(seed=0, options={"launch": {"altitude_ft": 30_000.0, "mach": 1.5, "alpha_deg": 0.0}})
