"""The Ray backend: the same numbers as the process pool, a killed Ray worker loses nothing, two nodes both work."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from glider_rl.cli import compare_main, sweep_main
from glider_rl.common.pause import ENV_VAR
from glider_rl.evaluation import runner, scenarios

ray = pytest.importorskip("ray")
SMALL = ["--controllers", "lqr", "--launch", "LC2", "--condition", "calm", "turbulence", "--runs", "2",
         "--max-flight-time-s", "20", "--limit", "none", "--figures", "none", "--quiet"]


@pytest.fixture(autouse=True)
def _fresh_ray():
    yield
    ray.shutdown()


def test_ray_backend_gives_the_pools_summary_byte_for_byte(tmp_path: Path) -> None:
    assert compare_main([*SMALL, "--out", str(tmp_path / "pool"), "--jobs", "2"]) == 0
    assert compare_main([*SMALL, "--out", str(tmp_path / "ray"), "--backend", "ray"]) == 0
    assert (tmp_path / "ray" / "summary.csv").read_text() == (tmp_path / "pool" / "summary.csv").read_text()
    trajectories = sorted(p.name for p in (tmp_path / "ray" / "trajectories").iterdir())
    assert trajectories == sorted(p.name for p in (tmp_path / "pool" / "trajectories").iterdir())
    assert len(trajectories) == 5  # shipped back from the Ray workers and written here


def test_a_killed_ray_worker_does_not_lose_a_glide(tmp_path: Path) -> None:
    from test_faults import wait_for

    hook = tmp_path / "hook"
    hook.mkdir()
    env = {**os.environ, ENV_VAR: f"compare.fly:{hook}"}
    cmd = [str(Path(sys.executable).parent / "glider-compare"), *SMALL, "--out", str(tmp_path / "out"),
           "--backend", "ray"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    worker = int(wait_for(hook / "paused", timeout=300))  # Ray starts slowly on a loaded 2-core machine
    os.kill(worker, signal.SIGKILL)
    _, err = proc.communicate(timeout=180)
    assert proc.returncode == 0, err
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    assert len(summary) == 5 and (summary.termination == "truncated").all()


def test_two_nodes_both_fly_glides(tmp_path: Path) -> None:
    from ray.cluster_utils import Cluster

    cluster = Cluster(initialize_head=True, head_node_args={"num_cpus": 1})
    cluster.add_node(num_cpus=1)
    try:
        todo = scenarios.grid(["lqr"], ["LC2"], ["calm", "turbulence"], 4, seed=0)
        nodes: dict[str, int] = {}
        summary = runner.run_all(todo, None, tmp_path / "traj", 1, env_kwargs={"max_flight_time_s": 20.0},
                                  limit_mode="none", backend="ray", address=cluster.address, nodes=nodes)
        assert len(summary) == len(todo) == 9 and (summary.termination == "truncated").all()
        assert len(nodes) == 2 and sum(nodes.values()) == 9, nodes  # tasks ran on both nodes
    finally:
        ray.shutdown()
        cluster.shutdown()


def test_without_ray_the_backend_is_one_line_and_exit_2(tmp_path: Path, capsys, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray now raises ImportError
    assert compare_main([*SMALL, "--out", str(tmp_path / "c"), "--backend", "ray"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        "glider-compare: error: --backend ray needs Ray: pip install 'glider-rl[ray]'"]
    config = tmp_path / "tiny.json"
    config.write_text("{}")
    assert sweep_main(["--config", str(config), "--out", str(tmp_path / "s"), "--backend", "ray"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        "glider-sweep: error: --backend ray needs Ray: pip install 'glider-rl[ray]'"]
    assert not (tmp_path / "c").exists() and not (tmp_path / "s").exists()


def test_a_grid_value_that_is_not_a_config_field_is_refused(tmp_path: Path, capsys) -> None:
    config = tmp_path / "tiny.json"
    config.write_text('{"steps": 100}')
    argv = ["--config", str(config), "--out", str(tmp_path / "s"), "--backend", "local", "--grid", "agent.lr=1,2"]
    assert sweep_main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "trial seed0_agent.lr=1: unknown agent keys ['lr']" in err[0], err
