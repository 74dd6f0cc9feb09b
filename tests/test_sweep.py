"""The sweep's table: the time to policy read off a trial's progress rows."""

from __future__ import annotations

import math

import pandas as pd

from glider_rl.training.sweep import time_to_policy


def rows(*evaluations: tuple[int, float]) -> pd.DataFrame:
    """progress.csv rows: a training row between evaluations of (successes, wall_s)."""
    out = []
    for successes, wall_s in evaluations:
        out += [{"kind": "train", "successes": 1, "wall_s": wall_s - 1.0},
                {"kind": "eval", "successes": successes, "wall_s": wall_s}]
    return pd.DataFrame(out)


def test_time_to_policy_is_the_first_evaluation_where_every_glide_succeeded() -> None:
    progress = rows((2, 100.0), (4, 250.0), (3, 300.0), (4, 400.0))
    assert time_to_policy(progress, eval_episodes=4) == 250.0
    assert time_to_policy(progress, eval_episodes=1) == 100.0  # not the training row at 99 s, a success too
    assert math.isnan(time_to_policy(rows((3, 100.0)), eval_episodes=4))


def _sweep(out, config, *extra: str) -> int:
    from glider_rl.cli import sweep_main

    return sweep_main(["--config", str(config), "--out", str(out), "--backend", "local", *extra])


def test_repeated_seeds_and_grid_values_are_refused(tmp_path, capsys) -> None:
    config = tmp_path / "c.json"
    config.write_text('{"steps": 10}')
    for extra, message in [(["--seeds", "0", "0"], "--seeds gives 0 twice"),
                           (["--grid", "agent.tau=0.005,0.005"], "--grid 'agent.tau=0.005,0.005' gives 0.005 twice"),
                           (["--grid", "agent.tau=0.1", "agent.tau=0.2"], "--grid names 'agent.tau' twice"),
                           (["--jobs", "0"], "--jobs must be at least 1, got 0"),
                           (["--jobs", "1000000000", "--seeds", "0", "0"], "--seeds gives 0 twice")]:
        assert _sweep(tmp_path / "out", config, *extra) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and message in err[0], (extra, err)
    assert not (tmp_path / "out").exists()


def test_resume_refuses_a_sweep_started_with_another_config(tmp_path, capsys) -> None:
    import json

    from glider_rl.common.records import RunDirectory
    from glider_rl.training.sweep import RECORD

    out, config = tmp_path / "sweep", tmp_path / "c.json"
    config.write_text(json.dumps({"steps": 1200, "agent": {"actor_lr": 3e-4}}))
    started = {"config": {"steps": 1200, "agent": {"actor_lr": 1e-4}}, "seeds": [0], "grid": {},
               "eval_launch": ["LC1", "LC2"], "eval_condition": ["calm", "wind"], "eval_runs": 2,
               "eval_max_flight_time_s": None}
    folder = RunDirectory(out)
    folder.prepare()
    folder.release()
    (out / RECORD).write_text(json.dumps(started))
    assert _sweep(out, config, "--seeds", "0", "--resume") == 2
    assert "holds a sweep started otherwise; it differs in --config (agent)" in capsys.readouterr().err
    assert _sweep(out, config, "--seeds", "0", "1", "--resume") == 2
    assert "differs in --config (agent), --seeds" in capsys.readouterr().err
    (out / RECORD).write_text("garbage")
    assert _sweep(out, config, "--seeds", "0", "--resume") == 2
    assert "is not valid JSON" in capsys.readouterr().err
