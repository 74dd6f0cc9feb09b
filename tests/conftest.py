"""Shared fixtures: one real JSBSim glider per test module."""

from __future__ import annotations

import pytest

from glider_rl.sim import GliderSim


@pytest.fixture(scope="module")
def sim() -> GliderSim:
    return GliderSim()
