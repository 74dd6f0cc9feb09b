"""The Glide rung: scored against the range limit, with curriculum starts along the optimal glide."""

from __future__ import annotations

import numpy as np
import pytest
from gymnasium.utils import seeding

from glider_rl.common.units import FT_TO_M, energy_height_ft
from glider_rl.controllers.lqr import make_lqr
from glider_rl.dynamics.optimal import limit
from glider_rl.envs.glide import GlideConfig, GlideEnv


@pytest.fixture(scope="module")
def env() -> GlideEnv:
    return GlideEnv()


def _fly(env: GlideEnv, policy, seed: int, **options) -> dict:
    obs, _ = env.reset(seed=seed, options=options or None)
    done, info = False, {}
    while not done:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        done = terminated or truncated
    return info


def test_the_score_is_the_range_over_the_limit(env) -> None:
    lqr = make_lqr("lqr-glide", "LC2")
    end = _fly(env, lambda obs: lqr(obs[:12]), 0)
    assert end["termination"] == "ground"
    assert end["score"] == pytest.approx(end["downrange_m"] / (limit("LC2").range_km * 1000.0), rel=1e-9)
    assert 0.88 < end["score"] < 0.95  # lqr-glide flies about 92 % of the limit (README)
    rng = np.random.default_rng(0)
    assert _fly(env, lambda obs: rng.uniform(-1.0, 1.0, 2), 1)["score"] == 0.0


def test_a_curriculum_start_lies_along_the_optimal_glide(env) -> None:
    _, info = env.reset(seed=2, options={"level": 1.0})
    path = limit("LC2").schedule
    t = info["start_share"] * path["t_s"].iloc[-1]
    assert 0.0 < info["start_share"] <= 1.0
    assert info["h_ft"] == pytest.approx(np.interp(t, path["t_s"], path["h_ft"]), abs=1.0)
    assert abs(info["mach"] - np.interp(t, path["t_s"], path["mach"])) <= 0.05 + 1e-3
    assert info["downrange_m"] == 0.0  # measured from the start
    assert env.reset(seed=2)[1]["h_ft"] == pytest.approx(35_000.0)  # level 0: the launch


def test_a_training_env_skips_the_solve() -> None:
    env = GlideEnv(glide=GlideConfig(score=False, episode_s=5.0, level=0.5))
    env.reset(seed=0)
    done = False
    while not done:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        done = terminated or truncated
    assert truncated and info["time_s"] == pytest.approx(5.0) and np.isnan(info["score"])


def test_every_curriculum_start_lies_inside_the_envelope(env) -> None:
    """The float at the end of the optimal glide flies alpha near 18 deg: its spread is kept inside the 20 deg."""
    for seed in range(40):
        _, info = env.reset(seed=seed, options={"level": 1.0})
        assert -10.0 < info["alpha_deg"] < 20.0 and 0.2 < info["mach"] < 0.95
    path = limit("LC2").schedule
    assert path["alpha_deg"].max() > 17.0  # what the margin is for


def test_a_glide_that_lands_off_course_scores_zero() -> None:
    """The course is 30 deg off the LQR's: it lands tens of km to the side, which is no range (glider-compare's
    success: within 1 km)."""
    env = GlideEnv(course_deg=30.0)
    lqr = make_lqr("lqr-glide", "LC2")
    end = _fly(env, lambda obs: lqr(obs[:12]), 0)
    assert end["termination"] == "ground" and abs(end["crossrange_m"]) > 10_000.0
    assert end["score"] == 0.0


def test_the_glide_reward_sums_to_the_range_less_the_start_energy() -> None:
    """The shaped reward's return telescopes: downrange less c |cross-range| less Phi(E) at the start, in km."""
    env = GlideEnv(reward="glide", glide=GlideConfig(score=False))
    cfg = env.reward_fn.config
    lqr = make_lqr("lqr-glide", "LC2")
    obs, info = env.reset(seed=0)
    start_ft = energy_height_ft(info["h_ft"], float(np.linalg.norm(info["state"][:3])))  # calm: airspeed = |U, V, W|
    total, done, steps = 0.0, False, 0
    while not done and steps < 600:
        obs, reward, terminated, truncated, info = env.step(lqr(obs[:12]) if steps < 300 else np.array([1.0, -1.0]))
        total, done, steps = total + reward, terminated or truncated, steps + 1
    assert terminated and info["termination"] != "ground"  # hard-over fins after 30 s leave the envelope
    expected = (info["downrange_m"] - cfg.crossrange_weight * abs(info["crossrange_m"])) / 1000.0 \
        - env.reward_fn.potential_ft(start_ft) * FT_TO_M / 1000.0
    assert total == pytest.approx(expected, rel=1e-9)


def test_the_launches_are_drawn_per_episode() -> None:
    env = GlideEnv(glide={"launches": ["LC1", "LC2"], "score": False})
    names = {env.reset(seed=seed)[1]["mach"] > 0.8 for seed in range(12)}  # LC1 launches at Mach 0.85, LC2 at 0.7
    assert names == {True, False}
    with pytest.raises(Exception, match="unknown launch condition 'LC9'"):
        GlideEnv(glide={"launches": ["LC9"]})


def test_the_conditions_are_drawn_per_episode() -> None:
    env = GlideEnv(glide={"conditions": ["calm", "random-wind+turbulence"], "score": False})
    drawn = {env.reset(seed=seed)[0] is not None and env.active_conditions.turbulence is not None for seed in range(12)}
    assert drawn == {True, False}
    with pytest.raises(Exception, match="unknown condition"):
        GlideEnv(glide={"conditions": ["stormy"]})


def test_a_launch_share_starts_that_share_of_episodes_at_the_launch_and_leaves_the_others_as_they_were() -> None:
    """launch_share 0.25: about a quarter of 80 level-1 episodes start at the launch itself (35,000 ft, LC2); the
    default draws no extra number, so a seed's starts without it are the ones it always gave."""
    shared = GlideEnv(glide=GlideConfig(level=1.0, score=False, launch_share=0.25))
    at_launch = [shared.reset(seed=seed)[1]["start_share"] == 0.0 for seed in range(80)]
    assert 12 <= sum(at_launch) <= 28  # binomial(80, 0.25): mean 20, sd 3.9
    assert shared.reset(seed=int(np.argmax(at_launch)))[1]["h_ft"] == pytest.approx(35_000.0)
    plain = GlideEnv(glide=GlideConfig(level=1.0, score=False))
    assert plain.reset(seed=3)[1]["start_share"] == seeding.np_random(3)[0].uniform(0.0, 1.0)  # the seed's first draw
    with pytest.raises(ValueError, match=r"launch_share must be in \[0, 1\], got 1.5"):
        GlideConfig(launch_share=1.5)
