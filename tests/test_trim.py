"""Glide trim: the flight qualities the paper implies, a tiny residual, and a trim that holds."""

from __future__ import annotations

import math

import pytest

from glider_rl.dynamics.trim import TrimError, trim_glide
from glider_rl.sim import properties as prop


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_trimmed_glide_exists_with_sensible_alpha_and_l_over_d(sim, launch):
    trim = trim_glide(sim, launch)  # the polar's steady glide agrees with it: tests/test_polar.py
    assert trim.residual < 1e-6
    assert 6.0 < trim.l_over_d < 12.0
    # Steady glide: L/D = cot(-gamma) up to the lateral Coriolis term.
    assert trim.l_over_d == pytest.approx(1.0 / math.tan(-math.radians(trim.gamma_deg)), rel=1e-3)
    assert trim.rcf_deg == pytest.approx(trim.lcf_deg)


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_trim_stays_put_for_10_s(sim, launch):
    trim = trim_glide(sim, launch)
    sim.set_fins(trim.rcf_cmd_norm, trim.lcf_cmd_norm)
    for _ in range(100):
        sim.step(12)
        assert math.degrees(sim.get(prop.ALPHA_RAD)) == pytest.approx(trim.alpha_deg, abs=0.25)
        assert abs(sim.get("velocities/q-rad_sec")) < math.radians(0.1)


def test_impossible_glide_raises_with_the_condition(sim):
    with pytest.raises(TrimError, match=r"no steady glide at LC2 \(h 45000 ft, Mach 0.150\)"):
        trim_glide(sim, "LC2", altitude_ft=45_000.0, mach=0.15)
