"""The JSBSim aircraft file reports Table 1 back and its FCS mixes and limits the fins."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.sim import properties as prop

TABLE1_J = np.array([[41.0, 0.16, -12.4], [0.16, 690.0, 0.0037], [-12.4, 0.0037, 716.0]])


@pytest.fixture
def launched(sim):
    sim.apply_launch("LC2")
    return sim


def test_metrics_are_table1(launched):
    assert launched.get(prop.WING_AREA_SQFT) == pytest.approx(9.312)
    assert launched.get(prop.WING_SPAN_FT) == pytest.approx(4.101)
    assert launched.get(prop.WING_CHORD_FT) == pytest.approx(0.8783)


def test_mass_and_cg_are_table1(launched):
    assert launched.get(prop.WEIGHT_LBS) == pytest.approx(600.0 / 0.45359237, rel=1e-9)
    assert launched.get(prop.CG_X_IN) == pytest.approx(3.78 * 12)
    assert launched.get(prop.CG_Z_IN) == pytest.approx(2.4 * 12)


def test_inertia_tensor_is_table1_exactly(launched):
    np.testing.assert_allclose(np.asarray(launched.fdm.get_mass_balance().get_J()), TABLE1_J, rtol=0, atol=1e-12)
    assert launched.get(prop.IXX_SLUGS_FT2) == 41.0
    assert launched.get(prop.IYY_SLUGS_FT2) == 690.0
    assert launched.get(prop.IZZ_SLUGS_FT2) == 716.0


def test_it_is_a_glider(launched):
    assert launched.fdm.get_propulsion().get_num_engines() == 0


@pytest.mark.parametrize(
    ("pitch", "yaw", "rcf", "lcf"), [(0.5, 0.0, 0.5, 0.5), (0.2, 0.3, 0.5, -0.1), (0.8, 0.6, 1.0, 0.2)]
)
def test_mixer_rcf_is_pitch_plus_yaw_clipped(sim, pitch, yaw, rcf, lcf):
    sim.initialise({prop.IC_H_SL_FT: 30_000.0, prop.IC_MACH: 0.7})
    sim.set(prop.PITCH_CMD_NORM, pitch)
    sim.set(prop.YAW_CMD_NORM, yaw)
    sim.step(240)  # 2 s: the actuators have settled
    assert sim.get(prop.RCF_POS_RAD) == pytest.approx(rcf * math.radians(20.0), abs=1e-4)
    assert sim.get(prop.LCF_POS_RAD) == pytest.approx(lcf * math.radians(20.0), abs=1e-4)
    sim.set(prop.PITCH_CMD_NORM, 0.0)
    sim.set(prop.YAW_CMD_NORM, 0.0)


def test_actuator_rate_limit_is_200_deg_per_s(sim):
    sim.apply_launch("LC2")
    sim.set_fins(1.0, -1.0)
    sim.step(6)  # 0.05 s
    moved = math.degrees(sim.get(prop.RCF_POS_RAD))
    assert moved == pytest.approx(200 * 0.05, rel=1e-5)  # rate-limited, not lag-limited
    assert math.degrees(sim.get(prop.LCF_POS_RAD)) == pytest.approx(-moved)
