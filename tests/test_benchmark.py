"""glider-benchmark: rl-zoo3 hyperparameters, a from-scratch trial that repeats itself, and a smoke run on Ray Tune."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from glider_rl.cli import benchmark_main
from glider_rl.sim.assets import configs_dir
from glider_rl.training import benchmark

HYPERPARAMS = configs_dir() / "benchmark"
TINY = ["--algos", "ppo", "--rungs", "Stabilise", "--steps", "256", "--eval-every", "256", "--curve-episodes", "1",
        "--eval-episodes", "1"]


def test_the_shipped_hyperparameters_cover_every_rung_and_algorithm() -> None:
    from glider_rl.envs.ladder import LADDER

    for algo in benchmark.ALGOS:
        for rung in benchmark.RUNGS:
            entry = benchmark.hyperparams(algo, LADDER[rung], HYPERPARAMS)
            assert entry["n_timesteps"] > 0 and entry["normalize"]  # true, or VecNormalize's keywords
            benchmark.check_entry(algo, LADDER[rung], entry)  # every keyword SB3's, every env_kwargs the rung's
    assert benchmark.hyperparams("td3", LADDER["Glide"], HYPERPARAMS)["env_kwargs"]["glide"]["level"] == 1.0


def test_hyperparameter_files_that_do_not_serve_are_named(tmp_path: Path) -> None:
    with pytest.raises(benchmark.BenchmarkError, match=r"no hyperparameters for sac: .*sac\.yml is not a file"):
        benchmark.hyperparams("sac", "glider_rl/VTailGlider-Stabilise-v0", tmp_path)
    (tmp_path / "sac.yml").write_text("other/Env-v0:\n  n_timesteps: 10\n")
    with pytest.raises(benchmark.BenchmarkError, match="has no entry for glider_rl/VTailGlider-Stabilise-v0; it has "
                                                       "other/Env-v0"):
        benchmark.hyperparams("sac", "glider_rl/VTailGlider-Stabilise-v0", tmp_path)
    (tmp_path / "sac.yml").write_text("glider_rl/VTailGlider-Stabilise-v0:\n  policy_kwargs: 'dict(net_arch=[8])'\n")
    with pytest.raises(benchmark.BenchmarkError, match="has a Python expression"):
        benchmark.hyperparams("sac", "glider_rl/VTailGlider-Stabilise-v0", tmp_path)


@pytest.mark.parametrize("entry, message", [
    ("  learnin_rate: 0.001\n", "ppo on glider_rl/VTailGlider-Stabilise-v0: learnin_rate not a keyword of SB3's PPO"),
    ("  env_kwargs: {stabilise: {level: 2.0}}\n", "env_kwargs refused: curriculum level must be a number in [0, 1]"),
    ("  env_kwargs: {stabilise: {roll: 10}}\n", "env_kwargs refused: StabiliseConfig: "),
    ("  normalize: {norm_rewards: false}\n", "normalize: norm_rewards not a keyword of VecNormalize"),
    ("  normalize: 1\n", "normalize must be true, false or a mapping of VecNormalize's keywords, got 1"),
])
def test_an_entry_its_trial_would_fail_on_is_refused_before_any_trial(tmp_path: Path, capsys, entry: str,
                                                                      message: str) -> None:
    (tmp_path / "ppo.yml").write_text("glider_rl/VTailGlider-Stabilise-v0:\n  n_timesteps: 256\n" + entry)
    out = tmp_path / "b"
    assert benchmark_main([*TINY, "--backend", "local", "--hyperparams", str(tmp_path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not out.exists()


def test_normalize_takes_rl_zoo3s_mapping_and_the_algorithms_discount() -> None:
    assert benchmark.normalize_kwargs({"normalize": True}) == {"gamma": 0.99}
    assert benchmark.normalize_kwargs({"normalize": {"norm_reward": False, "gamma": 0.5}, "gamma": 0.95}) == {
        "norm_reward": False, "gamma": 0.95}


@pytest.mark.parametrize("extra, message", [
    (["--steps", "0"], "--steps must be a positive number of env steps"),
    (["--seeds", "1", "1"], "--seeds must be distinct and non-negative"),
    (["--eval-episodes", "0"], "--curve-episodes and --eval-episodes must be at least 1"),
    (["--hyperparams", "/nonexistent"], "no hyperparameters for ppo: /nonexistent/ppo.yml is not a file"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path: Path, capsys, extra: list[str], message: str) -> None:
    assert benchmark_main([*TINY, "--backend", "local", "--out", str(tmp_path / "b"), *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("glider-benchmark: error:") and message in err[0], err
    assert not (tmp_path / "b").exists()


def test_a_trial_from_the_same_seed_trains_the_same_learner(tmp_path: Path) -> None:
    trial = benchmark.BenchmarkTrial("sac", "Stabilise", 3, steps=300, eval_every=150, curve_episodes=1,
                                     eval_episodes=1).__dict__
    one = benchmark.train_trial({**trial}, str(tmp_path / "one"), str(HYPERPARAMS))
    two = benchmark.train_trial({**trial}, str(tmp_path / "two"), str(HYPERPARAMS))
    assert one["scores"] == two["scores"] and one["env_steps"] == two["env_steps"] == 300
    curves = [pd.read_csv(tmp_path / name / "curve.csv") for name in ("one", "two")]
    assert len(curves[0]) == 2 and curves[0]["score"].tolist() == curves[1]["score"].tolist()
    import torch
    from stable_baselines3 import SAC

    params = [SAC.load(tmp_path / name / "model.zip", device="cpu").policy.state_dict() for name in ("one", "two")]
    assert all(torch.equal(params[0][k], params[1][k]) for k in params[0])


def test_a_trial_keeps_its_learner_at_its_best_curve_point(tmp_path: Path) -> None:
    (tmp_path / "sac.yml").write_text("glider_rl/VTailGlider-Stabilise-v0:\n  normalize: true\n"
                                      "  learning_starts: 50\n")  # learning from step 50: every curve point differs
    trial = benchmark.BenchmarkTrial("sac", "Stabilise", 1, steps=400, eval_every=100, curve_episodes=1,
                                     eval_episodes=1).__dict__
    result = benchmark.train_trial(trial, str(tmp_path / "full"), str(tmp_path))
    curve = pd.read_csv(tmp_path / "full" / "curve.csv")
    best = curve.loc[curve["score"].idxmax()]  # the first of equal scores: a later one must beat it
    assert result["best"]["env_steps"] == best["env_steps"]
    assert result["best"]["score"] == pytest.approx(best["score"], abs=1e-12)  # one episode, the curve's seed
    # the same seed trained to the best point alone (SAC's constant rate: the budget does not steer it)
    upto = benchmark.train_trial({**trial, "steps": int(best["env_steps"])}, str(tmp_path / "upto"), str(tmp_path))
    assert upto["score"] == result["best"]["score"]
    import torch
    from stable_baselines3 import SAC

    kept, alone = (SAC.load(tmp_path / sub / "model.zip", device="cpu").policy.state_dict()
                   for sub in ("full/best", "upto"))
    assert all(torch.equal(kept[k], alone[k]) for k in kept)
    record = json.loads((tmp_path / "full" / "best" / "result.json").read_text())  # best/ reads as a trial
    assert (record["env_steps"], record["score"], record["best_of"]) == (best["env_steps"], result["best"]["score"],
                                                                         "Stabilise_sac_seed1")
    assert record["hyperparams"] == result["hyperparams"] and "best" not in record
    assert (tmp_path / "full" / "best" / "vecnormalize.pkl").read_bytes() == (
        tmp_path / "upto" / "vecnormalize.pkl").read_bytes()


def test_a_smoke_run_on_ray_tune_writes_the_table_and_resumes_without_training(tmp_path: Path, capsys) -> None:
    pytest.importorskip("ray")
    import ray

    out = tmp_path / "bench"
    try:
        assert benchmark_main([*TINY, "--seeds", "0", "1", "--out", str(out)]) == 0
    finally:
        ray.shutdown()
    table = pd.read_csv(out / "summary.csv")
    ppo = table[table["method"] == "PPO"].iloc[0]
    assert (ppo["seeds"], ppo["env_steps"]) == (2, 2048)  # one rollout of PPO's 4 x 512 steps
    references = table.set_index("method")["iqm"]
    assert references["lqr"] >= 0.95 and references["random"] < 0.05
    assert (out / "curves.png").stat().st_size > 10_000
    results = {t: json.loads((out / "trials" / f"Stabilise_ppo_seed{t}" / "result.json").read_text()) for t in (0, 1)}
    assert all(r["finished"] and r["steps_per_s"] > 0 for r in results.values())
    assert "| Stabilise | PPO | 2 | 2,048 |" in (out / "summary.md").read_text()
    assert ppo["best_iqm_low"] <= ppo["best_iqm"] <= ppo["best_iqm_high"]
    stamp = (out / "trials" / "Stabilise_ppo_seed0" / "model.zip").stat().st_mtime_ns
    capsys.readouterr()
    assert benchmark_main([*TINY, "--seeds", "0", "1", "--out", str(out), "--resume", "--backend", "local"]) == 0
    assert (out / "trials" / "Stabilise_ppo_seed0" / "model.zip").stat().st_mtime_ns == stamp  # kept, not retrained
    assert pd.read_csv(out / "summary.csv").equals(table)
    assert "resuming: 2 of 2 trials kept" in capsys.readouterr().err
    other = [*TINY, "--seeds", "0", "1", "--out", str(out), "--resume", "--backend", "local", "--steps", "512"]
    assert benchmark_main(other) == 2
    assert "--resume: Stabilise_ppo_seed0 in" in capsys.readouterr().err


def test_the_scored_rung_keeps_what_the_policy_was_trained_to_see() -> None:
    entry = {"env_kwargs": {"exclude_position": True, "reward": "glide", "glide": {"level": 1.0}}}
    assert benchmark.seen_kwargs(entry) == {"exclude_position": True}
    held = {"env_kwargs": {**entry["env_kwargs"], "control_hz": 2.0}}  # a policy that acts at 2 Hz is scored at 2 Hz
    assert benchmark.seen_kwargs(held) == {"exclude_position": True, "control_hz": 2.0}
    radar = {"env_kwargs": {**entry["env_kwargs"], "low_altitude": True}}  # a channel the policy learned on
    assert benchmark.seen_kwargs(radar) == {"exclude_position": True, "low_altitude": True}
    shapes = []

    def hard_over(obs):
        shapes.append(obs.shape)
        return [1.0, -1.0]

    scores = benchmark.evaluate(hard_over, "glider_rl/VTailGlider-Glide-v0", [0], seen=benchmark.seen_kwargs(entry))
    assert scores == [0.0] and set(shapes) == {(17,)}  # the extended observation less P_N, P_E; a crash scores 0


def test_the_table_gives_the_median_over_seeds_not_the_mean() -> None:
    results = [{"rung": "Glide", "algo": "ppo", "seed": seed, "score": score, "env_steps": 800_768,
                "steps_per_s": 1000.0, "wall_s": 600.0} for seed, score in enumerate((0.57, 0.77, 0.0, 0.86, 0.0))]
    refs = pd.DataFrame([{"rung": "Glide", "method": "limit", "score": 1.0}])
    table = benchmark.summary(results, refs)
    ppo = table.iloc[0]
    assert ppo["median"] == pytest.approx(0.57) and ppo["min"] == 0.0 and ppo["max"] == pytest.approx(0.86)
    assert ppo["iqm"] == pytest.approx((0.57 + 0.0 + 0.77) / 3)  # rliable's IQM of five: the middle three (one 0)
    assert list(table["method"]) == ["PPO", "limit"]
