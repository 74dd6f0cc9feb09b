"""Faults with real processes and real signals: dead workers, a killed or interrupted parent, busy and bad --out.

A test-only hook (``glider_rl.common.pause``, ``GLIDER_RL_PAUSE_AT``) pauses one process at a named point
so that the kill or the signal lands exactly there, not by timing luck.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from glider_rl.cli import compare_main
from glider_rl.common.pause import ENV_VAR

pytestmark = pytest.mark.faults  # `make faults` (CI runs it after `make test`)
# `make faults` runs two tests at a time (--dist loadgroup): the tests marked BOTH_CORES (a comparison's two workers,
# a sweep's two trials; limits in seconds) one after another on one xdist worker, and the training runs, one thread
# each, beside them on the other
BOTH_CORES = pytest.mark.xdist_group("both-cores")

TESTS = Path(__file__).resolve().parent
COMPARE = str(Path(sys.executable).parent / "glider-compare")
SMALL = ["--controllers", "lqr", "--launch", "LC2", "--condition", "calm", "--runs", "2",
         "--max-flight-time-s", "20", "--limit", "none", "--figures", "none", "--quiet"]


def start(argv: list[str], pause_at: str | None = None, hook_dir: Path | None = None,
          sigint_ignored: bool = False) -> subprocess.Popen:
    """``glider-compare argv`` in its own session; ``sigint_ignored``: as a script's ``cmd &`` starts it."""
    env = {**os.environ, "PYTHONPATH": str(TESTS), "PYTHONFAULTHANDLER": "1"}  # SIGABRT dumps every thread
    if pause_at is not None:
        env[ENV_VAR] = f"{pause_at}:{hook_dir}"
    ignore = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if sigint_ignored else None  # kept across exec
    return subprocess.Popen([COMPARE, *argv], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=ignore)


def communicate(proc: subprocess.Popen, timeout: float) -> tuple[str, str]:
    """``proc.communicate``; on a hang, fail with where each of its threads was stuck (faulthandler on SIGABRT)."""
    try:
        return proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        exited = proc.poll()  # None: the process itself hangs; a code: something it started holds its pipes open
        session = subprocess.run(["ps", "-ww", "-o", "pid,ppid,stat,etime,args", "-s", str(proc.pid)],
                                 capture_output=True, text=True).stdout
        if exited is None:
            os.kill(proc.pid, signal.SIGABRT)
            time.sleep(2.0)  # faulthandler writes the stacks
        os.killpg(proc.pid, signal.SIGKILL)  # its workers hold the pipes open: end the whole session
        try:
            _, err = proc.communicate(timeout=10)
        except subprocess.TimeoutExpired as error:
            err = f"(its pipes are still open; so far:)\n{error.stderr}"
        pytest.fail(f"{proc.args[0]} not done {timeout} s on (exit status {exited}); its session:\n{session}\n"
                    f"its stderr (with every thread's stack if it hung):\n{err}")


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


@BOTH_CORES
def test_a_killed_worker_is_retried_and_the_run_finishes(tmp_path: Path) -> None:
    hook = tmp_path / "hook"
    hook.mkdir()
    proc = start([*SMALL, "--out", str(tmp_path / "out"), "--jobs", "2"], "compare.fly", hook)
    worker = int(wait_for(hook / "paused"))
    os.kill(worker, signal.SIGKILL)
    _, err = communicate(proc, timeout=120)
    assert proc.returncode == 0, err
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    assert len(summary) == 3 and (summary.termination == "truncated").all()


@BOTH_CORES
def test_a_run_that_kills_every_worker_is_an_error_not_a_hang(tmp_path: Path) -> None:
    argv = ["--controllers", "ddpg", "lqr", "--policy", "policies_for_tests:KillsItsProcess", "--label", "ddpg",
            *SMALL[2:],
            "--out", str(tmp_path / "out"), "--jobs", "2"]
    proc = start(argv)
    _, err = communicate(proc, timeout=180)
    assert proc.returncode == 1, err
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    learned, lqr = summary[summary.controller == "ddpg"], summary[summary.controller == "lqr"]
    assert len(learned) == 3 and learned.termination.str.contains("worker process died twice").all()
    assert (lqr.termination == "truncated").all()
    assert "3 of 6 runs ended in an error" in err and "Traceback" not in err


@BOTH_CORES
def test_workers_stop_and_write_nothing_once_the_parent_is_killed(tmp_path: Path) -> None:
    hook = tmp_path / "hook"
    hook.mkdir()
    out = tmp_path / "out"
    # two glides (run 0 and the nominal): one worker pauses; the other's write must land before the kill, or it
    # could straddle the kill and land after the listing below (it did, once, on an idle machine)
    proc = start([*SMALL, "--runs", "1", "--out", str(out), "--jobs", "2"], "compare.write", hook)
    worker = int(wait_for(hook / "paused"))  # it has flown its glide and is about to write it
    deadline = time.monotonic() + 60.0
    while not list((out / "trajectories").glob("*.csv")) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    written = sorted(p.name for p in (out / "trajectories").glob("*.csv")) if (out / "trajectories").exists() else []
    assert len(written) == 1  # the other worker's glide
    (hook / "release").touch()
    deadline = time.monotonic() + 5.0
    while running(worker) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not running(worker), "the worker outlived its parent"
    time.sleep(1.0)
    after = sorted(p.name for p in (out / "trajectories").glob("*.csv")) if (out / "trajectories").exists() else []
    assert after == written  # nothing landed after the parent died


@BOTH_CORES
def test_ctrl_c_stops_within_seconds_with_one_line(tmp_path: Path) -> None:
    hook = tmp_path / "hook"
    hook.mkdir()
    proc = start([*SMALL, "--out", str(tmp_path / "out"), "--jobs", "2"], "compare.fly", hook)
    worker = int(wait_for(hook / "paused"))
    sent = time.monotonic()
    os.killpg(proc.pid, signal.SIGINT)  # the terminal's Ctrl-C goes to the whole process group
    _, err = communicate(proc, timeout=30)
    assert time.monotonic() - sent < 3.0
    assert proc.returncode == 130
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "interrupted" in lines[0] and "--resume" in lines[0], err
    assert not running(worker)


@BOTH_CORES
@pytest.mark.parametrize(("to_group", "sigint_ignored", "jobs"),
                         [(False, False, 2), (True, False, 2), (False, True, 1), (False, True, 2)])
def test_sigterm_stops_as_ctrl_c_does_with_status_143(tmp_path: Path, to_group: bool, sigint_ignored: bool,
                                                      jobs: int) -> None:
    """What Slurm, Kubernetes (the parent alone) and ``timeout`` (the process group) send; also to a comparison
    started in a script's background, with SIGINT ignored: with one job it used to ignore SIGTERM too, and fly on to
    its end."""
    hook = tmp_path / "hook"
    hook.mkdir()
    proc = start([*SMALL, "--out", str(tmp_path / "out"), "--jobs", str(jobs)], "compare.fly", hook, sigint_ignored)
    worker = int(wait_for(hook / "paused"))
    (os.killpg if to_group else os.kill)(proc.pid, signal.SIGTERM)
    _, err = communicate(proc, timeout=30)
    assert proc.returncode == 143
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("glider-compare: terminated (SIGTERM);") and "--resume" in lines[0]
    assert not running(worker)


@BOTH_CORES
def test_a_closed_pipe_ends_quietly(tmp_path: Path) -> None:
    """``glider-compare --list | head -0``: the reader is gone before the first line is written."""
    proc = subprocess.Popen([COMPARE, "--list"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # long before the interpreter has imported glider_rl
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 141 and err == ""


@BOTH_CORES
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
    _, first_err = communicate(first, timeout=120)
    assert first.returncode == 0, first_err
    assert len(pd.read_csv(out / "summary.csv")) == 3


@BOTH_CORES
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


@BOTH_CORES
@pytest.mark.parametrize("make", ["file", "under_a_file"])
def test_an_unusable_out_is_refused_before_flying(tmp_path: Path, capsys, make: str) -> None:
    target = tmp_path / "taken"
    target.write_text("not a folder")
    out = target if make == "file" else target / "sub"
    assert compare_main([*SMALL, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    expected = "is a file, not a directory" if make == "file" else "is not a writable directory"
    assert len(err) == 1 and expected in err[0], err


@BOTH_CORES
def test_force_clears_stale_results_and_resume_refuses_another_comparison(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "stale_figure.png").write_bytes(b"old")
    assert compare_main([*SMALL, "--out", str(out), "--force"]) == 2  # not a run's folder: never cleared
    assert "holds files that no glider-rl run wrote" in capsys.readouterr().err
    (out / ".lock").write_text("")  # an earlier run's folder
    (out / ".summary.csv.abc.tmp").write_bytes(b"")  # a kill during an atomic write leaves these
    assert compare_main([*SMALL, "--out", str(out)]) == 2
    assert "is not empty; use --force" in capsys.readouterr().err
    assert compare_main([*SMALL, "--out", str(out), "--force", "--jobs", "1"]) == 0
    assert not (out / "stale_figure.png").exists() and not list(out.glob(".*.tmp"))
    other = [*SMALL, "--out", str(out), "--jobs", "1", "--resume", "--seed", "7"]
    assert compare_main(other) == 2
    assert "holds a different comparison (differs in --seed)" in capsys.readouterr().err


@pytest.fixture
def small_disk(tmp_path: Path):
    """A 64 KiB tmpfs (root only: CI runs as root), grown by ``grow()`` to free the space."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)], capture_output=True).returncode:
        pytest.skip("mounting a tmpfs needs root")

    def grow() -> None:
        subprocess.run(["mount", "-o", "remount,size=16m", str(disk)], check=True)

    yield disk, grow
    subprocess.run(["umount", "-l", str(disk)], check=False)


@BOTH_CORES
def test_a_full_disk_is_one_line_exit_1_and_resumes(tmp_path: Path, small_disk, capsys) -> None:
    disk, grow = small_disk
    argv = [*SMALL, "--max-flight-time-s", "60", "--jobs", "1"]
    assert compare_main([*argv, "--out", str(tmp_path / "whole")]) == 0
    assert compare_main([*argv, "--out", str(disk / "out")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "No space left on device" in err[0] and "(free the space, then --resume)" in err[0], err
    grow()
    assert compare_main([*argv, "--out", str(disk / "out"), "--resume"]) == 0
    assert (disk / "out" / "summary.csv").read_text() == (tmp_path / "whole" / "summary.csv").read_text()


@BOTH_CORES
def test_jobs_beyond_the_cores_are_capped_once(tmp_path: Path, capsys) -> None:
    assert compare_main([*SMALL, "--out", str(tmp_path / "out"), "--jobs", "1000000000"]) == 0
    err = capsys.readouterr().err
    assert err.count("capped at the") == 1 and "--jobs 1000000000" in err


# ----------------------------------------------------------------------------- glider-train
TRAIN = str(Path(sys.executable).parent / "glider-train")
# The buffer wraps (rollback must restore old rows); the integral LQR demonstrates and labels every state (its
# integral must restart each glide), with 3-step returns (the open window is part of the checkpoint), and half the
# episodes handed over by the demonstrator (the handover draw must repeat on resume); then a DAgger round of two
# glides, flown on two worker processes (a round interrupted is flown again from its start)
TINY_RUN = {"launch": "LC2", "reward": "range", "steps": 300, "exploration_steps": 60, "chunk_size": 16,
            "eval_interval": 2, "checkpoint_interval": 1, "pretrain_steps": 30, "max_flight_time_s": 10.0,
            "exploration": "lqr", "demonstrator": "lqr-integral", "demonstrator_labels": True,
            "handover_share": 0.5, "handover_energy_ft": [41_700.0, 42_100.0],  # LC2 starts at 42,200 ft
            "dagger_rounds": 1, "dagger_episodes": 2, "dagger_fit_steps": 20,
            "agent": {"buffer_size": 200, "hidden": [32, 32], "n_step": 3, "bc_weight": 2.5, "td3": True}}


def train_run(argv: list[str], pause_at: str | None = None, hook_dir: Path | None = None) -> subprocess.Popen:
    env = {**os.environ, "PYTHONFAULTHANDLER": "1"}
    if pause_at is not None:
        env[ENV_VAR] = f"{pause_at}:{hook_dir}"
    return subprocess.Popen([TRAIN, *argv, "--quiet"], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)


def finished_state(out: Path) -> tuple[pd.DataFrame, dict]:
    import torch

    from glider_rl.rl.ddpg import load_checkpoint

    progress = pd.read_csv(out / "progress.csv").drop(columns="wall_s")
    last = load_checkpoint(out / "last.pt")
    best = torch.load(out / "best.pt", weights_only=True)
    return progress, {"last": last["agent"]["actor"], "critic": last["agent"]["critics"],
                      "best": best["agent"]["actor"], "steps": last["env_steps"], "buffer": last["buffer"]}


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    import json

    base = tmp_path_factory.mktemp("train")
    config = base / "tiny.json"
    config.write_text(json.dumps(TINY_RUN))
    out = base / "whole"
    proc = train_run(["--config", str(config), "--out", str(out)])
    _, err = communicate(proc, timeout=300)
    assert proc.returncode == 0, err
    return config, out


@pytest.mark.parametrize(("point", "sig"), [("train.explore", signal.SIGKILL), ("train.pretrain", signal.SIGINT),
                                            ("train.learn", signal.SIGKILL), ("train.learn", signal.SIGINT),
                                            ("train.save", signal.SIGKILL), ("train.evaluate", signal.SIGINT),
                                            ("train.handover", signal.SIGINT), ("train.learn", signal.SIGTERM),
                                            ("train.dagger", signal.SIGINT), ("train.refit", signal.SIGKILL)])
def test_train_resumes_to_the_uninterrupted_result(tmp_path: Path, uninterrupted, point: str, sig: int) -> None:
    import torch

    config, whole = uninterrupted
    hook, out = tmp_path / "hook", tmp_path / "run"
    hook.mkdir()
    proc = train_run(["--config", str(config), "--out", str(out)], point, hook)
    wait_for(hook / "paused")
    os.kill(proc.pid, sig)
    (hook / "release").touch()
    _, err = communicate(proc, timeout=120)
    if sig == signal.SIGINT:
        assert proc.returncode == 130 and "Traceback" not in err, err
        assert err.strip().splitlines()[-1].startswith("glider-train: interrupted after")
        assert str(out / "last.pt") in err  # where the resume point is
    elif sig == signal.SIGTERM:  # as Ctrl-C: the last whole episode saved, no episode lost
        assert proc.returncode == 143 and "Traceback" not in err, err
        assert err.strip().splitlines()[-1].startswith("glider-train: terminated (SIGTERM) after")
    else:
        assert proc.returncode == -signal.SIGKILL
    resumed = train_run(["--out", str(out), "--resume"])
    _, err = communicate(resumed, timeout=300)
    assert resumed.returncode == 0, err
    progress, state = finished_state(out)
    expected_progress, expected = finished_state(whole)
    pd.testing.assert_frame_equal(progress, expected_progress)
    assert state["steps"] == expected["steps"]
    for part in ("last", "critic", "best"):
        for name, tensor in expected[part].items():
            assert torch.equal(state[part][name], tensor), (part, name)
    for name, tensor in expected["buffer"].items():
        assert torch.equal(torch.as_tensor(state["buffer"][name]), torch.as_tensor(tensor)), name


def pool_workers(trainer: int) -> set[int]:
    """The worker processes of ``trainer``'s pool now: the children of its forkserver."""
    # -ww: a narrow COLUMNS in the environment cuts the args column before "forkserver" (a CI run failed on it)
    listed = subprocess.run(["ps", "-ww", "-o", "pid=,ppid=,args=", "-s", str(trainer)], capture_output=True,
                            text=True)
    rows = [line.split(None, 2) for line in listed.stdout.splitlines()]
    servers = {int(pid) for pid, ppid, args in rows if int(ppid) == trainer and "forkserver" in args}
    return {int(pid) for pid, ppid, _ in rows if int(ppid) in servers}


def test_a_dagger_glide_that_kills_its_worker_twice_ends_the_run_in_one_line(tmp_path: Path, uninterrupted) -> None:
    """Both workers of the round killed under their glides, then the worker that flies the first of them again
    alone: WorkerLost, exit 1, one line naming the glide; last.pt is the checkpoint before the round, so --resume
    ends as the whole run."""
    import torch

    config, whole = uninterrupted
    hook, out = tmp_path / "hook", tmp_path / "run"
    hook.mkdir()
    proc = train_run(["--config", str(config), "--out", str(out), "--jobs", "2"], "train.dagger", hook)
    first = int(wait_for(hook / "paused"))
    deadline = time.monotonic() + 30.0
    while len(workers := pool_workers(proc.pid)) < 2:  # the round's two glides, each on its own worker
        assert time.monotonic() < deadline, workers
        time.sleep(0.05)
    assert first in workers
    # both: a worker that stays up keeps the pool from seeing the other's death until its glide ends (CPython
    # 3.11 wakes the pool's manager thread before it spawns a submitted task's worker)
    for pid in workers:
        os.kill(pid, signal.SIGKILL)
    (hook / "paused").unlink()  # the next to pause flies a glide again alone
    again = int(wait_for(hook / "paused"))
    assert again not in workers
    os.kill(again, signal.SIGKILL)
    (hook / "release").touch()
    _, err = communicate(proc, timeout=120)
    assert proc.returncode == 1, err
    assert re.fullmatch(r"glider-train: error: DAgger glide \d+: its worker process died twice \(killed, or "
                        r"crashed\); --resume flies the round again", err.strip()), err
    resumed = train_run(["--out", str(out), "--resume"])
    _, err = communicate(resumed, timeout=300)
    assert resumed.returncode == 0, err
    _, state = finished_state(out)
    _, expected = finished_state(whole)
    for name, tensor in expected["last"].items():
        assert torch.equal(state["last"][name], tensor), name


def test_a_second_ctrl_c_is_clean_and_a_finished_run_is_not_extended(tmp_path: Path, uninterrupted) -> None:
    config, _ = uninterrupted
    hook, out = tmp_path / "hook", tmp_path / "run"
    hook.mkdir()
    proc = train_run(["--config", str(config), "--out", str(out)], "train.learn", hook)
    wait_for(hook / "paused")
    os.kill(proc.pid, signal.SIGINT)
    os.kill(proc.pid, signal.SIGINT)
    (hook / "release").touch()
    _, err = communicate(proc, timeout=120)
    assert proc.returncode == 130 and "Traceback" not in err, err
    assert train_run(["--out", str(out), "--resume"]).wait(timeout=300) == 0
    rows = pd.read_csv(out / "progress.csv")
    again = train_run(["--out", str(out), "--resume"])
    stdout, _ = communicate(again, timeout=120)
    assert again.returncode == 0 and "already finished" in stdout
    pd.testing.assert_frame_equal(pd.read_csv(out / "progress.csv"), rows)  # no duplicate evaluation row


@pytest.mark.parametrize(("field", "value", "message"), [
    ("steps", "100", "config field steps must be an integer or null, got '100'"),
    ("steps", 100.5, "config field steps must be an integer or null, got 100.5"),
    ("steps", True, "config field steps must be an integer or null, got True"),
    ("demo_alpha_deg", 3, "config field demo_alpha_deg must be a list of numbers, got 3"),
    ("agent", {"hidden": 400}, "config field agent.hidden must be a list of 2 integers, got 400"),
])
def test_train_config_types_are_checked_before_anything_starts(tmp_path: Path, capsys, field, value,
                                                               message) -> None:
    import json

    from glider_rl.cli import train_main

    config = tmp_path / "bad.json"
    config.write_text(json.dumps({**TINY_RUN, field: value}))
    out = tmp_path / "run"
    assert train_main(["--config", str(config), "--out", str(out), "--quiet"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [f"glider-train: error: {message}"]
    assert not out.exists()  # nothing left behind


def test_train_force_clears_and_resume_refuses_a_new_config(tmp_path: Path, capsys, uninterrupted) -> None:
    from glider_rl.cli import train_main

    config, _ = uninterrupted
    out = tmp_path / "run"
    out.mkdir()
    (out / ".lock").write_text("")  # an earlier run's folder, which --force may clear
    (out / "best.pt").write_bytes(b"another run's model")
    (out / ".last.pt.x1.tmp").write_bytes(b"")
    assert train_main(["--config", str(config), "--out", str(out), "--quiet"]) == 2
    assert "is not empty; use --force" in capsys.readouterr().err
    assert train_main(["--out", str(out), "--resume", "--config", str(config), "--quiet"]) == 2
    assert "--config cannot change it" in capsys.readouterr().err
    assert train_main(["--config", str(config), "--out", str(out), "--force", "--quiet", "--steps", "30"]) == 0
    assert not list(out.glob(".*.tmp"))
    assert (out / "best.pt").read_bytes() != b"another run's model"


def test_train_on_a_full_disk_is_one_line_exit_1(small_disk, uninterrupted) -> None:
    disk, _ = small_disk
    config, _ = uninterrupted
    proc = train_run(["--config", str(config), "--out", str(disk / "run")])
    _, err = communicate(proc, timeout=120)
    assert proc.returncode == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("glider-train: error:") and "No space left" in lines[0], err
    assert not list((disk / "run").glob(".*.tmp"))  # no half-written checkpoint left behind


@BOTH_CORES
def test_a_stopped_sweep_resumes_to_the_uninterrupted_trials(tmp_path: Path, uninterrupted) -> None:
    """Ctrl-C stops the Tune sweep; --resume restores it, and each trial resumes from its own last.pt."""
    import torch

    pytest.importorskip("ray")
    config, whole = uninterrupted
    hook, out = tmp_path / "hook", tmp_path / "sweep"
    hook.mkdir()
    argv = [str(Path(sys.executable).parent / "glider-sweep"), "--config", str(config), "--seeds", "0", "1",
            "--out", str(out), "--eval-launch", "LC2", "--eval-condition", "calm", "--eval-runs", "1",
            "--eval-max-flight-time-s", "20"]
    env = {**os.environ, "PYTHONFAULTHANDLER": "1", ENV_VAR: f"train.learn:{hook}"}
    proc = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for(hook / "paused", timeout=120)
    os.kill(proc.pid, signal.SIGINT)
    (hook / "release").touch()
    _, err = communicate(proc, timeout=180)
    assert proc.returncode == 130, err
    assert "continue with --resume" in err and not (out / "sweep.csv").exists()
    resumed = subprocess.run([*argv, "--resume"], capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    table = pd.read_csv(out / "sweep.csv")
    assert table.trial.tolist() == ["seed0", "seed1"] and (table.env_steps >= TINY_RUN["steps"]).all()
    progress0 = pd.read_csv(out / "trials" / "seed0" / "progress.csv")
    assert table.time_to_best_s[0] == progress0[progress0.best].wall_s.iloc[-1] <= table.wall_s[0]
    assert table.time_to_policy_s.isna().all()  # 10 s glides never reach the ground
    header = [cell.strip() for cell in (out / "sweep.md").read_text().splitlines()[0].split("|")[1:-1]]
    assert header[:3] == ["grid point", "seeds", "median range km [95 % CI]"]
    assert (out / "learning_curves.png").stat().st_size > 10_000
    # seed 0 is the uninterrupted fixture's run: the stopped and restored trial ends exactly there
    progress, state = finished_state(out / "trials" / "seed0")
    expected_progress, expected = finished_state(whole)
    pd.testing.assert_frame_equal(progress, expected_progress)
    for name, tensor in expected["last"].items():
        assert torch.equal(state["last"][name], tensor), name
