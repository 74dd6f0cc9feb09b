"""Linearisation: A predicts JSBSim's own nonlinear response, and the modes are classified."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from glider_rl.dynamics.linearise import derivatives, linearise, modes
from glider_rl.sim.launch import get_launch
from glider_rl.sim.simulator import launch_ic

CHECKED = [0, 2, 4, 7, 1, 3, 6, 8]  # U, W, theta, Q; V, phi, P, R


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_linear_model_predicts_the_nonlinear_response(sim, launch):
    """Independent check of A: a small perturbation flown in JSBSim against expm(A t) dx0."""
    _, model = linearise(sim, launch)
    dx0 = np.zeros(12)
    dx0[7] = 0.01  # pitch rate, rad/s
    dx0[1] = 2.0  # sideslip velocity, ft/s
    derivatives(sim, launch_ic(get_launch(launch)), model.x0 + dx0, model.u0)
    sim.set_fins(*model.u0)
    nonlinear, linear = [], []
    for frames in (60, 60, 120):  # 0.5 s, 1 s, 2 s
        sim.step(frames)
        nonlinear.append((sim.state() - model.x0)[CHECKED])
    for t in (0.5, 1.0, 2.0):
        linear.append((expm(model.A * t) @ dx0)[CHECKED])
    nonlinear, linear = np.array(nonlinear), np.array(linear)
    peak = np.abs(linear).max(axis=0)
    error = np.abs(nonlinear - linear)
    # Over 2 s the nonlinear terms (beta^2 drag, alpha-dependent tables) stay within 20 % of the peak.
    assert np.all(error < 0.2 * peak + 1e-4), f"worst relative error {np.max(error / (peak + 1e-12)):.3f}"


def test_modal_table_names_the_five_classical_modes(sim):
    _, model = linearise(sim, "LC2")
    table = {m.name: m for m in modes(model)}
    assert set(table) == {"short period", "phugoid", "Dutch roll", "roll", "spiral"}
    assert table["short period"].wn > 5 * table["phugoid"].wn
    assert table["roll"].real < table["spiral"].real
    lon = np.linalg.eigvals(model.sub(("U", "W", "Q", "theta")))
    expected = [complex(m.real, s * m.imag) for m in (table["short period"], table["phugoid"]) for s in (1, -1)]
    np.testing.assert_allclose(np.sort_complex(lon), np.sort_complex(np.array(expected)), rtol=1e-9)
