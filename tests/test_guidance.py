"""Guidance to a ground point: the LQR steered onto a heading, the reach table, the energy law flown to aim points."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.common.units import FT_TO_M, wrap_pi
from glider_rl.controllers.guidance import (
    EnergyGuidance,
    FinalApproach,
    FinalApproachConfig,
    WindEstimator,
    make_guidance,
)
from glider_rl.controllers.lqr import make_lqr
from glider_rl.dynamics.footprint import FootprintConfig
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.target import TargetConfig, TargetEnv
from glider_rl.evaluation.rollout import fly

TARGET = TargetConfig(footprint=FootprintConfig(bearings=8, nodes=30))  # test_footprint's: one solve per session


@pytest.fixture(scope="module")
def env() -> TargetEnv:
    return TargetEnv(launch="LC2", target=TARGET)


@pytest.fixture(scope="module")
def guidance(env) -> EnergyGuidance:
    return make_guidance("energy", "LC2", env.sim)


def _fly_to(env: TargetEnv, guidance, share: float, bearing_deg: float) -> dict:
    """A calm glide to the aim point at ``share`` of the footprint's range at ``bearing_deg``: its last info."""
    reach = share * env.footprint_of().range_at(math.radians(bearing_deg))
    aim = {"downrange_m": reach * math.cos(math.radians(bearing_deg)),
           "crossrange_m": reach * math.sin(math.radians(bearing_deg))}
    obs, _ = env.reset(seed=0, options={"aim": aim})
    guidance.reset()
    while True:
        obs, _, terminated, truncated, info = env.step(guidance(obs))
        if terminated or truncated:
            return info


def test_a_steered_lqr_holds_a_new_heading_in_heading_mode() -> None:
    env = GliderEnv(launch="LC2")
    lqr = make_lqr("lqr-glide", "LC2", sim=env.sim)
    lqr.steer(math.radians(30.0))  # heading mode: no cross-range from the launch line to fight
    obs, _ = env.reset(seed=0)
    for _ in range(900):
        obs, _, terminated, _, info = env.step(lqr(obs))
        assert not terminated
    assert math.degrees(obs[5]) == pytest.approx(30.0, abs=1.0)
    assert info["crossrange_m"] > 5_000.0  # it really turned away from the course (10 km in 90 s)
    lqr.steer(0.0, (0.0, 0.0))  # back to the design: the course through the launch point


def test_the_last_leg_turns_its_heading_command_at_its_rate_from_the_heading_flown(env) -> None:
    # the floor starts the leg wherever the aim point is: here 90 deg right of the nose (100 km away, so that the
    # path pointed at it is a glide's). A step of the command to it (clipped to 15 deg) saturated the fins into an
    # alpha exit in turbulence
    config = FinalApproachConfig()
    final = FinalApproach(config, WindEstimator(10.0, 0.1), 0.1)
    lqr = make_lqr("lqr-glide", "LC2", sim=env.sim)
    obs, _ = env.reset(seed=0, options={"aim": {"downrange_m": 0.0, "crossrange_m": 100_000.0}})
    psi0, commands = float(obs[5]), []
    for _ in range(8):  # 12 deg at 15 deg/s: inside the 15 deg of heading error handed to the LQR
        x = obs.tolist()
        final(lqr, x, 600.0, x[5] + x[-2])  # the aim point's bearing: the heading (calm, no crab) plus its channel
        commands.append(lqr.course_rad)
        obs, *_ = env.step(lqr(obs))
    step = math.radians(config.heading_rate_dps) * 0.1
    turns = wrap_pi(np.diff([psi0, *commands]))
    assert np.all(np.abs(turns) <= step + 1e-9)
    assert turns.sum() == pytest.approx(8 * step, rel=1e-6)  # turning right at the rate, toward the aim point


def test_the_reach_table_is_the_inner_loops_own_glide(env, guidance) -> None:
    table = guidance._table
    glide = fly(GliderEnv(launch="LC2"), make_lqr("lqr-glide", "LC2"), seed=0)
    assert table["distance_ft"][-1] * 0.3048 / 1000.0 == pytest.approx(glide.summary.range_km, rel=0.01)
    assert np.all(np.diff(table["distance_ft"]) >= 0.0)  # higher is further
    assert table["distance_ft"][0] == pytest.approx(0.0, abs=1.0)


def test_unknown_guidance_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown guidance 'pid'; valid: energy, energy-lqg, mpc, mpc-lqg"):
        make_guidance("pid", "LC2")


@pytest.mark.parametrize(("share", "bearing_deg"), [(0.6, 0.0), (0.5, 135.0)])
def test_energy_guidance_lands_on_an_aim_point_inside_the_footprint(env, guidance, share, bearing_deg) -> None:
    # 0.6 ahead was among the seven tuning points; 135 deg behind to the right was not (both under 1 m here)
    info = _fly_to(env, guidance, share, bearing_deg)
    assert info["termination"] == "ground"
    assert info["miss_m"] < 15.0  # issue 25's CEP50 goal, on one calm glide
    assert guidance.final  # it ended on the last leg
    assert math.hypot(*guidance.wind_ne_fps) < 2.0  # calm air, estimated as calm


def test_a_glide_short_of_its_aim_point_stretches_it_on_the_final_approach(env, guidance) -> None:
    aim_m = 0.95 * env.footprint_of().range_at(0.0)  # straight ahead, beyond the inner loop's own glide
    assert aim_m - guidance.reach_ft(env.launch.altitude_ft) * FT_TO_M > 2_000.0
    info = _fly_to(env, guidance, 0.95, 0.0)  # the last leg starts at its floor, 250 m, and trades speed for range
    assert info["termination"] == "ground"
    assert info["miss_m"] < 15.0  # 12 m here


def test_model_predictive_guidance_re_plans_warm_and_lands_near_its_aim_point(env) -> None:
    mpc = make_guidance("mpc", "LC2", env.sim)
    info = _fly_to(env, mpc, 0.6, 45.0)  # 60 % of the footprint's range, 45 deg right (not a drawn aim point)
    assert info["termination"] == "ground"
    assert info["miss_m"] < 15.0  # issue 25's CEP50 goal (1.2 m here)
    assert mpc.final and mpc.failures == 0
    warm = mpc.solve_times_s[1:]  # the first plan starts cold
    assert len(warm) > 40  # every 10 s of a glide of about 570 s, to the final approach
    assert np.median(warm) < 0.2 * mpc.config.replan_s  # well under the interval (0.04-0.1 s on this machine)
