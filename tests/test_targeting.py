"""glider-compare --task target: common aim points, the miss tables, reachability judged apart, resume, ACMI."""

from __future__ import annotations

import pandas as pd
import pytest
from geographiclib.geodesic import Geodesic
from pyacmi import Acmi

from glider_rl.cli import compare_main
from glider_rl.evaluation.targeting import TARGET_COLUMNS, grid, markdown, per_cell
from glider_rl.viz.acmi import AIM_ID

FOOTPRINT = ["--footprint-bearings", "8", "--footprint-nodes", "30"]  # test_footprint's: one solve per session


def _row(run: int, miss: float, reachable: bool = True, termination: str = "ground") -> dict:
    return {"controller": "energy", "launch": "LC2", "condition": "calm", "run": run, "seed": run,
            "uncertainty": "none", "aim_reachable": reachable, "miss_m": miss, "termination": termination,
            "impact_speed_mps": 180.0, "flight_time_s": 600.0}


def test_cep50_is_the_median_miss_over_reachable_runs_and_shares_count_every_reachable_run() -> None:
    summary = pd.DataFrame([_row(0, 10.0), _row(1, 40.0), _row(2, 150.0), _row(3, 5000.0, reachable=False),
                            _row(4, 30.0, termination="alpha")])
    (cell,) = per_cell(summary).to_dict("records")
    assert cell["runs"] == 5 and cell["reachable_runs"] == 4
    assert cell["cep50_m"] == pytest.approx(40.0)  # median of 10, 40, 150: the alpha end and the unreachable apart
    assert cell["within_50m"] == pytest.approx(0.5)  # 2 of the 4 reachable runs: an envelope end is never within
    assert cell["within_200m"] == pytest.approx(0.75)
    assert cell["reached_ground_rate"] == pytest.approx(0.75) and cell["failures"] == "alpha:1"
    assert "| energy" in markdown(per_cell(summary)) and "uncertainty" not in markdown(per_cell(summary))


def test_every_controller_of_a_run_flies_the_same_seed() -> None:
    todo = grid(["energy", "other"], ["LC2"], ["calm"], 3, seed=7)
    by_run = {}
    for s in todo:
        by_run.setdefault(s.run, set()).add(s.seed)
    assert all(len(seeds) == 1 for seeds in by_run.values()) and len(todo) == 6


def test_compare_target_writes_the_miss_table_and_a_figure_and_resumes(tmp_path, capsys) -> None:
    out = tmp_path / "target"
    argv = ["--task", "target", "--controllers", "energy", "--launch", "LC2", "--runs", "2", "--seed", "100",
            *FOOTPRINT, "--out", str(out), "--jobs", "1", "--quiet", "--acmi"]
    assert compare_main(argv) == 0
    summary = pd.read_csv(out / "summary.csv")
    assert tuple(summary.columns) == TARGET_COLUMNS and len(summary) == 2
    assert (summary.controller == "energy").all() and (summary.termination == "ground").all()
    assert summary.aim_range_share.between(0.15, 0.90).all() and summary.aim_reachable.all()
    assert (summary.miss_m < 500.0).all()  # a glide of 100+ km ends near its aim point
    stats = pd.read_csv(out / "stats.csv")
    assert stats.cep50_m.iloc[0] == pytest.approx(summary.miss_m.median())
    assert (out / "figures" / "LC2_calm.png").stat().st_size > 20_000
    assert "CEP50 m" in (out / "summary.md").read_text()
    capsys.readouterr()
    assert compare_main([*argv, "--resume"]) == 0
    assert "resuming: 2 runs kept, 0 to fly" in capsys.readouterr().err
    assert pd.read_csv(out / "summary.csv").equals(summary)
    for run in summary.to_dict("records"):  # in Tacview the glide ends its miss away from the aim point on the ground
        acmi = Acmi()
        acmi.load_acmi(str(out / "trajectories" / f"cell_LC2_calm_{run['run']}.acmi"))
        glider, aim = acmi.objects["1"], acmi.objects[AIM_ID]
        end = run["flight_time_s"]
        assert aim.get_value("Name", 0.0) == "aim point" and aim.altitude(end) == 0.0
        miss = Geodesic.WGS84.Inverse(glider.latitude(end), glider.longitude(end), aim.latitude(end),
                                      aim.longitude(end))["s12"]
        assert miss == pytest.approx(run["miss_m"], rel=0.01, abs=2.0), run


def test_a_law_flown_through_the_commanding_interface_lands_where_the_law_lands(tmp_path) -> None:
    out = tmp_path / "commanded"
    assert compare_main(["--task", "target", "--controllers", "energy", "energy-commanded", "--launch", "LC2", "--runs",
                         "1", "--seed", "100", *FOOTPRINT, "--out", str(out), "--jobs", "1", "--quiet",
                         "--figures", "none"]) == 0
    direct, commanded = (row for _, row in pd.read_csv(out / "summary.csv").sort_values("controller").iterrows())
    assert direct.controller == "energy" and commanded.controller == "energy-commanded"
    assert direct.aim_downrange_m == commanded.aim_downrange_m  # the same run, the same aim point
    assert direct.termination == commanded.termination == "ground"
    assert commanded.miss_m < 15.0 and commanded.miss_m == pytest.approx(direct.miss_m, abs=10.0)  # 1.5 and 3.5 m


@pytest.mark.parametrize(("extra", "message"), [
    (["--controllers", "lqr"],
     "glider-compare: error: unknown controller 'lqr'; valid: learned, ddpg, energy, energy-lqg, mpc, mpc-lqg, "
     "energy-commanded, mpc-commanded"),
    (["--controllers", "learned"], "glider-compare: error: controller 'learned' (or 'ddpg') needs --policy (a "
                                   "glider-train .pt, an SB3 .zip or module:attr)"),
    (["--footprint-bearings", "2"], "glider-compare: error: --footprint-bearings must be at least 4, got 2"),
])
def test_compare_target_input_errors_are_one_line(tmp_path, capsys, extra, message) -> None:
    assert compare_main(["--task", "target", *extra, "--out", str(tmp_path / "x")]) == 2
    assert capsys.readouterr().err.strip() == message

