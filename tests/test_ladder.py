"""The ladder's rungs: registered, Gymnasium-checked, and their curriculum level validated."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import glider_rl
from glider_rl.envs.glide import GlideEnv
from glider_rl.envs.heading import HeadingEnv
from glider_rl.envs.ladder import LADDER, check_level, closeness, spread
from glider_rl.envs.stabilise import StabiliseEnv

RUNGS = {"Stabilise": (StabiliseEnv, 19), "Heading": (HeadingEnv, 21), "Glide": (GlideEnv, 19)}


@pytest.mark.parametrize("rung", sorted(RUNGS))
def test_every_rung_is_registered_and_passes_gymnasiums_checker(rung: str) -> None:
    cls, size = RUNGS[rung]
    made = gym.make(LADDER[rung])
    assert isinstance(made.unwrapped, cls)
    assert made.observation_space.shape == (size,)
    check_env(made.unwrapped, skip_render_check=True)


def test_the_ladders_ids_are_the_packages() -> None:
    assert [glider_rl.STABILISE_ENV_ID, glider_rl.HEADING_ENV_ID, glider_rl.GLIDE_ENV_ID] == list(LADDER.values())


@pytest.mark.parametrize("level", [-0.1, 1.5, float("nan"), "1"])
def test_a_curriculum_level_outside_0_1_is_refused_by_name(level) -> None:
    with pytest.raises(ValueError, match=r"curriculum level must be a number in \[0, 1\]"):
        check_level(level)
    env = StabiliseEnv()
    with pytest.raises(ValueError, match="curriculum level"):
        env.reset(seed=0, options={"level": level})
    with pytest.raises(ValueError, match="curriculum level"):
        env.set_curriculum_level(level)


def test_spread_widens_with_the_level_and_closeness_is_one_on_the_set_point() -> None:
    rng = np.random.default_rng(0)
    draws = [spread(rng, 0.5, 10.0) for _ in range(2000)]
    assert max(abs(d) for d in draws) <= 5.0 and max(abs(d) for d in draws) > 4.9
    assert spread(rng, 0.0, 10.0) == 0.0
    assert closeness((0.0, 0.0), (1.0, 2.0)) == 1.0
    assert closeness((1.0, 2.0), (1.0, 2.0)) == pytest.approx(0.5)
    assert closeness((48.0, 0.0), (5.0, 5.0)) > 0.02  # an upset still has a slope to climb


def test_a_vector_env_sets_every_envs_curriculum_level() -> None:
    from stable_baselines3.common.env_util import make_vec_env

    vec = make_vec_env(glider_rl.STABILISE_ENV_ID, n_envs=2, seed=0)
    obs = vec.reset()
    assert np.all(np.abs(obs[:, 3]) > 0.0)  # level 1: upset in roll
    vec.env_method("set_curriculum_level", 0.0)
    obs = vec.reset()
    assert vec.get_attr("_level") == [0.0, 0.0] and np.all(obs[:, 3] == 0.0)
    vec.close()
