"""glider-compare: schemas, job-count independence, CEP50, bad inputs and failed runs."""

from __future__ import annotations

import argparse
import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from glider_rl.cli import compare_main
from glider_rl.cli.compare import reference_schedule
from glider_rl.evaluation.rollout import TRAJECTORY_COLUMNS
from glider_rl.evaluation.scenarios import SUMMARY_COLUMNS, scenario_seed
from glider_rl.evaluation.statistics import JUDGEMENT_COLUMNS
from glider_rl.sim.assets import AIRCRAFT_NAME

SHIPPED = Path(__file__).resolve().parents[1] / "results" / "policies" / "ddpg_lc1.pt"
SHORT = ["--launch", "LC2", "--condition", "turbulence", "--runs", "2", "--max-flight-time-s", "20", "--quiet"]


def markdown_rows(path: Path) -> list[list[str]]:
    """A Markdown table's rows as stripped cells (the header first, the rule left out)."""
    lines = path.read_text().splitlines()
    return [[cell.strip().replace("\\|", "|") for cell in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            for i, line in enumerate(lines) if i != 1 and line.startswith("|")]


@pytest.fixture(scope="module")
def short(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """One short comparison (two LQR variants, two turbulent 20 s runs each), flown once for the tests that read
    its files: the folder and what it printed."""
    out = tmp_path_factory.mktemp("short") / "cmp"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert compare_main(["--controllers", "lqr", "lqr-decoupled", *SHORT, "--out", str(out), "--jobs", "1"]) == 0
    return out, printed.getvalue()


def test_csv_schemas_and_files(short):
    out, printed = short
    assert "\\|" not in printed and printed.splitlines()[0].split()[:4] == ["controller", "launch", "condition", "runs"]
    assert f"wrote {out}/" in printed
    trajectory = pd.read_csv(out / "trajectories" / "lqr_LC2_turbulence_0.csv")
    assert tuple(trajectory.columns) == TRAJECTORY_COLUMNS
    assert {"t_s", "U_fps", "phi_deg", "P_dps", "h_ft", "north_ft", "alpha_deg", "rcf_deg", "reward"} <= set(
        trajectory.columns)
    assert len(trajectory) == 201 and trajectory.t_s.iloc[-1] == pytest.approx(20.0)
    summary = pd.read_csv(out / "summary.csv")
    assert tuple(summary.columns) == (*SUMMARY_COLUMNS, *JUDGEMENT_COLUMNS)
    assert len(summary) == 2 * (2 + 1)  # two runs and the nominal calm glide per controller
    assert not summary.reached_ground.any() and not summary.success.any()  # 20 s glides are truncated
    stats = pd.read_csv(out / "stats.csv")
    assert {"success_rate", "range_mean_km", "cep50_about_mean_km", "cep50_about_nominal_km"} <= set(stats.columns)
    assert list(stats.failures) == ["truncated 2", "truncated 2"]
    for figure in ("fig2_rates.png", "fig3_euler.png", "fig4_glide_path.png", "fig5_alpha_beta.png", "fins.png",
                   "fig6_velocity.png", "fig7_altitude.png", "fig9_10_ground_tracks.png", "impacts_cep.png"):
        assert (out / "figures" / "LC2_turbulence" / figure).stat().st_size > 1000, figure
    assert markdown_rows(out / "summary.md")[0][:4] == ["controller", "launch", "condition", "runs"]


def test_success_needs_the_ground_and_the_course(tmp_path):
    """In the crosswind lqr-decoupled reaches the ground off course, lqr-integral on it; one run gives n/a spreads."""
    out = tmp_path / "judge"
    argv = ["--controllers", "lqr-integral", "lqr-decoupled", "--launch", "LC2", "--condition", "wind", "--runs", "1",
            "--limit", "none", "--figures", "none", "--quiet", "--out", str(out), "--jobs", "2"]
    assert compare_main(argv) == 0
    summary = pd.read_csv(out / "summary.csv")
    runs = summary[summary.run == 0].set_index("controller")
    assert runs.reached_ground.all()
    assert abs(runs.crosstrack_km["lqr-decoupled"]) > 1.0 and not runs.success["lqr-decoupled"]
    assert abs(runs.crosstrack_km["lqr-integral"]) < 1.0 and runs.success["lqr-integral"]
    stats = pd.read_csv(out / "stats.csv").set_index("controller")
    assert stats.failures["lqr-decoupled"] == "off course 1" and pd.isna(stats.failures["lqr-integral"])
    assert pd.isna(stats.range_std_km).all() and pd.isna(stats.cep50_about_mean_km).all()
    assert "n/a" in (out / "summary.md").read_text()
    wide = tmp_path / "wide"
    assert compare_main([*argv[:-4], "--out", str(wide), "--jobs", "2", "--course-tolerance-km", "500"]) == 0
    assert pd.read_csv(wide / "summary.csv").set_index("controller").loc["lqr-decoupled"].success.all()


def test_sample_std_of_the_runs(short):
    out, _ = short
    summary = pd.read_csv(out / "summary.csv")
    ranges = summary[(summary.run >= 0) & (summary.controller == "lqr")].range_km.to_numpy()
    stats = pd.read_csv(out / "stats.csv").set_index("controller")
    assert len(ranges) == 2 and np.ptp(ranges) > 0.0
    assert stats.range_std_km["lqr"] == pytest.approx(np.std(ranges, ddof=1), rel=1e-9)


def test_same_summary_for_one_and_two_jobs(tmp_path):
    """The shipped torch policy's full LC1 glides, on one process and on two: identical to the last digit."""
    tables = []
    for jobs in ("1", "2"):
        out = tmp_path / jobs
        argv = ["--controllers", "learned", "--policy", str(SHIPPED), "--launch", "LC1", "--runs", "1",
                "--limit", "none", "--figures", "none", "--quiet", "--out", str(out), "--jobs", jobs]
        assert compare_main(argv) == 0
        tables.append((out / "summary.csv").read_text())
    assert tables[0] == tables[1]
    summary = pd.read_csv(tmp_path / "1" / "summary.csv")
    assert (summary.termination == "ground").all() and (summary.range_km > 100.0).all()  # full glides


def test_common_random_numbers_across_controllers(short):
    out, _ = short
    summary = pd.read_csv(out / "summary.csv")
    seeds = summary.pivot_table(index="run", columns="controller", values="seed")
    assert (seeds["lqr"] == seeds["lqr-decoupled"]).all()
    assert scenario_seed(0, "LC2", "turbulence", 0) != scenario_seed(0, "LC2", "turbulence", 1)


def test_bad_inputs_are_one_line_exit_2(tmp_path, capsys, monkeypatch):
    out = str(tmp_path / "bad")
    users = tmp_path / "users"  # module:attr policies import from the current directory
    users.mkdir()
    (users / "broken_policies.py").write_text("class SyntaxBroken:\n    def reset(self)\n")
    (users / "raising_policies.py").write_text("class Raises:\n    def __init__(self):\n"
                                                "        raise RuntimeError('no fins today')\n")
    (users / "exiting_on_import.py").write_text("import sys\nsys.exit(3)\n")
    monkeypatch.chdir(users)
    cases = [
        (["--controllers", "ddpg", "--out", out], "needs --policy"),
        (["--controllers", "lqr", "--policy", str(SHIPPED), "--out", out], "need 'learned' in --controllers"),
        (["--controllers", "learned", "--policy", str(SHIPPED), "--label", "lqr", "--out", out],
         "built-in controller's name"),
        (["--controllers", "learned", "--policy", str(SHIPPED), "--label", "a b", "--out", out], "it names files"),
        (["--controllers", "learned", "--policy", str(SHIPPED), "--vecnormalize", "x.pkl", "--out", out],
         "--vecnormalize applies to a Stable-Baselines3 .zip model only"),
        (["--controllers", "lqr", "--figures", "LC9:calm", "--out", out], "--figures 'LC9:calm' is not a cell"),
        (["--controllers", "lqr", "--course-tolerance-km", "0", "--out", out], "--course-tolerance-km must be a"),
        (["--controllers", "lqr", "--aircraft", "nope", "--out", out], "aircraft file not found"),
        (["--controllers", "lqr"], "--out is required"),
        (["--controllers", "ddpg", "--policy", str(tmp_path / "none.pt"), "--out", out], "does not exist"),
        (["--controllers", "pid", "--out", out], "unknown controller 'pid'"),
        (["--controllers", "lqr", "--runs", "0", "--out", out], "--runs must be between 1 and 10000, got 0"),
        (["--controllers", "lqr", "--runs", "1000000000", "--out", out], "--runs must be between 1 and 10000"),
        (["--controllers", "lqr", "--seed", "-1", "--out", out], "--seed must be a non-negative integer, got -1"),
        (["--controllers", "lqr", "--jobs", "0", "--out", out], "--jobs must be at least 1, got 0"),
        (["--controllers", "lqr", "--jobs", "1000000000", "--runs", "0", "--out", out], "--runs must be between 1"),
        (["--controllers", "lqr", "--max-flight-time-s", "0", "--out", out], "--max-flight-time-s must be a positive"),
        (["--controllers", "lqr", "--max-flight-time-s", "nan", "--out", out], "--max-flight-time-s must be a posit"),
        (["--controllers", "lqr", "--max-flight-time-s", "-5", "--out", out], "--max-flight-time-s must be a posit"),
        (["--controllers", "lqr", "--runs", "2", "--figure-run", "99", "--out", out], "--figure-run must be between 0"),
        (["--controllers", "lqr", "--force", "--resume", "--out", out], "give one of them"),
        (["--controllers", "lqr", "--launch", "LC5", "--out", out], "unknown launch condition 'LC5'"),
        (["--controllers", "lqr", "--condition", "snow", "--out", out], "unknown condition 'snow'"),
        (["--controllers", "ddpg", "--policy", "os:path", "--out", out], "is not a Policy"),
        (["--controllers", "lqr", "lqr", "--out", out], "--controllers names 'lqr' twice"),
        (["--controllers", "lqr", "--launch", "LC1", "lc1", "--out", out], "--launch names 'LC1' twice"),
        (["--controllers", "lqr", "--condition", "calm", "calm", "--out", out], "--condition names 'calm' twice"),
        (["--controllers", "ddpg", "--policy", "broken_policies:SyntaxBroken", "--out", out],
         "syntax error in"),
        (["--controllers", "ddpg", "--policy", "broken_policies:Anything", "--out", out], "syntax error in"),
        (["--controllers", "ddpg", "--policy", "raising_policies:Raises", "--out", out],
         "could not be built: RuntimeError: no fins today"),
        (["--controllers", "ddpg", "--policy", "exiting_on_import:Policy", "--out", out],
         "cannot import policy 'exiting_on_import:Policy': it called sys.exit(3)"),
        (["--controllers", "lqr", "--out", ""], "--out is empty or '.'"),
    ]
    for argv, message in cases:
        assert compare_main(argv) == 2, argv
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0], (argv, err)


@pytest.mark.parametrize(("policy", "termination"), [("policies_for_tests:full_deflection", ("alpha", "beta", "mach")),
                                                     ("policies_for_tests:NotAFinite", ("error",))])
def test_failed_runs_are_recorded_not_fatal(tmp_path, policy, termination):
    out = tmp_path / "fail"
    argv = ["--controllers", "learned", "lqr", "--policy", policy, *SHORT, "--figures", "none", "--out", str(out),
            "--jobs", "1"]
    assert compare_main(argv) == (1 if termination == ("error",) else 0)  # an error is in the exit status
    summary = pd.read_csv(out / "summary.csv")
    label = policy.split(":")[1].lower()  # module:attr is labelled by its attr
    learned = summary[summary.controller == label]
    assert len(learned) == 3 and all(t.split(":")[0] in termination for t in learned.termination)
    failures = pd.read_csv(out / "stats.csv").set_index("controller").failures[label]
    assert sum(int(n) for n in failures.split()[1::2]) == 2  # both dispersed runs counted by reason
    assert (summary[summary.controller == "lqr"].termination == "truncated").all()


def test_every_run_is_measured_against_its_own_range_limit(tmp_path):
    from dataclasses import replace

    from glider_rl.dynamics.optimal import limit
    from glider_rl.sim.launch import get_launch

    out = tmp_path / "limit"  # whole glides: a truncated one has no share of its limit (below)
    assert compare_main(["--controllers", "lqr", "--launch", "LC2", "--condition", "turbulence", "--runs", "2",
                         "--figures", "none", "--quiet", "--out", str(out), "--jobs", "2"]) == 0
    summary = pd.read_csv(out / "summary.csv")
    assert (summary.termination == "ground").all()
    for row in summary.itertuples():
        launched = replace(get_launch("LC2"), altitude_ft=row.launch_h_ft, mach=row.launch_mach)
        assert row.limit_km == pytest.approx(limit(launched).range_km, rel=1e-9)
        assert row.range_pct_of_limit == pytest.approx(100.0 * row.range_km / row.limit_km)
    dispersed = summary[summary.run >= 0]
    assert dispersed.limit_km.nunique() == len(dispersed)  # each dispersed launch has its own limit
    stats = pd.read_csv(out / "stats.csv")
    assert stats.range_pct_of_limit_mean.iloc[0] == pytest.approx(dispersed.range_pct_of_limit.mean())
    assert "% of limit" in markdown_rows(out / "summary.md")[0]

    nominal = tmp_path / "nominal"
    argv = ["--controllers", "lqr", *SHORT, "--figures", "none", "--out", str(nominal), "--jobs", "1",
            "--limit", "nominal"]
    assert compare_main(argv) == 0
    truncated = pd.read_csv(nominal / "summary.csv")
    assert truncated.limit_km.tolist() == pytest.approx([limit("LC2").range_km] * 3)
    assert (truncated.termination == "truncated").all() and truncated.range_pct_of_limit.isna().all()
    assert pd.read_csv(nominal / "stats.csv").range_pct_of_limit_mean.isna().all()  # "n/a", not "3 % of limit"
    none = tmp_path / "none"
    assert compare_main(["--controllers", "lqr", *SHORT, "--figures", "none", "--out", str(none), "--jobs", "1",
                         "--limit", "none"]) == 0
    assert pd.read_csv(none / "summary.csv").limit_km.isna().all()
    header, *rows = markdown_rows(none / "summary.md")
    assert rows[0][header.index("% of limit")] == "n/a"


def test_random_wind_per_run_shared_by_controllers_and_in_the_limit(tmp_path):
    from dataclasses import replace

    from glider_rl.common.units import KT_TO_FPS
    from glider_rl.dynamics.optimal import SteadyWind, limit
    from glider_rl.sim.launch import get_launch

    out = tmp_path / "rw"
    assert compare_main(["--controllers", "lqr", "lqr-integral", "--launch", "LC2", "--condition", "random-wind",
                         "--runs", "2", "--max-flight-time-s", "20", "--figures", "LC2:random-wind", "--quiet",
                         "--jobs", "2", "--out", str(out)]) == 0
    assert (out / "figures" / "LC2_random-wind" / "fig4_glide_path.png").stat().st_size > 1000
    summary = pd.read_csv(out / "summary.csv")
    runs = summary[summary.run >= 0]
    winds = runs.pivot_table(index="run", columns="controller", values="wind_kt")
    assert (winds["lqr"] == winds["lqr-integral"]).all() and winds["lqr"].nunique() == 2  # common, per run
    for row in runs.itertuples():
        launched = replace(get_launch("LC2"), altitude_ft=row.launch_h_ft, mach=row.launch_mach)
        wind = SteadyWind.from_speed(row.wind_kt * KT_TO_FPS, row.wind_from_deg)
        assert row.limit_km == pytest.approx(limit(launched, wind).range_km, rel=1e-9)
    # the figures' reference glide is the optimum in the figure run's own wind (run 0, its launch state)
    args = argparse.Namespace(limit="run", figure_run=0, env_kwargs={}, aircraft=AIRCRAFT_NAME)
    first = runs[runs.run == 0].iloc[0]
    launched = replace(get_launch("LC2"), altitude_ft=first.launch_h_ft, mach=first.launch_mach)
    expected = limit(launched, SteadyWind.from_speed(first.wind_kt * KT_TO_FPS, first.wind_from_deg)).schedule
    pd.testing.assert_frame_equal(reference_schedule(args, summary, "LC2", "random-wind"), expected, rtol=1e-9)


def test_a_policy_that_exits_is_an_error_row_not_the_end(tmp_path, capsys):
    out = tmp_path / "exits"
    argv = ["--controllers", "learned", "lqr", "--policy", "policies_for_tests:ExitsTheProcess", *SHORT,
            "--figures", "none", "--out", str(out), "--jobs", "1"]
    assert compare_main(argv) == 1
    summary = pd.read_csv(out / "summary.csv")
    exits = summary[summary.controller == "exitstheprocess"]
    assert len(exits) == 3 and (exits.termination == "error: the policy called sys.exit(0)").all()
    assert (summary[summary.controller == "lqr"].termination == "truncated").all()


def test_resume_compares_the_policy_file_and_reflies_damaged_runs(tmp_path, capsys):
    import shutil

    policy = tmp_path / "policy.pt"
    shutil.copy(SHIPPED, policy)
    out = tmp_path / "cmp"
    argv = ["--controllers", "learned", "--policy", str(policy), *SHORT, "--runs", "1", "--figures", "none",
            "--out", str(out), "--jobs", "1"]
    assert compare_main(argv) == 0
    whole = (out / "summary.csv").read_text()
    runs = sorted((out / "runs").glob("*.json"))
    runs[0].write_text(runs[0].read_text()[:40])  # truncated by a full disk
    runs[1].write_text("[]")
    capsys.readouterr()
    assert compare_main([*argv, "--resume"]) == 0
    assert "0 runs kept, 2 to fly (2 damaged run files flown again)" in capsys.readouterr().err
    assert (out / "summary.csv").read_text() == whole

    shutil.copy(SHIPPED.with_name("ddpg.pt"), policy)  # another policy under the same name
    assert compare_main([*argv, "--resume"]) == 2
    assert "differs in the --policy file's content" in capsys.readouterr().err
    (out / "comparison.json").write_text("{not json")
    assert compare_main([*argv, "--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "comparison.json is not valid JSON" in err[0], err


def test_resume_refuses_an_aircraft_edited_since(tmp_path, capsys):
    import shutil

    from glider_rl.sim.assets import jsbsim_root

    root = tmp_path / "root"
    shutil.copytree(jsbsim_root() / "aircraft", root / "aircraft")
    out = tmp_path / "cmp"
    argv = ["--controllers", "lqr", *SHORT, "--runs", "1", "--limit", "none", "--figures", "none", "--root",
            str(root), "--out", str(out), "--jobs", "1"]
    assert compare_main(argv) == 0
    xml = root / "aircraft" / AIRCRAFT_NAME / f"{AIRCRAFT_NAME}.xml"
    xml.write_text(xml.read_text().replace("<emptywt unit=\"KG\"> 600.0 </emptywt>", "<emptywt unit=\"KG\"> 700.0 "
                                                                                    "</emptywt>"))
    capsys.readouterr()
    assert compare_main([*argv, "--resume"]) == 2
    assert "differs in the aircraft's XML files" in capsys.readouterr().err


class _Blind:
    """An env that shows a planner only what the avionics know: its reset (observation and info) and the aircraft's
    name; the true launch, conditions and aircraft raise AttributeError."""

    def __init__(self, env) -> None:
        self._env = env
        self.sim = argparse.Namespace(root=env.sim.root, aircraft=env.sim.aircraft)

    def reset(self, **kwargs):
        return self._env.reset(**kwargs)


def test_no_planner_reads_the_true_launch_or_wind():
    from glider_rl.envs.glider_env import Dispersion, GliderEnv
    from glider_rl.evaluation import runner
    from glider_rl.evaluation.scenarios import Scenario

    scenario = Scenario("lqr-optimal", "LC2", "wind", 0, 11, "moderate")
    env = GliderEnv(launch="LC2", condition="wind", dispersion=Dispersion(), uncertainty="moderate")
    planned = runner._planned(_Blind(env), scenario)
    _, info = env.reset(seed=11)
    sensed = info["sensed_launch"]
    assert sensed["altitude_ft"] != env.active_launch.altitude_ft  # the altimeter's error is in what it knows
    calm_plan = runner.planned_from_sensors(sensed, "LC2", env.sim)
    assert [p.K.tolist() for p in planned.points] == [p.K.tolist() for p in calm_plan.points]  # planned in calm air
    with pytest.raises(AttributeError):  # the oracle does read the truth: the blind env catches it
        runner._planned(_Blind(env), Scenario("lqr-optimal-oracle", "LC2", "wind", 0, 11, "moderate"))


def test_uncertainty_axis_same_runs_and_draws_for_every_controller(tmp_path):
    out = tmp_path / "cmp"
    assert compare_main(["--controllers", "lqr", "lqr-glide", "--launch", "LC2", "--condition", "turbulence",
                         "--runs", "1", "--max-flight-time-s", "30", "--quiet", "--uncertainty", "none", "light",
                         "--out", str(out), "--jobs", "1", "--figures", "none"]) == 0
    summary = pd.read_csv(out / "summary.csv", keep_default_na=False, na_values=[""])
    runs = summary[summary.run == 0]
    assert sorted(set(runs.uncertainty)) == ["light", "none"]
    light = runs[runs.uncertainty == "light"]
    factors = ["cl_scale", "cd_scale", "mass_scale", "fin_lag_scale", "rcf_bias_deg"]
    assert (light[factors].nunique() == 1).all()  # one aircraft for both controllers
    assert (light.cd_scale != 1.0).all() and (runs[runs.uncertainty == "none"].cd_scale == 1.0).all()
    assert light.seed.nunique() == 1 and set(runs.seed) == set(light.seed)  # the same run at both levels
    assert (light.limit_km != runs[runs.uncertainty == "none"].limit_km.iloc[0]).all()  # its own aircraft's limit
    stats = pd.read_csv(out / "stats.csv")
    assert list(stats.uncertainty) == ["none", "light", "none", "light"]
    assert (out / "figures" / "robustness.png").is_file()
    degradation = markdown_rows(out / "robustness.md")
    assert degradation[0] == ["controller", "uncertainty", "LC2 turbulence"]
    assert [row[:2] for row in degradation[1:]] == [["lqr", "none"], ["lqr", "light"], ["lqr-glide", "none"],
                                                    ["lqr-glide", "light"]]
    assert "uncertainty" in (out / "summary.md").read_text().splitlines()[0]
    assert (out / "trajectories" / "lqr_LC2_turbulence_light_0.csv").is_file()


def test_an_unknown_uncertainty_level_is_exit_2(tmp_path, capsys):
    assert compare_main(["--controllers", "lqr", "--uncertainty", "extreme", "--out", str(tmp_path / "x")]) == 2
    assert ("--uncertainty: unknown uncertainty level 'extreme'; valid: none, light, moderate, severe, or LEVEL-PART "
            "with PART one of aero, mass, actuators, aircraft, sensors") in capsys.readouterr().err
