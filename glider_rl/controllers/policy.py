"""The one interface every controller follows: the LQR, the learned agent, and a user's own."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Policy(Protocol):
    """Maps an env observation to an env action; ``reset()`` starts a new episode.

    ``__call__(obs)`` takes the observation ``GliderEnv`` returns (float32, eq. 2 by
    default) and returns ``[RCF, LCF]`` in [-1, 1]. A policy keeps any state it needs
    (an integrator, a recurrent memory) and clears it in ``reset()``.
    """

    def reset(self) -> None: ...

    def __call__(self, obs: np.ndarray) -> np.ndarray: ...
