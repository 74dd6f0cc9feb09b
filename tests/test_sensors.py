"""The sensor model: perfect at scale 0, its noise, bias and lag as specified, angles wrapped, seeded."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.sensors import CHANNELS, SENSOR_CLASS, Sensors

TRUTH = np.array([800.0, 5.0, 30.0, 0.1, 0.05, 1.0, 0.01, 0.02, -0.01, 30000.0, 1.0e5, 200.0,
                  0.04, 0.01, 0.8, 790.0, 120.0])


def test_noise_mean_and_sd_match_the_spec():
    sensors = Sensors(0.1)
    sensors.start(1.0, seed=4)
    readings = np.array([sensors.read(TRUTH) for _ in range(20_000)])
    bias = sensors._bias
    for i, name in enumerate(CHANNELS):
        spec = SENSOR_CLASS[name]
        sd = readings[:, i].std()
        assert sd == pytest.approx(math.hypot(spec.noise_sd, spec.quantum / math.sqrt(12.0)), rel=0.04), name
        assert readings[:, i].mean() == pytest.approx(TRUTH[i] + bias[i], abs=5.0 * spec.noise_sd / math.sqrt(2e4)
                                                      + spec.quantum), name


def test_biases_over_episodes_match_the_spec_and_scale_with_the_level():
    biases = {scale: [] for scale in (1.0, 2.0)}
    for scale in biases:
        for seed in range(3000):
            sensors = Sensors(0.1)
            sensors.start(scale, seed)
            biases[scale].append(sensors._bias)
    spread = {scale: np.std(np.array(b), axis=0) for scale, b in biases.items()}
    spec = np.array([SENSOR_CLASS[c].bias_sd for c in CHANNELS])
    assert spread[1.0] == pytest.approx(spec, rel=0.06)
    assert spread[2.0] == pytest.approx(2.0 * spread[1.0], rel=1e-12)  # the same numbers, twice the figure


def test_the_lag_follows_a_step_as_a_first_order_filter():
    sensors = Sensors(0.1, {c: SENSOR_CLASS[c].__class__(0.0, 0.0, 0.5 if c == "h" else 0.0, 0.0) for c in CHANNELS})
    sensors.start(1.0, seed=0)
    sensors.read(TRUTH)
    stepped = TRUTH.copy()
    stepped[CHANNELS.index("h")] += 100.0
    first = sensors.read(stepped)[CHANNELS.index("h")] - TRUTH[CHANNELS.index("h")]
    assert first == pytest.approx(100.0 * (1.0 - math.exp(-0.1 / 0.5)), rel=1e-12)


def test_angles_stay_wrapped():
    sensors = Sensors(0.1)
    sensors.start(2.0, seed=1)
    near = TRUTH.copy()
    near[CHANNELS.index("psi")] = 2.0 * math.pi - 1e-4
    near[CHANNELS.index("phi")] = math.pi - 1e-4
    readings = np.array([sensors.read(near) for _ in range(500)])
    psi, phi = readings[:, CHANNELS.index("psi")], readings[:, CHANNELS.index("phi")]
    assert psi.min() >= 0.0 and psi.max() < 2.0 * math.pi
    assert phi.min() >= -math.pi and phi.max() <= math.pi
    assert (psi < 0.1).any() and (psi > 6.0).any()  # it reads both sides of north


def test_the_env_observes_the_truth_at_none_and_through_the_sensors_otherwise():
    calm = GliderEnv(launch="LC2")
    obs, info = calm.reset(seed=2)
    assert obs.tolist() == np.array(info["state"], dtype=np.float32).tolist()
    noisy = GliderEnv(launch="LC2", uncertainty="moderate")
    first, info = noisy.reset(seed=2)
    error = first.astype(float) - np.array(info["state"])
    assert 0.0 < abs(error[9]) < 6.0 * 32.0  # the baro altitude: bias 30 ft, noise 10 ft
    assert info["sensed_launch"]["altitude_ft"] - noisy.active_launch.altitude_ft == pytest.approx(error[9], abs=0.01)
    again, _ = noisy.reset(seed=2)
    assert again.tolist() == first.tolist()  # seeded: every controller of a run reads the same sensors
