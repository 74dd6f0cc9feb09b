"""The ladder of tasks that standard RL climbs: what its rungs share.

A rung is a :class:`~glider_rl.envs.glider_env.GliderEnv` subclass registered with Gymnasium
(``LADDER``), easiest first:

| rung | id | score in [0, 1] |
|------|----|-----------------|
| Stabilise | ``glider_rl/VTailGlider-Stabilise-v0`` | the share of the hold window inside the band |
| Heading | ``glider_rl/VTailGlider-Heading-v0`` | one minus the tracking error against its bound |
| Glide | ``glider_rl/VTailGlider-Glide-v0`` | the range as a share of the range limit, 0 on failure |
| Target | ``glider_rl/VTailGlider-Target-v0`` | (its own table: the miss distance, ``glider_rl.envs.target``) |

Every rung draws its start state at a curriculum level in [0, 1], as fixed-wing-gym's
``set_curriculum_level`` does: 0 is the easiest start (the nominal one), 1 the widest
distribution. The level is a config field, ``reset(options={"level": ...})`` or
``env.set_curriculum_level(level)`` (through a vector env: ``env_method``). The last step of an
episode (terminated or truncated) carries ``info["score"]``, so SB3's ``Monitor(info_keywords=
("score",))`` logs it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

LADDER = {  # the rung's name: its Gymnasium id (registered in glider_rl/__init__.py)
    "Stabilise": "glider_rl/VTailGlider-Stabilise-v0",
    "Heading": "glider_rl/VTailGlider-Heading-v0",
    "Glide": "glider_rl/VTailGlider-Glide-v0",
}


def as_config(value: Any, cls: type) -> Any:
    """A rung's config: ``cls()`` for None, the value if it is one, ``cls(**value)`` for a mapping (rl-zoo3's
    ``env_kwargs`` are YAML); ValueError naming the fields otherwise. Its level is checked."""
    if value is None:
        value = cls()
    elif isinstance(value, Mapping):
        try:
            value = cls(**value)
        except TypeError as error:
            raise ValueError(f"{cls.__name__}: {error}") from None
    elif not isinstance(value, cls):
        raise ValueError(f"expected a {cls.__name__} or a mapping of its fields, got {value!r}")
    check_level(value.level)
    return value


def check_level(level: float) -> float:
    """The curriculum level itself, or ValueError if it is not a number in [0, 1]."""
    if not (isinstance(level, int | float) and 0.0 <= level <= 1.0):
        raise ValueError(f"curriculum level must be a number in [0, 1], got {level!r}")
    return float(level)


def spread(rng: np.random.Generator, level: float, half_width: float) -> float:
    """A draw uniform on ``[-level * half_width, level * half_width]``: a start offset that widens with the level."""
    return float(rng.uniform(-1.0, 1.0)) * level * half_width


class Curriculum:
    """What a rung (a ``GliderEnv`` subclass, listed before it) adds for its curriculum: the level, and the start."""

    _level: float = 1.0

    def set_curriculum_level(self, level: float) -> None:
        """The curriculum level of the episodes from the next reset on."""
        self._level = check_level(level)

    def _begin(self, seed: int | None, options: Mapping[str, Any] | None) -> tuple[dict[str, Any], float]:
        """The reset options without ``level``, and this episode's level (the option, else the env's).

        It seeds ``np_random`` first, so that the start is the seed's first draw and the glide's reset (called
        without the seed) draws after it.
        """
        rest = dict(options or {})
        level = check_level(rest.pop("level", self._level))
        if seed is not None:
            gym.Env.reset(self, seed=seed)
        return rest, level


def closeness(errors: tuple[float, ...], scales: tuple[float, ...]) -> float:
    """``1 / (1 + mean((e / s)^2))``: 1 on the set point, 1/2 with every error at its scale, a slope however far off.

    A Gaussian ``exp(-mean((e / s)^2))`` with the band as its scale was tried first: it is about 1e-8 in an upset
    (a 48 deg roll against a 5 deg band), so a learner from scratch saw no reward until it had recovered. SAC
    trained 20,000 steps on it rolled over and dived on every evaluation episode.
    """
    return 1.0 / (1.0 + sum((e / s) ** 2 for e, s in zip(errors, scales, strict=True)) / len(errors))
