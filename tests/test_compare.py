"""glider-compare: schemas, job-count independence, CEP50, bad inputs and failed runs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from glider_rl.cli import compare_main
from glider_rl.compare import SUMMARY_COLUMNS, cep50, scenario_seed
from glider_rl.rollout import TRAJECTORY_COLUMNS

SHIPPED = Path(__file__).resolve().parents[1] / "results" / "policies" / "ddpg_lc1.pt"
SHORT = ["--launch", "LC2", "--condition", "turbulence", "--runs", "2", "--max-flight-time-s", "20", "--quiet"]


def test_csv_schemas_and_files(tmp_path, capsys):
    out = tmp_path / "cmp"
    assert compare_main(["--controllers", "lqr", "lqr-decoupled", *SHORT, "--out", str(out), "--jobs", "1"]) == 0
    assert "| lqr | LC2 | turbulence | 2 |" in capsys.readouterr().out
    trajectory = pd.read_csv(out / "trajectories" / "lqr_LC2_turbulence_0.csv")
    assert tuple(trajectory.columns) == TRAJECTORY_COLUMNS
    assert {"t_s", "U_fps", "phi_deg", "P_dps", "h_ft", "north_ft", "alpha_deg", "rcf_deg", "reward"} <= set(
        trajectory.columns)
    assert len(trajectory) == 201 and trajectory.t_s.iloc[-1] == pytest.approx(20.0)
    summary = pd.read_csv(out / "summary.csv")
    assert tuple(summary.columns) == SUMMARY_COLUMNS
    assert len(summary) == 2 * (2 + 1)  # two runs and the nominal calm glide per controller
    stats = pd.read_csv(out / "stats.csv")
    assert {"success_rate", "range_mean_km", "cep50_about_mean_km", "cep50_about_nominal_km"} <= set(stats.columns)
    for figure in ("fig2_rates.png", "fig3_euler.png", "fig4_glide_path.png", "fig5_alpha_beta.png",
                   "fig6_velocity.png", "fig7_altitude.png", "fig9_10_ground_tracks.png", "impacts_cep.png"):
        assert (out / figure).stat().st_size > 1000, figure
    assert (out / "summary.md").read_text().startswith("| controller |")


def test_same_summary_for_one_and_two_jobs(tmp_path):
    """With the shipped torch policy too: workers forked from a process that ran torch can hang."""
    tables = []
    for jobs in ("1", "2"):
        out = tmp_path / jobs
        argv = ["--controllers", "lqr", "ddpg", "--policy", str(SHIPPED), *SHORT, "--out", str(out), "--jobs", jobs]
        assert compare_main(argv) == 0
        tables.append((out / "summary.csv").read_text())
    assert tables[0] == tables[1]


def test_common_random_numbers_across_controllers(tmp_path):
    out = tmp_path / "crn"
    assert compare_main(["--controllers", "lqr", "lqr-decoupled", *SHORT, "--out", str(out), "--jobs", "1"]) == 0
    summary = pd.read_csv(out / "summary.csv")
    seeds = summary.pivot_table(index="run", columns="controller", values="seed")
    assert (seeds["lqr"] == seeds["lqr-decoupled"]).all()
    assert scenario_seed(0, "LC2", "turbulence", 0) != scenario_seed(0, "LC2", "turbulence", 1)


def test_cep50_on_a_known_pattern():
    # four points at radius 1 and four at radius 3 about (5, -2): the median radius is 2
    angles = np.linspace(0, 2 * np.pi, 4, endpoint=False)
    ring = np.c_[np.cos(angles), np.sin(angles)]
    points = np.vstack([ring, 3 * ring]) + np.array([5.0, -2.0])
    assert cep50(points) == pytest.approx(2.0)
    assert cep50(points, center=[5.0, -2.0]) == pytest.approx(2.0)
    assert cep50(np.array([[0.0, 0.0], [0.0, 4.0], [3.0, 0.0]]), center=[0.0, 0.0]) == pytest.approx(3.0)


def test_bad_inputs_are_one_line_exit_2(tmp_path, capsys):
    out = str(tmp_path / "bad")
    cases = [
        (["--controllers", "ddpg", "--out", out], "needs --policy"),
        (["--controllers", "ddpg", "--policy", str(tmp_path / "none.pt"), "--out", out], "does not exist"),
        (["--controllers", "pid", "--out", out], "unknown controller 'pid'"),
        (["--controllers", "lqr", "--runs", "0", "--out", out], "--runs must be between 1 and 10000, got 0"),
        (["--controllers", "lqr", "--runs", "1000000000", "--out", out], "--runs must be between 1 and 10000"),
        (["--controllers", "lqr", "--seed", "-1", "--out", out], "--seed must be a non-negative integer, got -1"),
        (["--controllers", "lqr", "--max-flight-time-s", "0", "--out", out], "--max-flight-time-s must be a positive"),
        (["--controllers", "lqr", "--max-flight-time-s", "nan", "--out", out], "--max-flight-time-s must be a posit"),
        (["--controllers", "lqr", "--max-flight-time-s", "-5", "--out", out], "--max-flight-time-s must be a posit"),
        (["--controllers", "lqr", "--runs", "2", "--figure-run", "99", "--out", out], "--figure-run must be between 0"),
        (["--controllers", "lqr", "--force", "--resume", "--out", out], "give one of them"),
        (["--controllers", "lqr", "--launch", "LC5", "--out", out], "unknown launch condition 'LC5'"),
        (["--controllers", "lqr", "--condition", "snow", "--out", out], "unknown condition 'snow'"),
        (["--controllers", "ddpg", "--policy", "os:path", "--out", out], "is not a Policy"),
    ]
    for argv, message in cases:
        assert compare_main(argv) == 2, argv
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0], (argv, err)


@pytest.mark.parametrize(("policy", "termination"), [("policies_for_tests:full_deflection", ("alpha", "beta", "mach")),
                                                     ("policies_for_tests:NotAFinite", ("error",))])
def test_failed_runs_are_recorded_not_fatal(tmp_path, policy, termination):
    out = tmp_path / "fail"
    argv = ["--controllers", "ddpg", "lqr", "--policy", policy, *SHORT, "--out", str(out), "--jobs", "1"]
    assert compare_main(argv) == (1 if termination == ("error",) else 0)  # an error is in the exit status
    summary = pd.read_csv(out / "summary.csv")
    learned = summary[summary.controller == "ddpg"]
    assert len(learned) == 3 and all(t.split(":")[0] in termination for t in learned.termination)
    assert (summary[summary.controller == "lqr"].termination == "truncated").all()


def test_stable_baselines3_zip_as_policy(tmp_path):
    from stable_baselines3 import TD3

    from glider_rl.env import GliderEnv

    model = TD3("MlpPolicy", GliderEnv(launch="LC2"), learning_starts=10, seed=0, device="cpu",
                policy_kwargs={"net_arch": [16]})
    model.learn(20)
    model.save(tmp_path / "td3.zip")
    out = tmp_path / "sb3"
    argv = ["--controllers", "ddpg", "--policy", str(tmp_path / "td3.zip"), *SHORT, "--out", str(out), "--jobs", "1"]
    assert compare_main(argv) == 0
    assert len(pd.read_csv(out / "summary.csv")) == 3


def test_every_run_is_measured_against_its_own_range_limit(tmp_path):
    from dataclasses import replace

    from glider_rl.launch import get_launch
    from glider_rl.optimal import limit

    out = tmp_path / "limit"
    assert compare_main(["--controllers", "lqr", *SHORT, "--out", str(out), "--jobs", "1"]) == 0
    summary = pd.read_csv(out / "summary.csv")
    for row in summary.itertuples():
        launched = replace(get_launch("LC2"), altitude_ft=row.launch_h_ft, mach=row.launch_mach)
        assert row.limit_km == pytest.approx(limit(launched).range_km, rel=1e-9)
        assert row.range_pct_of_limit == pytest.approx(100.0 * row.range_km / row.limit_km)
    dispersed = summary[summary.run >= 0]
    assert dispersed.limit_km.nunique() == len(dispersed)  # each dispersed launch has its own limit
    stats = pd.read_csv(out / "stats.csv")
    assert stats.range_pct_of_limit_mean.iloc[0] == pytest.approx(dispersed.range_pct_of_limit.mean())
    assert "| % of limit |" in (out / "summary.md").read_text()

    nominal = tmp_path / "nominal"
    argv = ["--controllers", "lqr", *SHORT, "--out", str(nominal), "--jobs", "1", "--limit", "nominal"]
    assert compare_main(argv) == 0
    assert pd.read_csv(nominal / "summary.csv").limit_km.tolist() == pytest.approx([limit("LC2").range_km] * 3)
    none = tmp_path / "none"
    assert compare_main(["--controllers", "lqr", *SHORT, "--out", str(none), "--jobs", "1", "--limit", "none"]) == 0
    assert pd.read_csv(none / "summary.csv").limit_km.isna().all()
    assert "| n/a |" in (none / "summary.md").read_text()
