"""Shared fixtures: one real JSBSim glider per test module, and a cache of polars and optima per session."""

from __future__ import annotations

import os

import pytest

from glider_rl.sim.simulator import GliderSim


@pytest.fixture(scope="session", autouse=True)
def _session_cache(tmp_path_factory: pytest.TempPathFactory):
    """Polars and optimal glides are computed afresh in every test session, not read from ~/.cache."""
    previous = os.environ.get("GLIDER_RL_CACHE")
    os.environ["GLIDER_RL_CACHE"] = str(tmp_path_factory.mktemp("glider-rl-cache"))
    yield
    if previous is None:
        os.environ.pop("GLIDER_RL_CACHE", None)
    else:
        os.environ["GLIDER_RL_CACHE"] = previous


@pytest.fixture(scope="module")
def sim() -> GliderSim:
    return GliderSim()
