"""Condition presets, their combinations and the directions they write into JSBSim."""

from __future__ import annotations

import math

import pytest

from glider_rl import properties as prop
from glider_rl.conditions import Conditions, UnknownConditionError, Wind, get_conditions
from glider_rl.sim import GliderSim


def test_presets_and_combinations() -> None:
    both = get_conditions("Wind+turbulence")
    assert both.name == "wind+turbulence"
    assert both.wind is not None and both.turbulence is not None and both.gust is None
    assert get_conditions("calm") == Conditions("calm")


def test_unknown_condition_lists_valid_names() -> None:
    with pytest.raises(UnknownConditionError, match=r"unknown condition 'storm'.*valid: calm, wind, turbulence, gusts"):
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
