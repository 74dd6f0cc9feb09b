"""The console commands, one module each: glider-trim, -train, -compare, -optimal, -sweep, -replay, -jsbsim, -aero,
-benchmark.

Each module's ``main(argv)`` is its entry point (``pyproject.toml``) and returns the exit
status; ``runner`` holds what they share. ``glider_rl.cli.compare_main`` and the other
``*_main`` names are those functions, imported on first use so that one command's
``--help`` does not import every other command's dependencies.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable

COMMANDS = ("trim", "train", "compare", "optimal", "sweep", "replay", "jsbsim", "aero", "benchmark")
__all__ = [f"{name}_main" for name in COMMANDS]


def __getattr__(name: str) -> Callable[[list[str] | None], int]:
    command = name.removesuffix("_main")
    if name.endswith("_main") and command in COMMANDS:
        return importlib.import_module(f"glider_rl.cli.{command}").main
    raise AttributeError(f"module 'glider_rl.cli' has no attribute {name!r}")
