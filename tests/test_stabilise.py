"""The Stabilise rung: the upset reaches JSBSim, an LQR recovers and holds the band, a random policy does not."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.controllers.lqr import make_lqr
from glider_rl.envs.stabilise import StabiliseConfig, StabiliseEnv


@pytest.fixture(scope="module")
def env() -> StabiliseEnv:
    return StabiliseEnv()


def _fly(env: StabiliseEnv, policy, seed: int, **options) -> tuple[dict, dict, list[bool]]:
    obs, start = env.reset(seed=seed, options=options or None)
    bands, done, info = [], False, {}
    while not done:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        bands.append(info["in_band"])
        done = terminated or truncated
    return start, info, bands


def test_the_drawn_upset_is_the_state_jsbsim_starts_from(env) -> None:
    _, info = env.reset(seed=4)
    upset, x = info["upset"], info["state"]
    assert math.degrees(x[3]) == pytest.approx(upset["roll_deg"], abs=0.01)
    assert [math.degrees(v) for v in x[6:9]] == pytest.approx([upset["p_dps"], upset["q_dps"], upset["r_dps"]],
                                                             abs=0.01)
    assert info["beta_deg"] == pytest.approx(upset["beta_deg"], abs=0.01)
    assert info["mach"] == pytest.approx(upset["mach"], abs=1e-3)
    assert abs(upset["roll_deg"]) <= 60.0 and abs(upset["roll_deg"]) > 1.0
    assert env.reset(seed=4)[1]["upset"] == upset  # a seed draws the same upset
    calm = env.reset(seed=4, options={"level": 0.0})[1]
    assert all(v == 0.0 for k, v in calm["upset"].items() if k not in ("mach", "altitude_ft", "alpha_deg", "gamma_deg"))


def test_an_lqr_recovers_from_upsets_and_holds_the_band(env) -> None:
    lqr = make_lqr("lqr", "LC2")
    for seed in (0, 2):
        lqr.reset()
        start, end, bands = _fly(env, lambda obs: lqr(obs[:12]), seed)
        assert abs(start["upset"]["roll_deg"]) > 40.0  # both are real upsets
        assert end["termination"] is None and end["time_s"] == pytest.approx(90.0)
        assert end["score"] >= 0.95
        hold = bands[300:]  # after the 30 s recovery at 10 Hz
        assert end["score"] == pytest.approx(sum(hold) / 600)
        assert not bands[0]  # the upset starts outside the band


def test_a_random_policy_scores_near_zero(env) -> None:
    rng = np.random.default_rng(0)
    _, end, _ = _fly(env, lambda obs: rng.uniform(-1.0, 1.0, 2), 1)
    assert end["termination"] in ("alpha", "beta") and end["score"] < 0.05
    assert end["reward_terms"]["envelope"] == -StabiliseConfig().envelope_penalty
