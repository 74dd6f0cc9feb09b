"""Any Stable-Baselines3 model through glider-compare: the algorithm from the zip, VecNormalize, spaces checked."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest
from stable_baselines3 import A2C, DDPG, PPO, SAC, TD3
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

from glider_rl.cli import compare_main
from glider_rl.controllers.learned import PolicyError, PolicySource, load, sb3_algorithm
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.evaluation.scenarios import NOMINAL_RUN, scenario_seed

SHORT = ["--launch", "LC2", "--condition", "calm", "--runs", "1", "--max-flight-time-s", "10", "--limit", "none",
         "--figures", "none", "--quiet", "--jobs", "1"]
def tiny() -> dict:
    """A fresh dict each time: SB3 writes into policy_kwargs."""
    return {"net_arch": [16]}


def _env(**kwargs) -> GliderEnv:
    return GliderEnv(launch="LC2", max_flight_time_s=10.0, **kwargs)


def _nominal_range(model, normalise=None, **env_kwargs) -> float:
    """The nominal calm LC2 glide of ``glider-compare`` flown here by hand with ``model.predict``."""
    env = _env(**env_kwargs)
    obs, info = env.reset(seed=scenario_seed(0, "LC2", "calm", NOMINAL_RUN))
    done = False
    while not done:
        action = model.predict(normalise.normalize_obs(obs) if normalise else obs, deterministic=True)[0]
        obs, _, terminated, truncated, info = env.step(action)
        done = terminated or truncated
    return info["downrange_m"] / 1000.0


def _compare(tmp_path, name: str, *extra: str) -> pd.DataFrame:
    out = tmp_path / name
    assert compare_main(["--controllers", "learned", *extra, *SHORT, "--out", str(out)]) == 0
    return pd.read_csv(out / "summary.csv")


@pytest.mark.parametrize("algorithm", [SAC, PPO])
def test_sac_and_ppo_zips_fly_as_they_fly_by_hand(tmp_path, algorithm) -> None:
    kwargs = {"n_steps": 16, "batch_size": 16} if algorithm is PPO else {"learning_starts": 10}
    model = algorithm("MlpPolicy", _env(), seed=0, device="cpu", policy_kwargs=tiny(), **kwargs)
    model.learn(32)
    model.save(tmp_path / "model.zip")
    summary = _compare(tmp_path, "out", "--policy", str(tmp_path / "model.zip"))
    label = algorithm.__name__.lower()
    assert set(summary.controller) == {label}
    nominal = summary[summary.run == NOMINAL_RUN].range_km.iloc[0]
    assert nominal == pytest.approx(_nominal_range(algorithm.load(tmp_path / "model.zip", device="cpu")), abs=1e-6)


def test_algorithm_read_from_the_zip(tmp_path) -> None:
    for algorithm in (TD3, DDPG, A2C):
        path = tmp_path / f"{algorithm.__name__}.zip"
        algorithm("MlpPolicy", _env(), device="cpu", policy_kwargs=tiny()).save(path)
        assert sb3_algorithm(str(path)) == algorithm.__name__
    (tmp_path / "not.zip").write_text("no")
    with pytest.raises(PolicyError, match="is not a Stable-Baselines3 model"):
        sb3_algorithm(str(tmp_path / "not.zip"))


def test_vecnormalize_statistics_are_applied(tmp_path, capsys) -> None:
    """With --vecnormalize the model flies as by hand with its statistics; without, as by hand on raw inputs, and
    glider-compare says so once, naming the statistics file beside the zip."""
    venv = VecNormalize(DummyVecEnv([_env]))
    model = SAC("MlpPolicy", venv, learning_starts=10, seed=0, device="cpu", policy_kwargs=tiny())
    model.learn(64)
    model.save(tmp_path / "sac.zip")
    venv.save(tmp_path / "vecnormalize.pkl")
    loaded = SAC.load(tmp_path / "sac.zip", device="cpu")
    stats = VecNormalize.load(str(tmp_path / "vecnormalize.pkl"), DummyVecEnv([_env]))
    stats.training = False
    with_stats = _compare(tmp_path, "with", "--policy", str(tmp_path / "sac.zip"),
                          "--vecnormalize", str(tmp_path / "vecnormalize.pkl"))
    assert "warning" not in capsys.readouterr().err
    without = _compare(tmp_path, "without", "--policy", str(tmp_path / "sac.zip"))
    warned = [line for line in capsys.readouterr().err.splitlines() if "warning" in line]
    assert warned == [f"glider-compare: warning: {tmp_path / 'sac.zip'} is flown on raw observations (no "
                      "--vecnormalize): a model trained under VecNormalize flies blind without its statistics; "
                      f"{tmp_path / 'vecnormalize.pkl'} is beside it: --vecnormalize {tmp_path / 'vecnormalize.pkl'}"]
    nominal = with_stats[with_stats.run == NOMINAL_RUN].range_km.iloc[0]
    assert nominal == pytest.approx(_nominal_range(loaded, stats), abs=1e-6)
    assert without[without.run == NOMINAL_RUN].range_km.iloc[0] == pytest.approx(_nominal_range(loaded), abs=1e-6)
    assert not np.allclose(with_stats.range_km, without.range_km)


def test_the_observation_mode_comes_from_the_model(tmp_path) -> None:
    model = SAC("MlpPolicy", _env(observation="extended", exclude_position=True), learning_starts=10, seed=0,
                device="cpu", policy_kwargs=tiny())
    model.learn(16)
    model.save(tmp_path / "extended.zip")
    summary = _compare(tmp_path, "out", "--policy", str(tmp_path / "extended.zip"), "--label", "sac-extended")
    assert set(summary.controller) == {"sac-extended"}
    nominal = summary[summary.run == NOMINAL_RUN].range_km.iloc[0]
    assert nominal == pytest.approx(_nominal_range(model, observation="extended", exclude_position=True), abs=1e-6)


def test_a_low_altitude_model_is_told_from_a_navigation_model_of_the_same_shape(tmp_path) -> None:
    """Both observe 18 values without the position; the bounds of the last (0-2,500 ft against +-1e10 ft s) tell."""
    for low_altitude, observation in ((True, "extended"), (False, "navigation")):
        env = _env(observation=observation, exclude_position=True, low_altitude=low_altitude)
        assert env.observation_space.shape == (18,)
        PPO("MlpPolicy", env, n_steps=16, batch_size=16, device="cpu", policy_kwargs=tiny()).save(tmp_path / "m.zip")
        learned = load(PolicySource(str(tmp_path / "m.zip")), course_deg=0.0)
        assert learned.env == {"observation": observation, "exclude_position": True, "low_altitude": low_altitude}


def test_a_benchmark_trials_control_rate_comes_from_its_result_json(tmp_path) -> None:
    model = PPO("MlpPolicy", _env(control_hz=5.0), n_steps=16, batch_size=16, seed=0, device="cpu",
                policy_kwargs=tiny())
    model.save(tmp_path / "model.zip")
    (tmp_path / "result.json").write_text('{"hyperparams": {"env_kwargs": {"control_hz": 5.0, "reward": "glide"}}}')
    summary = _compare(tmp_path, "out", "--policy", str(tmp_path / "model.zip"))
    nominal = summary[summary.run == NOMINAL_RUN].range_km.iloc[0]
    assert nominal == pytest.approx(_nominal_range(model, control_hz=5.0), abs=1e-6)
    assert nominal != pytest.approx(_nominal_range(model), abs=1e-3)  # at 10 Hz it flies another glide
    (tmp_path / "result.json").write_text("{not json")
    with pytest.raises(PolicyError, match=r"result\.json beside policy .* is not a glider-benchmark result"):
        load(PolicySource(str(tmp_path / "model.zip")), course_deg=0.0)


def test_a_model_for_another_env_is_refused_before_flying(tmp_path, capsys) -> None:
    PPO("MlpPolicy", gym.make("Pendulum-v1"), n_steps=16, batch_size=16, device="cpu").save(tmp_path / "pend.zip")
    out = tmp_path / "out"
    assert compare_main(["--controllers", "learned", "--policy", str(tmp_path / "pend.zip"), *SHORT,
                         "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "acts in Box(-2.0, 2.0, (1,), float32), not GliderEnv's" in err[0]
    assert not (out / "summary.csv").exists()


def test_a_class_in_the_current_directory_is_instantiated(tmp_path, monkeypatch) -> None:
    """``--policy mypolicy:Neutral``, as the README shows: the user's module beside them, the class instantiated."""
    (tmp_path / "mypolicy_here.py").write_text(
        "import numpy as np\n\n"
        "class Neutral:\n"
        "    made = 0\n\n"
        "    def __init__(self):\n"
        "        Neutral.made += 1\n\n"
        "    def reset(self):\n"
        "        pass\n\n"
        "    def __call__(self, obs):\n"
        "        return np.zeros(2, dtype=np.float32)\n")
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    assert compare_main(["--controllers", "learned", "--policy", "mypolicy_here:Neutral", *SHORT,
                         "--out", str(out)]) == 0
    summary = pd.read_csv(out / "summary.csv")
    assert set(summary.controller) == {"neutral"}
    by_hand = _env()
    by_hand.reset(seed=scenario_seed(0, "LC2", "calm", NOMINAL_RUN))
    done, info = False, {}
    while not done:
        *_, terminated, truncated, info = by_hand.step(np.zeros(2))
        done = terminated or truncated
    nominal = summary[summary.run == NOMINAL_RUN].range_km.iloc[0]
    assert nominal == pytest.approx(info["downrange_m"] / 1000.0, abs=1e-9)


def test_rl_zoo3_trains_on_the_shipped_hyperparameters_and_glider_compare_flies_it(tmp_path, capsys) -> None:
    """The README's rl-zoo3 command, a few hundred steps: it finds the env (--gym-packages), normalises it, and its
    model and statistics fly in glider-compare; without the statistics glider-compare names the file."""
    import subprocess
    import sys
    from pathlib import Path

    repo = Path(__file__).resolve().parents[1]
    command = [sys.executable, "-m", "rl_zoo3.train", "--algo", "sac", "--env", "glider_rl/VTailGlider-v0",
               "--gym-packages", "glider_rl", "-conf", str(repo / "configs" / "zoo" / "sac.yml"), "-n", "300",
               "--eval-freq", "-1", "--vec-env", "subproc", "--seed", "0", "-f", "logs", "-params",
               "learning_starts:100"]
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    run = tmp_path / "logs" / "sac" / "glider_rl-VTailGlider-v0_1"
    model, stats = run / "glider_rl-VTailGlider-v0.zip", run / "glider_rl-VTailGlider-v0" / "vecnormalize.pkl"
    assert model.is_file() and stats.is_file()
    summary = _compare(tmp_path, "zoo", "--policy", str(model), "--vecnormalize", str(stats))
    assert set(summary.controller) == {"sac"} and summary.range_km.notna().all()
    capsys.readouterr()
    _compare(tmp_path, "zoo-raw", "--policy", str(model))
    assert f"{stats} is beside it: --vecnormalize {stats}" in capsys.readouterr().err
