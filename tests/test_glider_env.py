"""The Gymnasium env flying the real JSBSim glider: API, determinism, terminations, errors."""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import glider_rl
from glider_rl.common.units import M_TO_FT, RAD_TO_DEG
from glider_rl.controllers.lqr import make_lqr
from glider_rl.dynamics.trim import trim_glide
from glider_rl.envs.glider_env import Dispersion, GliderEnv
from glider_rl.sim import properties as prop
from glider_rl.sim.conditions import Conditions, Gust
from glider_rl.sim.launch import get_launch
from glider_rl.sim.simulator import GliderSim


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


_CUSTOM = {"altitude_ft": 20_000.0, "mach": 0.6, "alpha_deg": 3.0, "heading_deg": 90.0}


@pytest.mark.parametrize("kwargs", [
    {"observation": "state", "condition": "turbulence"},
    {"observation": "extended", "condition": "turbulence"},
    {"observation": "navigation", "condition": "turbulence"},
    {"dispersion": Dispersion(), "condition": "turbulence"},
    {"launch": _CUSTOM, "dispersion": Dispersion(), "observation": "extended", "render_mode": "rgb_array"},
], ids=["state", "extended", "navigation", "dispersion", "custom-launch-rendered"])
def test_check_env_passes_without_warnings(kwargs: dict) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(glider_rl.ENV_ID, **kwargs).unwrapped, skip_render_check="render_mode" not in kwargs)


@pytest.mark.parametrize(("condition", "dispersion"), [("calm", None), ("wind+turbulence+gusts", None),
                                                       ("turbulence", Dispersion())])
def test_a_seed_replays_bit_for_bit_after_other_flights(condition: str, dispersion, trim_fins) -> None:
    """A reused env that flew another seed first flies seed 3 exactly as a fresh one does."""
    acts = actions(trim_fins, 200)
    a = GliderEnv(launch="LC2", condition=condition, initial_fins=trim_fins, dispersion=dispersion)
    b = GliderEnv(launch="LC2", condition=condition, initial_fins=trim_fins, dispersion=dispersion)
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


def test_action_change_weight_charges_the_squared_fin_change_and_nothing_for_a_held_action(trim_fins) -> None:
    plain = GliderEnv(launch="LC2", reward="glide", initial_fins=trim_fins)
    smooth = GliderEnv(launch="LC2", reward="glide", initial_fins=trim_fins, action_change_weight=0.02)
    moved = (trim_fins[0] + 0.5, trim_fins[1] - 0.25)
    for env in (plain, smooth):
        env.reset(seed=3)
    for a, cost in ((trim_fins, 0.0), (moved, 0.02 * (0.5**2 + 0.25**2)), (moved, 0.0)):  # held, moved, held
        _, r_plain, _, _, _ = plain.step(np.array(a, dtype=np.float32))
        _, r_smooth, _, _, info = smooth.step(np.array(a, dtype=np.float32))
        assert r_smooth == pytest.approx(r_plain - cost, abs=1e-7)  # the same flight: only the charge differs
        assert info["reward_terms"]["action_change"] == pytest.approx(-cost, abs=1e-7)
    assert "action_change" not in plain.step(np.array(moved, dtype=np.float32))[4]["reward_terms"]


@pytest.mark.parametrize("uncertainty", ["none", "moderate"])
def test_low_altitude_appends_the_height_above_the_ground_as_the_altimeter_reads_it(trim_fins, uncertainty) -> None:
    """The channel is min(h above ground, 2,500 ft) of the sensed altitude (the barometric error carried over), the
    other channels as without it; at LC2's 35,000 ft it reads the top of its range."""
    low = replace(get_launch("LC2"), name="low", altitude_ft=1_200.0)
    env = GliderEnv(launch=low, observation="extended", low_altitude=True, uncertainty=uncertainty,
                    initial_fins=trim_fins)
    plain = GliderEnv(launch=low, observation="extended", uncertainty=uncertainty, initial_fins=trim_fins)
    assert env.observation_space.shape == (20,) and env.observation_space.high[-1] == 2_500.0
    obs = env.reset(seed=3)[0]
    readings = []
    for step in range(40):
        ref = plain.reset(seed=3)[0] if step == 0 else plain.step(np.array(trim_fins, dtype=np.float32))[0]
        assert np.array_equal(obs[:-1], ref)
        sensor_error_ft = obs[9] - env.sim.state_values()[9]
        assert obs[-1] == pytest.approx(env.sim.h_agl_ft + sensor_error_ft, abs=0.01)
        assert (sensor_error_ft == 0.0) == (uncertainty == "none")
        readings.append(float(obs[-1]))
        obs, *_ = env.step(np.array(trim_fins, dtype=np.float32))
    assert len(set(readings)) == 40 and max(readings) < 2_500.0  # it follows the flight, below the altimeter's top
    high = GliderEnv(launch="LC2", observation="extended", low_altitude=True)
    assert high.reset(seed=3)[0][-1] == 2_500.0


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
    with pytest.raises(ValueError, match=r"unknown condition 'fog'.*valid: calm, wind, random-wind, turbulence, gusts"):
        GliderEnv(condition="fog")
    with pytest.raises(ValueError, match="unknown reward 'x'; valid: paper, range, glide"):
        GliderEnv(reward="x")
    with pytest.raises(ValueError, match="unknown observation 'pixels'; valid: state, extended, navigation"):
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


def test_navigation_observation_is_the_cross_range_integral_lqr_integral_keeps() -> None:
    """obs 19 sums the cross-range times the step over the steps before: what LQRController holds before each call,
    so the demonstrator's law is a function of the observation. A reset clears it."""
    env = GliderEnv(launch="LC2", observation="navigation", condition="wind")
    controller = make_lqr("lqr-integral", "LC2")
    obs, info = env.reset(seed=0)
    assert obs.shape == (20,) and obs[19] == 0.0
    expected = 0.0
    for _ in range(300):
        assert obs[19] == pytest.approx(controller._y_int, rel=1e-5, abs=0.05)
        assert obs[19] == pytest.approx(expected, rel=1e-5, abs=0.05)
        expected += info["crossrange_m"] * M_TO_FT * env.dt_s
        obs, _, terminated, _, info = env.step(controller(obs))
        assert not terminated
    assert obs[19] < -3_000.0  # the 20 kt crosswind has pushed it left for 30 s: the integral is not idle
    obs, _ = env.reset(seed=0)
    assert obs[19] == 0.0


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


def test_stable_baselines3_td3_trains_on_what_the_env_returns() -> None:
    """SB3's buffer holds the env's own transitions (same reset, same reward), and its actor learns.

    Under VecNormalize, as the README says: on the raw observation (altitude 3.5e4 ft) the actor's
    tanh saturates and its weights do not move at all.
    """
    import torch
    from stable_baselines3 import TD3
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    def make() -> GliderEnv:
        return GliderEnv(launch="LC2", reward="range", max_flight_time_s=20.0)

    model = TD3("MlpPolicy", VecNormalize(DummyVecEnv([make])), learning_starts=100, train_freq=1, seed=0,
                device="cpu", policy_kwargs={"net_arch": [32, 32]})
    before = [p.detach().clone() for p in model.actor.parameters()]
    model.learn(total_timesteps=300)
    buffer = model.replay_buffer  # VecNormalize stores the original observations and rewards
    replay = make()
    obs, _ = replay.reset(seed=0)
    np.testing.assert_array_equal(buffer.observations[0, 0], obs)
    _, reward, *_ = replay.step(buffer.actions[0, 0])
    assert buffer.rewards[0, 0] == pytest.approx(reward, rel=1e-6)
    assert buffer.pos == 300
    moved = min(float((p - q).abs().max()) for p, q in zip(model.actor.parameters(), before, strict=True))
    assert moved > 1e-3 and all(bool(torch.isfinite(p).all()) for p in model.actor.parameters())


VEC_ENV_SCRIPT = """
import numpy as np
import glider_rl
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import SubprocVecEnv

if __name__ == "__main__":
    vec = make_vec_env("glider_rl/VTailGlider-v0", n_envs=2, seed=3, vec_env_cls=SubprocVecEnv,
                       env_kwargs={"launch": "LC2", "max_flight_time_s": 5.0})
    obs = vec.reset()
    obs, rewards, dones, infos = vec.step(np.zeros((2, 2), dtype=np.float32))
    frames = vec.get_images()
    print(obs.shape, rewards.shape, int(dones.sum()), [f.shape for f in frames], round(float(obs[0, 9]), 1))
    vec.close()
"""


def test_make_vec_env_with_the_id_and_subprocesses(tmp_path) -> None:
    """A user's script: SB3 passes render_mode="rgb_array" and each subprocess renders its own frame."""
    import subprocess
    import sys

    script = tmp_path / "vec.py"
    script.write_text(VEC_ENV_SCRIPT)
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    line = done.stdout.strip().splitlines()[-1]
    assert line.startswith("(2, 12) (2,) 0 [(360, 960, 3), (360, 960, 3)]"), line
    assert 34_990.0 < float(line.rsplit(" ", 1)[1]) <= 35_000.0  # a tenth of a second below the launch


def _ground_share(frame: np.ndarray) -> float:
    """The ground's share of the attitude view (the frame's left third): ground / (ground + sky) pixels."""
    from glider_rl.envs.render import GROUND_RGB, SKY_RGB

    view = frame[:, : frame.shape[1] // 3].reshape(-1, 3)
    ground = np.all(view == GROUND_RGB, axis=1).sum()
    sky = np.all(view == SKY_RGB, axis=1).sum()
    return ground / (ground + sky)


def test_render_frame_shows_the_attitude() -> None:
    """Level: the horizon halves the view; 20 deg nose down: it rises 2/3 of a half-height (ground 5/6)."""
    from glider_rl.envs.render import FRAME_SHAPE

    level = GliderEnv(launch="LC2", render_mode="rgb_array")
    level.reset(seed=0)
    frame = level.render()
    assert frame.shape == FRAME_SHAPE and frame.dtype == np.uint8
    theta = level.sim.state()[4]
    assert _ground_share(frame) == pytest.approx(0.5 - math.degrees(theta) / 60.0, abs=0.02)  # nose up: less ground
    dive = GliderEnv(launch={"altitude_ft": 30_000.0, "mach": 0.7, "alpha_deg": 0.0, "gamma_deg": -20.0},
                     render_mode="rgb_array")
    dive.reset(seed=0)
    assert _ground_share(dive.render()) == pytest.approx(5.0 / 6.0, abs=0.02)
    assert GliderEnv(launch="LC2").render() is None  # no render mode: nothing, as Gymnasium expects
    with pytest.raises(ValueError, match="render_mode 'human' is not supported"):
        GliderEnv(render_mode="human")


def test_a_reused_frame_is_a_fresh_frame_and_costs_a_fraction_of_one() -> None:
    """The blitted figure draws what a figure built for the same history draws, pixel for pixel, at a small
    fraction of its cost (issue 27: a new figure per frame cost about 0.25 s, a reused one about 20 ms); the axes
    keep fixed minimum spans and plain tick labels, so metre-scale noise never fills them. The two costs are timed
    in alternating rounds, best of each, so a loaded machine slows both sides alike."""
    import time

    from glider_rl.controllers.lqr import make_lqr
    from glider_rl.envs.render import FlightPicture

    env = GliderEnv(launch="LC2", render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    policy = make_lqr("lqr", "LC2")
    env.render()
    for _ in range(60):
        obs, *_ = env.step(policy(obs))
        frame = env.render()
    reused, fresh = [], []
    for _ in range(5):
        obs, *_ = env.step(policy(obs))
        began = time.perf_counter()
        frame = env.render()
        reused.append(time.perf_counter() - began)
        began = time.perf_counter()
        built = FlightPicture(list(env._picture.history)).frame()
        fresh.append(time.perf_counter() - began)
    np.testing.assert_array_equal(frame, built)
    assert min(reused) < 0.3 * min(fresh), (min(reused), min(fresh))
    track = env._picture._track_ax
    assert track.get_ylim() == (-0.5, 0.5) and not track.yaxis.get_major_formatter().get_offset()


def test_record_video_writes_the_frames_at_the_control_rate(tmp_path) -> None:
    from gymnasium.wrappers import RecordVideo

    from glider_rl.envs.render import FRAME_SHAPE

    env = RecordVideo(gym.make(glider_rl.ENV_ID, launch="LC2", max_flight_time_s=1.0, render_mode="rgb_array"),
                      str(tmp_path / "videos"), episode_trigger=lambda episode: True, disable_logger=True)
    env.reset(seed=0)
    done = False
    while not done:
        *_, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))
        done = terminated or truncated
    env.close()
    videos = list((tmp_path / "videos").glob("*.mp4"))
    assert len(videos) == 1
    from moviepy import VideoFileClip

    with VideoFileClip(str(videos[0])) as clip:  # the env's frames, at the control rate: 11 frames of 1.1 s
        assert tuple(clip.size) == (FRAME_SHAPE[1], FRAME_SHAPE[0]) and clip.fps == pytest.approx(10.0)
        assert clip.duration == pytest.approx(1.1, abs=0.15)
        middle = clip.get_frame(0.5)
    assert middle.std() > 10.0  # a picture, not a blank frame


def test_stepping_after_the_end_raises() -> None:
    env = GliderEnv(launch="LC2", max_flight_time_s=0.2)
    env.reset(seed=0)
    env.step(np.zeros(2))
    *_, truncated, _ = env.step(np.zeros(2))
    assert truncated
    with pytest.raises(RuntimeError, match=r"the episode has ended \(truncated\); call reset\(\) before step\(\)"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    assert env.step(np.zeros(2))[3] is False


def test_exclude_position_drops_north_and_east() -> None:
    full, blind = GliderEnv(launch="LC2", observation="extended"), GliderEnv(launch="LC2", observation="extended",
                                                                           exclude_position=True)
    assert blind.observation_space.shape == (17,)
    for env in (full, blind):
        env.reset(seed=0)
    for _ in range(5):
        a, b = full.step(np.zeros(2))[0], blind.step(np.zeros(2))[0]
    np.testing.assert_array_equal(b, np.delete(a, [10, 11]))
    assert abs(a[10]) > 300.0  # the glider has moved north: the dropped values were not zeros


def test_flightgear_output_streams_the_glider_position() -> None:
    """JSBSim's own FlightGear packet (FGNetFDM, version 24, big-endian): longitude, latitude (rad), altitude (m)."""
    import socket
    import struct

    receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    receiver.bind(("127.0.0.1", 0))
    receiver.settimeout(10.0)
    env = GliderEnv(launch={"altitude_ft": 30_000.0, "mach": 0.7, "alpha_deg": 0.0, "latitude_deg": 45.0,
                            "longitude_deg": 7.0}, flightgear_port=receiver.getsockname()[1])
    env.reset(seed=0)
    for _ in range(3):
        env.step(np.zeros(2))
    packet = receiver.recv(4096)
    receiver.close()
    version, _, lon, lat, alt = struct.unpack(">II3d", packet[:32])
    assert version == 24
    assert math.degrees(lon) == pytest.approx(7.0, abs=0.01) and math.degrees(lat) == pytest.approx(45.0, abs=0.01)
    assert alt == pytest.approx(env.sim.state()[9] * 0.3048, abs=50.0)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"launch": {"altitude_ft": -5.0, "mach": 0.7, "alpha_deg": 0.0}}, "altitude_ft -5 is outside 0..60000 ft"),
    ({"launch": {"altitude_ft": 30_000.0, "mach": 5.0, "alpha_deg": 0.0}}, "mach 5 is outside the aero tables"),
    ({"launch": {"altitude_ft": 30_000.0, "mach": 0.0, "alpha_deg": 0.0}}, "mach 0 is outside the aero tables"),
    ({"launch": {"altitude_ft": float("nan"), "mach": 0.7, "alpha_deg": 0.0}}, "altitude_ft must be finite"),
    ({"reward": 5}, "reward must be a name (paper, range, glide) or a callable"),
    ({"dispersion": "yes"}, "dispersion must be a Dispersion or None, got 'yes'"),
    ({"max_flight_time_s": 0.0}, "max_flight_time_s must be a positive number, got 0.0"),
    ({"low_altitude": "no"}, "low_altitude must be true or false, got 'no'"),
    ({"exclude_position": 1}, "exclude_position must be true or false, got 1"),
    ({"flightgear_port": 0}, "flightgear_port must be an integer port 1-65535, got 0"),
])
def test_bad_arguments_are_refused_at_construction(kwargs, message) -> None:
    with pytest.raises(ValueError, match=re.escape(message)):
        GliderEnv(**kwargs)


@pytest.mark.parametrize("reward", ["paper", "range"])
def test_a_nonfinite_end_returns_no_nan(reward: str) -> None:
    """A NaN wind makes JSBSim's state NaN: the step ends as nonfinite with a finite observation and reward."""
    env = GliderEnv(launch="LC2", observation="extended", reward=reward)
    first, _ = env.reset(seed=0)
    env.sim.set(prop.WIND_NORTH_FPS, math.nan)
    obs, value, terminated, _, info = env.step(np.zeros(2))
    assert terminated and info["termination"] == "nonfinite" and math.isnan(info["state"][0])
    assert np.isfinite(obs).all() and math.isfinite(value)
    assert obs[0] == first[0] and obs[9] == first[9]  # NaN states keep the last finite value


@pytest.mark.parametrize("reward", ["paper", "range"])
def test_a_runaway_step_reports_the_last_flight_inside_the_bounds(reward: str) -> None:
    """A 1e5 ft/s wind throws the airframe out of the state bounds within one step: the end is state_bounds, and
    the range and reward come from the last state inside them, not from the hundreds of metres it jumped."""
    env = GliderEnv(launch="LC2", reward=reward)
    _, start = env.reset(seed=0)
    env.sim.set(prop.WIND_NORTH_FPS, 1e5)
    _, value, terminated, _, info = env.step(np.zeros(2))
    assert terminated and info["termination"] == "state_bounds"
    assert abs(info["state"][10]) > 1_000.0  # the raw state did run away (north, ft)
    assert info["downrange_m"] == start["downrange_m"] and abs(value) < 1e4


def test_an_unknown_aircraft_names_its_path() -> None:
    with pytest.raises(FileNotFoundError, match=r"aircraft file not found: .*no_such_glider\.xml"):
        GliderEnv(aircraft="no_such_glider")


def test_a_reset_option_launch_outside_the_envelope_is_refused() -> None:
    env = GliderEnv(launch="LC2")
    with pytest.raises(ValueError, match=r"launch custom: mach 1\.5 is outside"):
        env.reset(seed=0, options={"launch": {"altitude_ft": 30_000.0, "mach": 1.5, "alpha_deg": 0.0}})
