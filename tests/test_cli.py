"""glider-trim: the text and JSON reports and its one-line errors."""

from __future__ import annotations

import json

from glider_rl.cli import trim_main


def test_json_report_has_the_trim_and_modes(capsys):
    assert trim_main(["--launch", "LC2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    for key in ("alpha_deg", "theta_deg", "gamma_deg", "l_over_d", "rcf_deg", "lcf_deg", "residual"):
        assert key in report
    assert 2.0 < report["alpha_deg"] < 9.0
    assert {m["name"] for m in report["modes"]} >= {"short period", "phugoid", "Dutch roll", "roll", "spiral"}
    assert all({"name", "real", "imag"} <= set(m) for m in report["modes"])


def test_text_report_prints_the_modal_table(capsys):
    assert trim_main(["--launch", "lc1"]) == 0
    out = capsys.readouterr().out
    assert "Trimmed glide at LC1: 35500 ft, Mach 0.850" in out
    assert "short period" in out and "Dutch roll" in out


def test_unknown_launch_is_one_line_and_exit_2(capsys):
    assert trim_main(["--launch", "LC3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["glider-trim: error: unknown launch condition 'LC3'; valid: LC1, LC2"]


def test_lqr_report_gains_eigenvalues_and_margins(capsys):
    assert trim_main(["--launch", "LC2", "--lqr", "--json"]) == 0
    lqr = json.loads(capsys.readouterr().out)["lqr"]
    assert lqr["variant"] == "lqr" and len(lqr["K"]) == 2 and len(lqr["K"][0]) == 10
    assert max(re for re, _ in lqr["open_loop_eigenvalues"]) > 0.0
    assert max(re for re, _ in lqr["closed_loop_eigenvalues"]) < 0.0
    assert all(m["phase_margin_deg"] >= 60.0 for m in lqr["margins"])  # LQR's guaranteed 60 deg
    assert trim_main(["--launch", "LC1", "--lqr", "lqr-decoupled"]) == 0
    out = capsys.readouterr().out
    assert "lqr-decoupled at 35500 ft" in out and "PM" in out
