"""Policies for the comparison tests, imported as module:attr."""

from __future__ import annotations

import numpy as np


class FullDeflection:
    """Both fins hard over: leaves the envelope within seconds."""

    def reset(self) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.array([1.0, -1.0], dtype=np.float32)


class NotAFinite:
    """Returns NaN: the env refuses it, the comparison records the run as an error."""

    def reset(self) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.array([np.nan, 0.0], dtype=np.float32)


def full_deflection() -> FullDeflection:
    return FullDeflection()


class KillsItsProcess:
    """SIGKILLs the process that flies it: a worker dying mid-glide, every time."""

    def reset(self) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        import os
        import signal

        os.kill(os.getpid(), signal.SIGKILL)
        return np.zeros(2, dtype=np.float32)


class ExitsTheProcess:
    """Calls sys.exit(0) mid-glide: the comparison records an error, it does not end."""

    def reset(self) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        import sys

        sys.exit(0)
