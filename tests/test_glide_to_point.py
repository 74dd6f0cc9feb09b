"""The glide to a ground point: the inner loop's flown glide as a model, and the plan on it to an aim point."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.common.units import FT_TO_M, energy_height_ft
from glider_rl.controllers.guidance import flown_glide_tables
from glider_rl.controllers.lqg import make_controller
from glider_rl.dynamics.glide_to_point import GlideToPoint, PlannerConfig
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.evaluation.rollout import fly
from glider_rl.sim.launch import get_launch

CFG = PlannerConfig()
AIM_FT = (190_000.0, 190_000.0)  # 82 km at 45 deg right: 60 % of LC2's footprint there, 40 % of the energy to burn


@pytest.fixture(scope="module")
def planner() -> GlideToPoint:
    lc = get_launch("LC2")
    return GlideToPoint(flown_glide_tables(make_controller("lqr-glide", lc), lc), CFG)


@pytest.fixture(scope="module")
def launch_state() -> np.ndarray:
    speed = 0.7 * load_polar().atmosphere(35_000.0)[1]  # LC2: Mach 0.7, level, on the course
    return np.array([0.0, 0.0, energy_height_ft(35_000.0, speed), 0.0])


@pytest.fixture(scope="module")
def plan(planner, launch_state):
    return planner.solve(launch_state, AIM_FT, (0.0, 0.0))


def test_the_flown_tables_are_the_lqrs_glide_and_a_turns_cost(planner) -> None:
    t = planner.tables
    assert np.all(np.diff(t.energy_ft) > 0.0)
    assert np.all((t.speed_fps > 550.0) & (t.speed_fps < 850.0))  # the best-glide schedule, 0.53-0.81 Mach
    # a coordinated point mass at best L/D has 1/2; the flown LQR's is near it, away from the launch's transient
    assert 0.5 < np.median(t.turn_factor) < 0.9
    assert np.all((t.turn_factor >= 0.0) & (t.turn_factor < 2.0))  # 1.6 at most, near Mach 0.8


def test_a_straight_plan_glides_as_far_as_the_lqr_flies(planner, launch_state) -> None:
    far = planner.solve(launch_state, (600_000.0, 0.0), (0.0, 0.0))  # 183 km: beyond reach, straight ahead
    flown = fly(GliderEnv(launch="LC2"), make_controller("lqr-glide", get_launch("LC2")), seed=0).summary.range_km
    assert far.touchdown_ft[0] * FT_TO_M / 1000.0 == pytest.approx(flown, rel=0.01)  # the nearest touchdown, no error
    assert abs(far.touchdown_ft[1]) < 1.0


def test_the_plan_touches_down_on_the_aim_point_turning_early(plan, planner) -> None:
    assert math.hypot(plan.touchdown_ft[0] - AIM_FT[0], plan.touchdown_ft[1] - AIM_FT[1]) < 1.0
    assert plan.states[2, -1] == pytest.approx(planner.tables.touchdown_energy_ft + CFG.reserve_ft, abs=1e-3)
    assert math.degrees(plan.states[3, -1]) > 20.0  # it turned off the course toward the aim point
    assert np.max(np.abs(plan.turn_rate_rad_s)) <= math.radians(CFG.max_turn_rate_dps) + 1e-9
    half = len(plan.turn_rate_rad_s) // 2
    assert np.abs(plan.turn_rate_rad_s[half:]).mean() < np.abs(plan.turn_rate_rad_s[:half]).mean()


def test_a_re_plan_from_the_plans_own_state_agrees_and_starts_warm(planner, plan) -> None:
    ten = np.array([np.interp(10.0, plan.t_s, row) for row in plan.states])
    again = planner.solve(ten, AIM_FT, (0.0, 0.0), plan, 10.0)
    assert again.t_s[-1] == pytest.approx(plan.t_s[-1] - 10.0, rel=0.02)  # the same glide, 10 s on
    assert math.hypot(again.touchdown_ft[0] - AIM_FT[0], again.touchdown_ft[1] - AIM_FT[1]) < 1.0
    assert again.iterations < plan.iterations
