"""The ladder's reference pilots: the classical controller each rung's score is read against.

| rung | reference | what it flies |
|------|-----------|---------------|
| Stabilise | ``lqr`` | the launch's course-hold LQR, from the upset back to its trim |
| Heading | ``lqr``, steered (:class:`HeadingHold`) | the same LQR steered to the course command (not the Mach) |
| Glide | ``lqr-glide`` | the LQR at the speed for best glide |
"""

from __future__ import annotations

import numpy as np

from glider_rl.controllers.guidance import steer_heading
from glider_rl.controllers.lqr import LQRController, make_lqr
from glider_rl.controllers.policy import Policy

REFERENCES = {"Stabilise": "lqr", "Heading": "lqr", "Glide": "lqr-glide"}
_PSI = 5  # eq. (2)'s heading in the observation
_COURSE_COMMAND_ERROR = -2  # the Heading rung's channel: the course command minus the ground track
_HEADING_LIMIT_DEG = 15.0  # the heading error the LQR is handed, inside what it was designed for (guidance's)


class HeadingHold:
    """An LQR steered every step to the Heading rung's course command (the heading plus the observed course error)."""

    def __init__(self, inner: LQRController) -> None:
        self._inner = inner

    def reset(self) -> None:
        self._inner.reset()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = obs.tolist()
        steer_heading(self._inner, x, x[_PSI] + x[_COURSE_COMMAND_ERROR], _HEADING_LIMIT_DEG)
        return self._inner(obs)


def reference_policy(rung: str, launch: str = "LC2") -> Policy:
    """The rung's reference controller (``REFERENCES``), designed for ``launch``."""
    if rung not in REFERENCES:
        raise ValueError(f"unknown rung {rung!r}; valid: {', '.join(REFERENCES)}")
    inner = make_lqr(REFERENCES[rung], launch)
    return HeadingHold(inner) if rung == "Heading" else inner


class RandomPolicy:
    """Uniform fin commands in [-1, 1], from its own seeded stream: the floor of every score."""

    def __init__(self, seed: int = 0) -> None:
        self._seed = seed
        self.reset()

    def reset(self) -> None:
        self._rng = np.random.default_rng(self._seed)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self._rng.uniform(-1.0, 1.0, 2).astype(np.float32)

