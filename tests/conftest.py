"""Shared fixtures: one real JSBSim glider per test module, and a cache of polars and optima per session."""

from __future__ import annotations

import os

import pytest

from glider_rl.sim.simulator import GliderSim


@pytest.fixture(scope="session", autouse=True)
def _session_cache(tmp_path_factory: pytest.TempPathFactory):
    """Polars and optimal glides are computed afresh in every test session, not read from ~/.cache.

    The session's xdist workers share one folder (their base temp's parent), so a polar or limit one
    worker solved is not solved again by the other; entries are keyed by content and written atomically.
    """
    previous = os.environ.get("GLIDER_RL_CACHE")
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    folder = shared / "glider-rl-cache"
    folder.mkdir(exist_ok=True)
    os.environ["GLIDER_RL_CACHE"] = str(folder)
    yield
    if previous is None:
        os.environ.pop("GLIDER_RL_CACHE", None)
    else:
        os.environ["GLIDER_RL_CACHE"] = previous


@pytest.fixture(scope="module")
def sim() -> GliderSim:
    return GliderSim()
