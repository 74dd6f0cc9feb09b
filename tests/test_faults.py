"""Faults with real processes and real signals: dead workers, a killed or interrupted parent, busy and bad --out.

A test-only hook (``glider_rl.hooks``, ``GLIDER_RL_PAUSE_AT``) pauses one process at a named point
so that the kill or the signal lands exactly there, not by timing luck.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from glider_rl.cli import compare_main
from glider_rl.hooks import ENV_VAR

TESTS = Path(__file__).resolve().parent
COMPARE = str(Path(sys.executable).parent / "glider-compare")
SMALL = ["--controllers", "lqr", "--launch", "LC2", "--condition", "calm", "--runs", "2",
         "--max-flight-time-s", "20", "--limit", "none", "--quiet"]


def start(argv: list[str], pause_at: str | None = None, hook_dir: Path | None = None) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(TESTS)}
    if pause_at is not None:
        env[ENV_VAR] = f"{pause_at}:{hook_dir}"
    return subprocess.Popen([COMPARE, *argv], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def wait_for(path: Path, timeout: float = 60.0) -> str:
    deadline = time.monotonic() + timeout
    while not path.exists() or not path.read_text().strip():
        assert time.monotonic() < deadline, f"{path} never appeared"
        time.sleep(0.05)
    return path.read_text().strip()


def running(pid: int) -> bool:
    """Alive and not a zombie."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state != "Z"


def test_a_killed_worker_is_retried_and_the_run_finishes(tmp_path: Path) -> None:
    hook = tmp_path / "hook"
    hook.mkdir()
    proc = start([*SMALL, "--out", str(tmp_path / "out"), "--jobs", "2"], "compare.fly", hook)
    worker = int(wait_for(hook / "paused"))
    os.kill(worker, signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    assert len(summary) == 3 and (summary.termination == "truncated").all()


def test_a_run_that_kills_every_worker_is_an_error_not_a_hang(tmp_path: Path) -> None:
    argv = ["--controllers", "ddpg", "lqr", "--policy", "policies_for_tests:KillsItsProcess", *SMALL[2:],
            "--out", str(tmp_path / "out"), "--jobs", "2"]
    proc = start(argv)
    _, err = proc.communicate(timeout=180)
    assert proc.returncode == 1, err
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    learned, lqr = summary[summary.controller == "ddpg"], summary[summary.controller == "lqr"]
    assert len(learned) == 3 and learned.termination.str.contains("worker process died twice").all()
    assert (lqr.termination == "truncated").all()
    assert "3 of 6 runs ended in an error" in err and "Traceback" not in err


def test_workers_stop_and_write_nothing_once_the_parent_is_killed(tmp_path: Path) -> None:
    hook = tmp_path / "hook"
    hook.mkdir()
    out = tmp_path / "out"
    proc = start([*SMALL, "--out", str(out), "--jobs", "2"], "compare.write", hook)
    worker = int(wait_for(hook / "paused"))  # it has flown its glide and is about to write it
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    written = sorted(p.name for p in (out / "trajectories").glob("*.csv")) if (out / "trajectories").exists() else []
    (hook / "release").touch()
    deadline = time.monotonic() + 5.0
    while running(worker) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not running(worker), "the worker outlived its parent"
    time.sleep(1.0)
    after = sorted(p.name for p in (out / "trajectories").glob("*.csv")) if (out / "trajectories").exists() else []
    assert after == written  # nothing landed after the parent died


def test_ctrl_c_stops_within_seconds_with_one_line(tmp_path: Path) -> None:
    hook = tmp_path / "hook"
    hook.mkdir()
    proc = start([*SMALL, "--out", str(tmp_path / "out"), "--jobs", "2"], "compare.fly", hook)
    worker = int(wait_for(hook / "paused"))
    sent = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)  # the terminal's Ctrl-C goes to the whole process group
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - sent < 3.0
    assert proc.returncode == 130
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "interrupted" in lines[0] and "--resume" in lines[0], err
    assert not running(worker)


def test_a_second_run_into_a_busy_out_is_refused(tmp_path: Path, capsys) -> None:
    hook = tmp_path / "hook"
    hook.mkdir()
    out = tmp_path / "out"
    first = start([*SMALL, "--out", str(out), "--jobs", "1"], "compare.fly", hook)
    wait_for(hook / "paused")
    assert compare_main([*SMALL, "--out", str(out), "--jobs", "1", "--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"glider-compare: error: --out {out} is in use by another run (pid {first.pid})"]
    (hook / "release").touch()
    _, first_err = first.communicate(timeout=120)
    assert first.returncode == 0, first_err
    assert len(pd.read_csv(out / "summary.csv")) == 3


def test_a_killed_comparison_resumes_to_the_same_summary(tmp_path: Path) -> None:
    whole = tmp_path / "whole"
    assert compare_main([*SMALL, "--out", str(whole), "--jobs", "1"]) == 0
    hook = tmp_path / "hook"
    hook.mkdir()
    out = tmp_path / "out"
    proc = start([*SMALL, "--out", str(out), "--jobs", "2"], "compare.write", hook)
    wait_for(hook / "paused")
    deadline = time.monotonic() + 60.0
    while len(list((out / "runs").glob("*.json"))) < 2:  # the other worker flies the other two runs
        assert time.monotonic() < deadline
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    (hook / "release").touch()
    assert not (out / "summary.csv").exists()
    assert compare_main([*SMALL, "--out", str(out), "--jobs", "2"]) == 2  # not empty: needs --resume or --force
    assert compare_main([*SMALL, "--out", str(out), "--jobs", "2", "--resume"]) == 0
    assert (out / "summary.csv").read_text() == (whole / "summary.csv").read_text()


@pytest.mark.parametrize("make", ["file", "under_a_file"])
def test_an_unusable_out_is_refused_before_flying(tmp_path: Path, capsys, make: str) -> None:
    target = tmp_path / "taken"
    target.write_text("not a folder")
    out = target if make == "file" else target / "sub"
    assert compare_main([*SMALL, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    expected = "is a file, not a directory" if make == "file" else "is not a writable directory"
    assert len(err) == 1 and expected in err[0], err


def test_force_clears_stale_results_and_resume_refuses_another_comparison(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "stale_figure.png").write_bytes(b"old")
    (out / ".summary.csv.abc.tmp").write_bytes(b"")  # a kill during an atomic write leaves these
    assert compare_main([*SMALL, "--out", str(out)]) == 2
    assert "is not empty; use --force" in capsys.readouterr().err
    assert compare_main([*SMALL, "--out", str(out), "--force", "--jobs", "1"]) == 0
    assert not (out / "stale_figure.png").exists() and not list(out.glob(".*.tmp"))
    other = [*SMALL, "--out", str(out), "--jobs", "1", "--resume", "--seed", "7"]
    assert compare_main(other) == 2
    assert "holds a different comparison (differs in --seed)" in capsys.readouterr().err


def test_jobs_beyond_the_cores_are_capped_once(tmp_path: Path, capsys) -> None:
    assert compare_main([*SMALL, "--out", str(tmp_path / "out"), "--jobs", "1000000000"]) == 0
    err = capsys.readouterr().err
    assert err.count("capped at the") == 1 and "--jobs 1000000000" in err
