"""The LQG: the LQR behind a Kalman filter on the sensor model, flown in JSBSim through noisy sensors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from glider_rl.controllers.lqg import LQGController, make_controller
from glider_rl.envs.glider_env import Dispersion, GliderEnv
from glider_rl.evaluation.rollout import fly
from glider_rl.sim.uncertainty import LEVELS

SENSORS_ONLY = replace(LEVELS["none"], name="sensors", sensor_scale=1.0)  # moderate's sensors, the nominal aircraft


@pytest.fixture(scope="module")
def lqg() -> LQGController:
    return make_controller("lqg-glide", "LC1")


def test_the_filter_blends_model_and_measurement(lqg):
    for gain in lqg._tables[2]:  # the current-estimate gains M = P (P + Rn)^-1, per design point
        eigenvalues = np.linalg.eigvals(gain).real
        assert (eigenvalues > 0.0).all() and (eigenvalues < 1.0).all()


def test_with_perfect_sensors_it_flies_as_its_lqr(lqg):
    env = GliderEnv(launch="LC1", dispersion=Dispersion())
    filtered, plain = fly(env, lqg, seed=0).summary, fly(env, lqg.lqr, seed=0).summary
    assert filtered.termination == plain.termination == "ground"
    assert filtered.range_km == pytest.approx(plain.range_km, abs=0.3)


def test_through_noisy_sensors_the_filter_keeps_the_glide_the_lqr_loses(lqg):
    env = GliderEnv(launch="LC1", dispersion=Dispersion(), uncertainty=SENSORS_ONLY)
    plain, filtered = fly(env, lqg.lqr, seed=1).summary, fly(env, lqg, seed=1).summary
    assert plain.termination == "alpha" and plain.range_km < 100.0  # the LQR's alpha follows the noise out
    assert filtered.termination == "ground" and filtered.range_km > 140.0
