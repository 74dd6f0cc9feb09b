"""The critic along a whole glide: a real glider-benchmark trial of the Glide, flown on the env it trained on."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from glider_rl.cli.critic import main as critic_main
from glider_rl.common.units import FT_TO_M, energy_height_ft
from glider_rl.evaluation.critic import reward_scale, trial, value_bands, values_along, whole_glide
from glider_rl.training import benchmark

ENTRY = """glider_rl/VTailGlider-Glide-v0:
  n_timesteps: 64
  policy: 'MlpPolicy'
  n_envs: 1
  normalize: true
  n_steps: 32
  batch_size: 32
  gamma: 0.9
  env_kwargs:
    reward: glide
    exclude_position: true
    control_hz: 5.0
    glide: {level: 1.0, episode_s: 20.0, score: false}
"""


@pytest.fixture(scope="module")
def trial_dir(tmp_path_factory) -> Path:
    """A PPO trial of 64 steps on the shaped glide reward at 5 Hz, its reward normalised by VecNormalize."""
    root = tmp_path_factory.mktemp("critic")
    (root / "ppo.yml").write_text(ENTRY)
    spec = benchmark.BenchmarkTrial("ppo", "Glide", 0, steps=64, eval_every=64, curve_episodes=1, eval_episodes=1)
    benchmark.train_trial(spec.__dict__, str(root / "trial"), str(root))
    return root / "trial"


def test_the_return_is_the_discounted_sum_of_the_trials_own_reward_from_the_launch(trial_dir: Path) -> None:
    policy, env_kwargs = trial(trial_dir, "LC1")
    env = whole_glide(env_kwargs, "LC1", "calm")
    steps = values_along(policy, env, seed=0)
    assert steps["h_ft"].iloc[0] == pytest.approx(35_500.0)  # level 0: the launch, not a start along the glide
    assert np.allclose(np.diff(steps["t_s"]), 0.2)  # the trial's 5 Hz
    returns, rewards = steps["return"].to_numpy(), steps["reward"].to_numpy()
    assert returns[-1] == rewards[-1]
    assert np.allclose(returns[:-1] - 0.9 * returns[1:], rewards[:-1], rtol=0, atol=1e-9)  # the learner's gamma
    # the trial's glide reward telescopes: the downrange less 5 |cross-range| less Phi of the launch's energy (km)
    start_ft = energy_height_ft(35_500.0, float(np.linalg.norm(env.reset(seed=0)[1]["state"][:3])))  # calm air
    objective_m = steps.attrs["downrange_m"] - 5.0 * abs(steps.attrs["crossrange_m"])
    assert rewards.sum() == pytest.approx(objective_m / 1000.0 - env.reward_fn.potential_ft(start_ft) * FT_TO_M
                                          / 1000.0, rel=1e-9)
    assert reward_scale(policy) != 1.0  # VecNormalize scaled the reward the critic learned
    table = value_bands(steps)
    assert table["steps"].sum() == len(steps)
    assert np.allclose(table["error_mean"], table["value_mean"] - table["return_mean"])


def test_a_folder_that_is_no_glide_trial_is_one_line_and_exit_2(tmp_path: Path, trial_dir: Path, capsys) -> None:
    assert critic_main([str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"critic: error: {tmp_path} is not a glider-benchmark trial folder (no model.zip, result.json)"]
    assert critic_main([str(trial_dir), "--band-ft", "0"]) == 2
    assert "band_ft must be a positive number of feet, got 0.0" in capsys.readouterr().err
    assert critic_main([str(trial_dir), "--seed", "-1"]) == 2
    assert capsys.readouterr().err.strip() == "critic: error: --seed must be a non-negative integer, got -1"


def test_a_trial_whose_critic_values_actions_is_refused_by_name(tmp_path: Path, capsys) -> None:
    (tmp_path / "sac.yml").write_text(ENTRY.replace("n_steps: 32\n  batch_size: 32\n", "learning_starts: 16\n")
                                      .replace("n_timesteps: 64", "n_timesteps: 32"))
    spec = benchmark.BenchmarkTrial("sac", "Glide", 0, steps=32, eval_every=32, curve_episodes=1, eval_episodes=1)
    benchmark.train_trial(spec.__dict__, str(tmp_path / "trial"), str(tmp_path))
    assert critic_main([str(tmp_path / "trial")]) == 2
    assert capsys.readouterr().err.strip() == (f"critic: error: {tmp_path / 'trial'} is a SAC trial, whose critic "
                                               "values actions; this reads the state value of PPO or A2C")
