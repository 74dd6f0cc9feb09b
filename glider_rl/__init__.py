"""glider-rl: a JSBSim testbed for learned and classical control of an inverted-V-tail glide UAV.

The public surface, each imported on first use so that ``import glider_rl`` (which registers
``glider_rl/VTailGlider-v0``, the target task and the ladder's rungs with Gymnasium) stays fast:

- ``glider_rl.GliderEnv``: the Gymnasium environment (``glider_rl.envs.glider_env``);
- ``glider_rl.make_lqr``: a named LQR baseline for a launch (``glider_rl.controllers.lqr``);
- ``glider_rl.fly``: one episode of a policy, its trajectory and summary (``glider_rl.evaluation.rollout``).

The subpackages are the layers, each importing only from those before it: ``common``,
``parallel``, ``sim``, ``dynamics``, ``envs``, ``rl``, ``controllers``, ``evaluation``, ``viz``,
``training``, ``cli`` (README, "The package"; ``make lint`` checks the order).
"""

from __future__ import annotations

import importlib
from importlib.metadata import PackageNotFoundError, version
from typing import Any

from gymnasium.envs.registration import register

try:
    __version__ = version("glider-rl")
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

ENV_ID = "glider_rl/VTailGlider-v0"
register(id=ENV_ID, entry_point="glider_rl.envs.glider_env:GliderEnv")
TARGET_ENV_ID = "glider_rl/VTailGlider-Target-v0"
register(id=TARGET_ENV_ID, entry_point="glider_rl.envs.target:TargetEnv")
# The ladder of tasks for standard RL, easiest first (glider_rl.envs.ladder)
STABILISE_ENV_ID = "glider_rl/VTailGlider-Stabilise-v0"
register(id=STABILISE_ENV_ID, entry_point="glider_rl.envs.stabilise:StabiliseEnv")
HEADING_ENV_ID = "glider_rl/VTailGlider-Heading-v0"
register(id=HEADING_ENV_ID, entry_point="glider_rl.envs.heading:HeadingEnv")
GLIDE_ENV_ID = "glider_rl/VTailGlider-Glide-v0"
register(id=GLIDE_ENV_ID, entry_point="glider_rl.envs.glide:GlideEnv")

_PUBLIC = {"GliderEnv": "glider_rl.envs.glider_env", "make_lqr": "glider_rl.controllers.lqr",
           "fly": "glider_rl.evaluation.rollout"}
__all__ = ["ENV_ID", "GLIDE_ENV_ID", "HEADING_ENV_ID", "STABILISE_ENV_ID", "TARGET_ENV_ID", "__version__", *_PUBLIC]


def __getattr__(name: str) -> Any:
    if name in _PUBLIC:
        return getattr(importlib.import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module 'glider_rl' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_PUBLIC})
