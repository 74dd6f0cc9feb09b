"""The generated aero model: the committed XML is the generator's, and the airframe is stable."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from glider_rl.sim import properties as prop
from glider_rl.sim.assets import aircraft_xml

pytest.importorskip("aerosandbox", reason="the aero extra is part of the dev install")
from glider_rl.cli import aero_main
from glider_rl.dynamics import aero


def _numbers(text: str) -> np.ndarray:
    return np.array([float(v) for v in re.findall(r"-?\d+\.\d+", text)])


def _aero_section(text: str) -> tuple[str, str, str]:
    start, end = text.index(aero.BEGIN_MARKER), text.index(aero.END_MARKER)
    return text[:start], text[start:end], text[end:]


def test_glider_aero_regenerates_the_committed_xml(tmp_path, capsys):
    """A copy whose aero tables were edited is written back by ``glider-aero --xml`` to the committed numbers
    (to the rounding of the printed digits), and nothing outside the markers changes."""
    committed = aircraft_xml().read_text()
    before, section, after = _aero_section(committed)
    edited = tmp_path / "vtail_glider.xml"
    edited.write_text(before + section.replace("0.", "9.", 40) + after)
    assert aero_main(["--xml", str(edited)]) == 0
    assert capsys.readouterr().out.strip() == f"wrote the aerodynamics of {edited}"
    written = _aero_section(edited.read_text())
    assert (written[0], written[2]) == (before, after)
    np.testing.assert_allclose(_numbers(written[1]), _numbers(section), atol=2e-5)


def _coefficients(sim, alpha_deg: float, beta_deg: float) -> dict[str, float]:
    sim.initialise({prop.IC_H_SL_FT: 20_000.0, prop.IC_MACH: 0.6, prop.IC_BETA_RAD: math.radians(beta_deg),
                    prop.IC_ALPHA_RAD: math.radians(alpha_deg)})
    qs = sim.get(prop.QBAR_PSF) * sim.get(prop.WING_AREA_SQFT)
    b, c = sim.get(prop.WING_SPAN_FT), sim.get(prop.WING_CHORD_FT)
    return {
        "CL": sim.get(prop.LIFT_LBS) / qs,
        "Cm": sim.get(prop.PITCH_MOMENT_LBSFT) / (qs * c),
        "Cl": sim.get(prop.ROLL_MOMENT_LBSFT) / (qs * b),
        "Cn": sim.get(prop.YAW_MOMENT_LBSFT) / (qs * b),
    }


def test_static_stability_on_all_axes(sim):
    """Cm_alpha < 0 with the neutral point 5-30 % of S/b aft of the cg; Cn_beta > 0; Cl_beta < 0."""
    lo, hi = _coefficients(sim, 2.0, 0.0), _coefficients(sim, 6.0, 0.0)
    d_alpha = math.radians(4.0)
    cm_alpha = (hi["Cm"] - lo["Cm"]) / d_alpha
    cl_alpha = (hi["CL"] - lo["CL"]) / d_alpha
    assert cm_alpha < 0
    geometric_mean_chord = 9.312 / 4.101
    margin = -cm_alpha / cl_alpha * 0.8783 / geometric_mean_chord
    assert 0.05 < margin < 0.30
    left, right = _coefficients(sim, 4.0, -2.0), _coefficients(sim, 4.0, 2.0)
    d_beta = math.radians(4.0)
    assert (right["Cn"] - left["Cn"]) / d_beta > 0
    assert (right["Cl"] - left["Cl"]) / d_beta < 0


def test_symmetric_fin_pitches_and_differential_fin_rolls_and_yaws(sim):
    base = _coefficients(sim, 4.0, 0.0)
    sim.set(prop.PITCH_CMD_NORM, 0.1)
    pitched = _coefficients(sim, 4.0, 0.0)
    sim.set(prop.PITCH_CMD_NORM, 0.0)
    sim.set(prop.YAW_CMD_NORM, 0.1)
    yawed = _coefficients(sim, 4.0, 0.0)
    sim.set(prop.YAW_CMD_NORM, 0.0)
    assert pitched["Cm"] < base["Cm"]  # trailing edge down: nose down
    assert abs(pitched["Cl"] - base["Cl"]) < 1e-9 and abs(pitched["Cn"] - base["Cn"]) < 1e-9
    assert yawed["Cl"] < base["Cl"] and yawed["Cn"] < base["Cn"]  # proverse: left roll, left yaw
    assert yawed["Cm"] == pytest.approx(base["Cm"], abs=1e-9)


def test_drag_rises_past_the_critical_mach():
    lo = aero.korn_wave_drag(np.array([0.5]), np.array([0.6]), aero.Geometry())
    hi = aero.korn_wave_drag(np.array([0.5]), np.array([0.9]), aero.Geometry())
    assert lo[0] == 0.0 and hi[0] > 0.005


def test_splice_without_markers_is_a_clear_error():
    with pytest.raises(ValueError, match="lacks the markers"):
        aero.splice("<fdm_config/>", "x")
