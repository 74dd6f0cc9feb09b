"""Test-only fault-injection points: pause a process at a named point so a test can kill or signal it there.

``GLIDER_RL_PAUSE_AT="<point>:<folder>"`` makes the first process that reaches ``point`` write its
pid to ``<folder>/paused`` and wait (up to ``PAUSE_LIMIT_S``) until ``<folder>/release`` exists. Only
one process pauses (the file is created exclusively); everything else passes straight through.
Unset, a hook costs one environment look-up.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

ENV_VAR = "GLIDER_RL_PAUSE_AT"
PAUSE_LIMIT_S = 60.0


def pause_point(name: str) -> None:
    """Pause here if the test hook names this point (see the module docstring)."""
    spec = os.environ.get(ENV_VAR)
    if not spec:
        return
    point, _, folder = spec.partition(":")
    if point != name:
        return
    base = Path(folder)
    try:
        fd = os.open(base / "paused", os.O_CREAT | os.O_EXCL | os.O_WRONLY)
    except FileExistsError:
        return  # another process took the pause
    os.write(fd, f"{os.getpid()}\n".encode())
    os.close(fd)
    deadline = time.monotonic() + PAUSE_LIMIT_S
    while not (base / "release").exists() and time.monotonic() < deadline:
        time.sleep(0.02)
