"""The glide to a ground point: the point-mass plan lands on its aim point, inside its limits, and re-solves warm."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.dynamics.glide_to_point import GlideToPoint, PlannerConfig
from glider_rl.dynamics.polar import load_polar

CFG = PlannerConfig()


@pytest.fixture(scope="module")
def planner() -> GlideToPoint:
    return GlideToPoint(load_polar(), CFG)


@pytest.fixture(scope="module")
def launch_state(planner) -> np.ndarray:
    return np.array([0.0, 0.0, 35_000.0, 0.7 * planner.sound_speed_fps(35_000.0), 0.0, 0.0])  # LC2, level


@pytest.fixture(scope="module")
def plan(planner, launch_state):
    # 60 % of LC2's 140 km at 45 deg right: about 40 % of the energy to burn
    return planner.solve(launch_state, (190_000.0, 190_000.0), (0.0, 0.0))


def test_the_plan_touches_down_on_the_aim_point_with_its_reserve(plan) -> None:
    x, y = plan.touchdown_ft
    assert math.hypot(x - 190_000.0, y - 190_000.0) < 1.0
    assert plan.states[2, -1] == pytest.approx(CFG.reserve_ft, abs=1e-3)
    assert math.degrees(plan.states[5, -1]) > 20.0  # it turned toward the aim point off the course


def test_the_plan_keeps_its_bank_and_turn_rate_limits(plan) -> None:
    assert np.max(np.abs(plan.bank_rad)) <= math.radians(CFG.max_bank_deg) + 1e-6
    rate = np.diff(plan.states[5]) / np.diff(plan.t_s)  # the mean over each interval
    assert np.max(np.abs(rate)) <= math.radians(CFG.max_turn_rate_dps) * 1.001
    assert np.max(np.abs(plan.bank_rad[len(plan.bank_rad) // 2:])) < np.max(np.abs(plan.bank_rad))  # turns early


def test_a_re_plan_from_the_plans_own_state_agrees_and_starts_warm(planner, plan) -> None:
    again = planner.solve(plan.at(10.0), (190_000.0, 190_000.0), (0.0, 0.0), plan, 10.0)
    assert again.t_s[-1] == pytest.approx(plan.t_s[-1] - 10.0, rel=0.02)  # the same glide, 10 s on
    assert math.hypot(*(np.array(again.touchdown_ft) - (190_000.0, 190_000.0))) < 1.0
    assert again.iterations < plan.iterations


def test_an_aim_point_out_of_reach_gives_the_nearest_touchdown_not_an_error(planner, launch_state) -> None:
    far = planner.solve(launch_state, (600_000.0, 0.0), (0.0, 0.0))  # 183 km: 30 % beyond the limit
    x, y = far.touchdown_ft
    assert 120_000.0 / 0.3048 < x < 141_000.0 / 0.3048  # about the limit (141 km), short of it at the glide's speed
    assert abs(y) < 1.0
