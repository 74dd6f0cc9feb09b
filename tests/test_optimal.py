"""The range limit: IPOPT converges, the mesh is fine enough, wind moves the limit the right way, errors are clear."""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from glider_rl.cli import optimal_main
from glider_rl.common.units import KT_TO_FPS
from glider_rl.dynamics.optimal import (
    SCHEDULE_COLUMNS,
    OptimalConfig,
    OptimalControlError,
    SteadyWind,
    flare_start,
    limit,
    solve,
)

TWENTY_KT = 20.0 * KT_TO_FPS


@pytest.fixture(scope="module")
def lc2_calm():
    return limit("LC2")


def test_solution_is_a_feasible_glide_to_the_ground(lc2_calm) -> None:
    glide = lc2_calm
    s = glide.schedule
    assert glide.status == "Solve_Succeeded"
    assert tuple(s.columns) == SCHEDULE_COLUMNS and len(s) == OptimalConfig().nodes + 1
    assert s.h_ft.iloc[0] == pytest.approx(35_000.0) and s.mach.iloc[0] == pytest.approx(0.7, abs=1e-9)
    assert abs(s.h_ft.iloc[-1]) < 1e-3 and (s.h_ft > -1e-3).all()
    assert s.mach.between(0.2 - 1e-6, 0.95 + 1e-6).all() and s.alpha_deg.between(-10.0, 20.0).all()
    assert s.downrange_m.is_monotonic_increasing
    # Energy is only ever spent: E = h + V^2/2g falls along the glide (tolerance for the solver's rounding).
    energy = s.h_ft + s.tas_fps**2 / (2.0 * 32.174)
    assert (energy.diff().dropna() < 1e-3).all()
    # Against the best steady glide (polar.best_glide): the limit beats a trimmed glide of L/D ~ 10 from the launch
    # energy, and no glide could beat the best L/D of the polar (12.2) times the launch energy height.
    launch_energy_km = energy.iloc[0] * 0.3048 / 1000.0
    assert 10.0 * launch_energy_km < glide.range_km < 12.3 * launch_energy_km
    assert 0.05 < glide.flare_share < 0.2


def test_mesh_refinement_agrees_within_0_05_percent(lc2_calm) -> None:
    fine = solve("LC2", config=OptimalConfig(nodes=2 * OptimalConfig().nodes))
    assert fine.range_km == pytest.approx(lc2_calm.range_km, rel=5e-4)
    assert fine.solve_time_s < 60.0


def test_headwind_shortens_and_tailwind_lengthens_the_limit(lc2_calm) -> None:
    head = limit("LC2", SteadyWind.from_speed(TWENTY_KT, 0.0))
    tail = limit("LC2", SteadyWind.from_speed(TWENTY_KT, 180.0))
    cross = limit("LC2", SteadyWind.from_speed(TWENTY_KT, 90.0))
    assert head.range_km < cross.range_km < lc2_calm.range_km < tail.range_km
    # A 20 kt wind for ~670 s moves the air mass 6.9 km; the optimum also re-times the glide, so roughly that.
    drift_km = TWENTY_KT * 0.3048 * lc2_calm.flight_time_s / 1000.0
    assert tail.range_km - lc2_calm.range_km == pytest.approx(drift_km, rel=0.25)
    assert lc2_calm.range_km - head.range_km == pytest.approx(drift_km, rel=0.25)
    # Into the wind the optimum flies faster (speed to fly), with the wind slower.
    assert head.schedule.tas_fps.mean() > lc2_calm.schedule.tas_fps.mean() > tail.schedule.tas_fps.mean()


def test_wind_directions_are_relative_to_the_course() -> None:
    head = SteadyWind.from_speed(10.0, 0.0)
    right = SteadyWind.from_speed(10.0, 90.0)
    assert (head.along_fps, head.cross_fps) == pytest.approx((-10.0, 0.0), abs=1e-12)
    assert (right.along_fps, right.cross_fps) == pytest.approx((0.0, -10.0), abs=1e-12)  # blows toward the left
    assert SteadyWind.of("wind+turbulence").cross_fps == pytest.approx(-TWENTY_KT)
    assert SteadyWind.of("turbulence") == SteadyWind()


def test_flare_starts_at_the_last_minimum_of_gamma_before_the_ground() -> None:
    h = [1000.0, 800.0, 600.0, 300.0, 100.0, 5.0, 0.0, 0.0]
    gamma = [-3.0, -4.0, -5.0, -4.5, -3.0, -1.0, 0.0, -2.0]
    assert flare_start(pd.Series(h).to_numpy(), pd.Series(gamma).to_numpy()) == 2


def test_ipopt_failure_is_an_error_naming_the_status() -> None:
    with pytest.raises(OptimalControlError, match=r"IPOPT did not converge for LC1 \(Maximum_Iterations_Exceeded"):
        solve("LC1", config=OptimalConfig(max_iterations=3))


def test_cli_prints_and_writes_the_schedule(tmp_path, capsys, lc2_calm) -> None:
    assert optimal_main(["--launch", "LC2", "--json", "--out", str(tmp_path)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["range_km"] == pytest.approx(lc2_calm.range_km)
    assert report["status"] == "Solve_Succeeded" and 0.0 < report["flare_share"] < 1.0
    schedule = pd.read_csv(tmp_path / "schedule.csv")
    assert tuple(schedule.columns) == SCHEDULE_COLUMNS
    assert schedule.downrange_m.iloc[-1] / 1000.0 == pytest.approx(lc2_calm.range_km, rel=1e-5)
    assert (tmp_path / "optimal_glide.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "report.json").read_text())["git_revision"] is not None


@pytest.mark.parametrize(("argv", "code", "message"), [
    (["--launch", "LC7"], 2, "glider-optimal: error: unknown launch condition 'LC7'; valid: LC1, LC2"),
    (["--condition", "fog"], 2, "glider-optimal: error: unknown condition 'fog'"),
    (["--nodes", "3"], 2, "glider-optimal: error: --nodes must be at least 10, got 3"),
    (["--max-iterations", "3"], 1, "glider-optimal: error: IPOPT did not converge for LC1 "
                                   "(Maximum_Iterations_Exceeded after 3 iterations); try more --nodes"),
])
def test_cli_errors_are_one_line(capsys, argv, code, message) -> None:
    assert optimal_main(argv) == code
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(message), err


def test_cli_out_that_cannot_be_written_is_one_line(tmp_path, capsys) -> None:
    taken = tmp_path / "taken"
    taken.write_text("a file")
    assert optimal_main(["--launch", "LC2", "--out", str(taken)]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [f"glider-optimal: error: --out {taken} is a file, "
                                                            "not a folder"]
    assert optimal_main(["--launch", "LC2", "--out", str(taken / "under")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"glider-optimal: error: cannot write --out {taken / 'under'}"), err


def test_cli_wind_options_override_the_condition(capsys) -> None:
    assert optimal_main(["--launch", "LC2", "--condition", "wind", "--wind-from-deg", "0", "--json"]) == 0
    headwind = json.loads(capsys.readouterr().out)
    assert headwind["wind_along_fps"] == pytest.approx(-TWENTY_KT) and abs(headwind["wind_cross_fps"]) < 1e-9
    assert math.isfinite(headwind["range_km"])
