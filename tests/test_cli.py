"""glider-trim: the text and JSON reports and its one-line errors."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

import glider_rl.cli
from glider_rl.cli import COMMANDS, train_main, trim_main


def test_json_report_has_the_trim_and_modes(capsys):
    assert trim_main(["--launch", "LC2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    for key in ("alpha_deg", "theta_deg", "gamma_deg", "l_over_d", "rcf_deg", "lcf_deg", "residual"):
        assert key in report
    from glider_rl.dynamics.trim import trim_glide
    from glider_rl.sim.simulator import GliderSim

    assert report["alpha_deg"] == pytest.approx(trim_glide(GliderSim(), "LC2").alpha_deg, abs=1e-12)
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


TINY_TRAIN = ["--launch", "LC2", "--reward", "range", "--episodes", "2", "--quiet"]


def _tiny_config(tmp_path):
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps({"exploration_steps": 30, "chunk_size": 16, "eval_interval": 1,
                                "agent": {"buffer_size": 5000}}))
    return ["--config", str(path)]


def test_glider_train_writes_the_run_and_resumes(tmp_path, capsys):
    out = tmp_path / "run"
    assert train_main([*TINY_TRAIN, *_tiny_config(tmp_path), "--out", str(out)]) == 0
    config = json.loads((out / "config.json").read_text())
    assert config["train"]["episodes"] == 2 and config["seed"] == 0 and "torch" in config["versions"]
    assert "git_revision" in config
    assert train_main(["--episodes", "3", "--out", str(out), "--resume", "--quiet"]) == 0
    assert "3 episodes" in capsys.readouterr().out


def test_glider_train_bad_inputs_are_one_line_exit_2(tmp_path, capsys):
    out = tmp_path / "run"
    cases = [
        (["--launch", "LC7", "--episodes", "1", "--out", str(out)], "unknown launch condition 'LC7'"),
        (["--condition", "hail", "--episodes", "1", "--out", str(out)], "unknown condition 'hail'"),
        (["--reward", "fun", "--episodes", "1", "--out", str(out)], "unknown reward 'fun'"),
        (["--episodes", "-3", "--out", str(out)], "budget must be positive"),
        (["--episodes", "1", "--jobs", "0", "--out", str(out)], "--jobs must be at least 1, got 0"),
        (["--launch", "LC7", "--episodes", "1", "--jobs", "1000000000", "--out", str(out)],
         "unknown launch condition 'LC7'"),  # the error alone: --jobs is capped only once the input is good
        (["--episodes", "1", "--out", str(out), "--resume"], "cannot resume"),
    ]
    for argv, message in cases:
        assert train_main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0], (argv, err)
    assert train_main([*TINY_TRAIN, *_tiny_config(tmp_path), "--out", str(out)]) == 0
    assert train_main([*TINY_TRAIN, "--out", str(out)]) == 2
    assert "is not empty" in capsys.readouterr().err
    for argv, message in [(["--launch", "LC1"], "it cannot change --launch (the run has 'LC2')"),
                          (["--reward", "paper"], "it cannot change --reward (the run has 'range')"),
                          (["--seed", "3", "--condition", "wind"],
                           "it cannot change --condition (the run has 'calm'), --seed (the run has 0)"),
                          (["--dagger-rounds", "1"], "dagger_rounds needs demonstrator_labels")]:
        assert train_main(["--out", str(out), "--resume", "--quiet", *argv]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0], (argv, err)
    (out / "last.pt").write_bytes(b"garbage")
    assert train_main(["--out", str(out), "--resume", "--episodes", "3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"glider-train: error: checkpoint {out / 'last.pt'} is corrupt or not a glider-train checkpoint "
                   "(not a torch zip archive)"]
    (out / "config.json").write_text('{"argv": [], "controllers": ["lqr"]}')  # a comparison's folder
    assert train_main(["--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "is not a glider-train run's config (no 'train' entry" in err[0], err


def test_every_command_takes_jobs_the_same_way(capsys):
    """glider-train, glider-compare and glider-sweep share --jobs: the cores by default, under 1 refused with the
    command's own error, more than the cores capped with one line on stderr."""
    from glider_rl.cli.runner import worker_jobs
    from glider_rl.evaluation.scenarios import CompareError
    from glider_rl.parallel.workers import available_cores

    cores = available_cores()
    assert worker_jobs("glider-x", None, ValueError) == cores and worker_jobs("glider-x", 1, ValueError) == 1
    assert capsys.readouterr().err == ""
    assert worker_jobs("glider-x", cores + 5, ValueError) == cores
    assert capsys.readouterr().err == f"glider-x: --jobs {cores + 5} capped at the {cores} cores available\n"
    with pytest.raises(CompareError, match=r"^--jobs must be at least 1, got -1$"):
        worker_jobs("glider-x", -1, CompareError)


def test_trim_refuses_a_launch_outside_the_envelope(capsys):
    assert trim_main(["--launch", "LC1", "--mach", "0"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        "glider-trim: error: launch LC1: mach 0 is outside the aero tables' 0.2..0.95"]
    assert trim_main(["--launch", "LC1", "--altitude-ft", "-5"]) == 2
    assert "altitude_ft -5 is outside 0..60000 ft" in capsys.readouterr().err


def test_your_own_aircraft_through_trim_lqr_and_compare(tmp_path, capsys) -> None:
    """A 700 kg copy of the glider in its own JSBSim root: trimmed, designed for and limited as itself."""
    import json
    import shutil

    import pandas as pd

    from glider_rl.cli import compare_main, trim_main
    from glider_rl.sim.assets import jsbsim_root

    root = tmp_path / "root"
    shutil.copytree(jsbsim_root() / "aircraft", root / "aircraft")
    xml = root / "aircraft" / "vtail_glider" / "vtail_glider.xml"
    xml.write_text(xml.read_text().replace('<emptywt unit="KG"> 600.0 </emptywt>',
                                           '<emptywt unit="KG"> 700.0 </emptywt>'))
    trims = []
    for extra in ([], ["--root", str(root)]):
        assert trim_main(["--launch", "LC2", "--json", *extra]) == 0
        trims.append(json.loads(capsys.readouterr().out))
    assert trims[1]["alpha_deg"] > trims[0]["alpha_deg"] + 0.3  # heavier: more lift needed at the same Mach
    tables = []
    for name, extra in (("stock", []), ("heavy", ["--root", str(root)])):
        out = tmp_path / name
        assert compare_main(["--controllers", "lqr", "--launch", "LC2", "--runs", "1", "--max-flight-time-s", "30",
                             "--limit", "nominal", "--figures", "none", "--quiet", "--out", str(out), *extra]) == 0
        tables.append(pd.read_csv(out / "summary.csv"))
    stock, heavy = tables
    assert heavy.limit_km.iloc[0] != pytest.approx(stock.limit_km.iloc[0], rel=1e-3)
    assert not (heavy.range_km.to_numpy() == stock.range_km.to_numpy()).any()


def test_list_and_version(capsys) -> None:
    import glider_rl
    from glider_rl.cli import compare_main

    assert compare_main(["--list"]) == 0
    listing = capsys.readouterr().out
    assert "LC1    35500 ft, Mach 0.85" in listing and "wind+turbulence" in listing and "lqr-optimal" in listing
    assert "--task target controllers: energy, energy-lqg" in listing
    assert glider_rl.__version__ == __import__("importlib.metadata").metadata.version("glider-rl")


@pytest.mark.parametrize("name", COMMANDS)
def test_help_says_each_default_once_and_marks_what_is_required(name: str, capsys) -> None:
    """No ``(default: None)``, no option that says its default twice, required options marked (issue 27)."""
    with pytest.raises(SystemExit) as exited:
        getattr(glider_rl.cli, f"{name}_main")(["--help"])
    assert exited.value.code == 0
    text = capsys.readouterr().out
    options = re.split(r"\n  (?=-)", text.split("options:", 1)[1])
    assert len(options) > 2
    for option in options:
        flat = " ".join(option.split())
        assert "(default: None)" not in flat and "(default: False)" not in flat, flat
        assert flat.count("default") <= 1, flat
    if name == "train":
        assert any(o.lstrip().startswith("--out") and "required" in o for o in options)
        flat = " ".join(text.split())
        assert "A budget (--episodes or --steps) is required" in flat
        assert "paper: 8000 episodes, LC1, calm, reward paper" in flat and "ddpg: 120000 steps" in flat


def test_shipped_recipes_resolve_by_name(tmp_path, capsys) -> None:
    assert train_main(["--list-configs"]) == 0
    listed = {line.split(":")[0] for line in capsys.readouterr().out.splitlines()}
    assert {"ddpg", "paper"} <= listed
    out = tmp_path / "paper"
    assert train_main(["--config", "paper", "--episodes", "1", "--out", str(out), "--quiet"]) == 0
    train = json.loads((out / "config.json").read_text())["train"]
    assert (train["reward"], train["launch"], train["exploration"], train["episodes"]) == ("paper", "LC1", "random", 1)
    capsys.readouterr()
    assert train_main(["--config", "nosuch", "--out", str(tmp_path / "x")]) == 2
    assert capsys.readouterr().err.strip().startswith("glider-train: error: --config nosuch: no such file, nor a "
                                                       "shipped recipe (ddpg,")


def test_help_imports_neither_torch_nor_python_control() -> None:
    """--help answers in about a second: the learning and control stacks load once the options are parsed."""
    code = ("import contextlib, io, sys\nfrom glider_rl.cli import COMMANDS\nimport glider_rl.cli as cli\n"
            "for name in COMMANDS:\n"
            "    with contextlib.redirect_stdout(io.StringIO()):\n"
            "        try:\n            getattr(cli, name + '_main')(['--help'])\n"
            "        except SystemExit:\n            pass\n"
            "print([m for m in ('torch', 'control', 'ray') if m in sys.modules])")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"
