"""The Heading rung: commands drawn through the episode, observed, and scored from the flown track."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.common.units import wrap_pi
from glider_rl.controllers.guidance import steer_heading
from glider_rl.controllers.lqr import make_lqr
from glider_rl.envs.heading import HeadingConfig, HeadingEnv


@pytest.fixture(scope="module")
def env() -> HeadingEnv:
    return HeadingEnv()


def test_commands_change_every_40_s_and_the_score_is_the_tracking_error_against_its_bounds(env) -> None:
    lqr, cfg = make_lqr("lqr", "LC2"), HeadingConfig()
    obs, info = env.reset(seed=3)
    commands, terms, done = {(info["course_command_deg"], info["mach_command"])}, [], False
    while not done:
        steer_heading(lqr, info["state"], math.radians(info["course_command_deg"]), 15.0)
        command = (info["course_command_deg"], info["mach_command"])
        obs, _, terminated, truncated, info = env.step(lqr(obs[:12]))
        done = terminated or truncated
        v_north, v_east = _ground_velocity(env)
        track = math.atan2(v_east, v_north)
        course_error = math.degrees(wrap_pi(math.radians(command[0]) - track))
        terms.append(0.5 * (max(0.0, 1 - abs(course_error) / cfg.course_bound_deg)
                            + max(0.0, 1 - abs(command[1] - info["mach"]) / cfg.mach_bound)))
        commands.add((info["course_command_deg"], info["mach_command"]))
    assert info["termination"] is None and len(terms) == 1200
    assert len(commands) == 3
    assert info["score"] == pytest.approx(np.mean(terms), abs=1e-6)
    assert 0.3 < info["score"] < 0.9  # the LQR tracks the course, not the Mach


def _ground_velocity(env: HeadingEnv) -> tuple[float, float]:
    from glider_rl.sim import properties as prop

    return env.sim.get(prop.V_NORTH_FPS), env.sim.get(prop.V_EAST_FPS)


def test_the_command_channels_are_the_command_minus_the_flight(env) -> None:
    obs, info = env.reset(seed=5, options={"level": 0.0})
    assert info["course_command_deg"] == pytest.approx(0.0) and info["mach_command"] == pytest.approx(0.7)
    assert obs[-2:] == pytest.approx([0.0, 0.0], abs=1e-6)
    obs, info = env.reset(seed=5, options={"level": 1.0})
    assert obs[-1] == pytest.approx(info["mach_command"] - info["mach"], abs=1e-5)
    assert math.degrees(obs[-2]) == pytest.approx(info["course_command_deg"], abs=1e-3)  # launched on course 0


def test_a_random_policy_scores_near_zero(env) -> None:
    rng = np.random.default_rng(0)
    env.reset(seed=1)
    done = False
    while not done:
        _, _, terminated, truncated, info = env.step(rng.uniform(-1.0, 1.0, 2))
        done = terminated or truncated
    assert info["termination"] in ("alpha", "beta") and info["score"] < 0.05
