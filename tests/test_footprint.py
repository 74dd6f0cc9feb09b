"""The reachable footprint: the limit along the course, symmetric in calm air, drifting with the wind."""

from __future__ import annotations

import json
import math

import pytest

from glider_rl.cli import optimal_main
from glider_rl.common.units import FT_TO_M, KT_TO_FPS
from glider_rl.dynamics.footprint import FOOTPRINT_COLUMNS, FootprintConfig, bearings, footprint
from glider_rl.dynamics.optimal import OptimalConfig, SteadyWind, limit

NODES = 30  # coarse for the suite: the limit is solved on the same mesh, so the two problems are compared exactly
CONFIG = FootprintConfig(bearings=8, nodes=NODES)
TWENTY_KT = 20.0 * KT_TO_FPS


@pytest.fixture(scope="module")
def calm():
    return footprint("LC2", config=CONFIG)


@pytest.fixture(scope="module")
def crosswind():
    # from the right; 45 deg apart, as the calm one (90 apart the -90 solve, warm-started from 0, finds another optimum)
    return footprint("LC2", SteadyWind.from_speed(TWENTY_KT, 90.0), config=CONFIG)


def _at(fp, bearing_deg: float):
    return fp.boundary.set_index("bearing_deg").loc[bearing_deg]


def test_bearings_go_outward_from_the_course_on_both_sides() -> None:
    assert bearings(8) == [0.0, 45.0, -45.0, 90.0, -90.0, 135.0, -135.0, 180.0]
    assert len(bearings(36)) == 36 and len(set(bearings(36))) == 36


def test_along_the_course_it_is_the_range_limit(calm) -> None:
    glide = limit("LC2", config=OptimalConfig(nodes=NODES))
    assert _at(calm, 0.0).range_m / 1000.0 == pytest.approx(glide.range_km, rel=2e-3)
    assert _at(calm, 0.0).max_bank_deg < 1.0  # it does not turn
    assert tuple(calm.boundary.columns) == FOOTPRINT_COLUMNS and len(calm.boundary) == 8


@pytest.fixture(scope="module")
def headwind():
    return footprint("LC2", SteadyWind.from_speed(TWENTY_KT, 0.0), config=FootprintConfig(bearings=4, nodes=NODES))


def test_in_a_headwind_along_the_course_it_is_still_the_limit(headwind) -> None:
    glide = limit("LC2", SteadyWind.from_speed(TWENTY_KT, 0.0), config=OptimalConfig(nodes=NODES))
    assert _at(headwind, 0.0).range_m / 1000.0 == pytest.approx(glide.range_km, rel=2e-3)


def test_calm_footprint_is_symmetric_about_the_course_and_shorter_behind(calm) -> None:
    for b in (45.0, 90.0, 135.0):
        assert _at(calm, b).range_m == pytest.approx(_at(calm, -b).range_m, rel=1e-3)
        assert _at(calm, b).crossrange_m == pytest.approx(-_at(calm, -b).crossrange_m, rel=1e-3)
    ranges = [_at(calm, b).range_m for b in (0.0, 45.0, 90.0, 135.0, 180.0)]
    assert ranges == sorted(ranges, reverse=True)  # every degree of turn costs range
    assert 0.75 < ranges[-1] / ranges[0] < 0.9  # turning back costs LC2 about 19 %


def test_crosswind_shifts_the_footprint_downwind_by_the_air_mass_drift(calm, crosswind) -> None:
    # A wind from the right blows toward the left (negative cross-range). The two points across the course move
    # left by the wind times their time aloft: their midpoint by the drift, within 5 %.
    drift_m = -TWENTY_KT * FT_TO_M * 0.5 * (_at(calm, 90.0).flight_time_s + _at(calm, -90.0).flight_time_s)
    shift_m = 0.5 * (_at(crosswind, 90.0).crossrange_m + _at(crosswind, -90.0).crossrange_m)
    assert drift_m < -6000.0
    assert shift_m == pytest.approx(drift_m, rel=0.05)
    assert _at(crosswind, -90.0).range_m > _at(calm, -90.0).range_m > _at(crosswind, 90.0).range_m


def test_drifted_calm_footprint_is_within_one_percent_of_the_solved_windy_one(calm, headwind, crosswind) -> None:
    # Compared where the drifted points stay on the solved bearings: along the wind (0, 180 in a headwind) and
    # across it (+-90 in a crosswind); between bearings the boundary's chords would be compared instead.
    for wind, solved, along in ((SteadyWind.from_speed(TWENTY_KT, 0.0), headwind, (0.0, 180.0)),
                                (SteadyWind.from_speed(TWENTY_KT, 90.0), crosswind, (90.0, -90.0))):
        drifted = calm.drifted(wind)
        for b in along:
            assert drifted.range_at(math.radians(b)) == pytest.approx(_at(solved, b).range_m, rel=0.01), b
        assert abs(drifted.range_at(math.radians(along[0])) - _at(calm, along[0]).range_m) > 5000.0  # it moved


def test_range_at_interpolates_and_reachable_tells_inside_from_outside(calm) -> None:
    for b in calm.boundary.bearing_deg:
        assert calm.range_at(math.radians(b)) == pytest.approx(_at(calm, b).range_m, rel=1e-9)
    between = calm.range_at(math.radians(22.5))  # on the chord between 0 and 45 deg
    assert _at(calm, 45.0).range_m * math.cos(math.radians(22.5)) < between < _at(calm, 0.0).range_m
    assert calm.reachable(0.99 * _at(calm, 90.0).downrange_m, 0.99 * _at(calm, 90.0).crossrange_m)
    assert not calm.reachable(1.01 * _at(calm, 90.0).downrange_m, 1.01 * _at(calm, 90.0).crossrange_m)
    assert calm.reachable(0.0, 0.0)


def test_cli_writes_the_footprint_and_its_figure(tmp_path, capsys, calm) -> None:
    argv = ["--footprint", "--launch", "LC2", "--bearings", "8", "--nodes", str(NODES), "--json", "--out",
            str(tmp_path)]
    assert optimal_main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["along_course_km"] == pytest.approx(_at(calm, 0.0).range_m / 1000.0, rel=1e-9)
    assert report["bearings"] == 8 and report["area_km2"] == pytest.approx(calm.area_km2())
    assert (tmp_path / "footprint.csv").read_text().startswith(",".join(FOOTPRINT_COLUMNS))
    assert (tmp_path / "footprint.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "report.json").read_text())["git_revision"]


@pytest.mark.parametrize(("argv", "message"), [
    (["--footprint", "--bearings", "3"], "glider-optimal: error: --bearings must be at least 4, got 3"),
    (["--footprint", "--max-bank-deg", "90"], "glider-optimal: error: --max-bank-deg must be in (0, 90), got 90.0"),
])
def test_cli_footprint_errors_are_one_line(capsys, argv, message) -> None:
    assert optimal_main(argv) == 2
    assert capsys.readouterr().err.strip() == message
