"""Condition presets, their combinations and the directions they write into JSBSim."""

from __future__ import annotations

import math

import pytest

from glider_rl.sim import properties as prop
from glider_rl.sim.conditions import Conditions, UnknownConditionError, Wind, get_conditions
from glider_rl.sim.simulator import GliderSim


def test_presets_and_combinations() -> None:
    both = get_conditions("Wind+turbulence")
    assert both.name == "wind+turbulence"
    assert both.wind is not None and both.turbulence is not None and both.gust is None
    assert get_conditions("calm") == Conditions("calm")


def test_unknown_condition_lists_valid_names() -> None:
    valid = "valid: calm, wind, random-wind, turbulence, gusts"
    with pytest.raises(UnknownConditionError, match=rf"unknown condition 'storm'.*{valid}"):
        get_conditions("wind+storm")


@pytest.mark.parametrize(("course_deg", "north", "east"), [(0.0, 0.0, -1.0), (90.0, 1.0, 0.0)])
def test_crosswind_from_the_right_of_the_course(sim: GliderSim, course_deg: float, north: float,
                                                east: float) -> None:
    Conditions("wind", wind=Wind(speed_fps=10.0, from_deg=90.0)).set_wind(sim, math.radians(course_deg))
    assert sim.get(prop.WIND_NORTH_FPS) == pytest.approx(10.0 * north, abs=1e-9)
    assert sim.get(prop.WIND_EAST_FPS) == pytest.approx(10.0 * east, abs=1e-9)


def test_turbulence_writes_milspec_properties(sim: GliderSim) -> None:
    get_conditions("turbulence").set_turbulence(sim)
    assert sim.get(prop.TURB_TYPE) == 3
    assert sim.get(prop.TURB_SEVERITY) == 4
    assert sim.get(prop.TURB_W20_FPS) == pytest.approx(30.0 * 1.68781)


def test_random_wind_is_drawn_per_episode_from_the_seed() -> None:
    import math

    from glider_rl.common.units import KT_TO_FPS
    from glider_rl.envs.glider_env import GliderEnv
    from glider_rl.sim import properties as prop

    env = GliderEnv(launch="LC2", condition="random-wind+turbulence")
    draws = {}
    for seed in (0, 1, 0):
        _, info = env.reset(seed=seed)
        north, east = env.sim.get(prop.WIND_NORTH_FPS), env.sim.get(prop.WIND_EAST_FPS)
        assert math.hypot(north, east) == pytest.approx(info["wind_kt"] * KT_TO_FPS, rel=1e-12)
        toward = math.radians(info["wind_from_deg"]) + math.pi  # the course is north: it blows toward from + 180
        assert (north, east) == pytest.approx((math.hypot(north, east) * math.cos(toward),
                                               math.hypot(north, east) * math.sin(toward)), abs=1e-9)
        assert 0.0 <= info["wind_kt"] <= 30.0 and env.active_conditions.turbulence is not None
        draws.setdefault(seed, []).append((info["wind_kt"], info["wind_from_deg"]))
    assert draws[0][0] == draws[0][1] and draws[0][0] != draws[1][0]


def test_a_random_wind_has_no_single_steady_wind() -> None:
    from glider_rl.dynamics.optimal import SteadyWind

    with pytest.raises(ValueError, match="random-wind draws its wind per run"):
        SteadyWind.of("random-wind")
