"""The trimmed polar read from JSBSim: it reproduces glide-trim, and its cache follows the aircraft file."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from glider_rl.dynamics.polar import PolarConfig, PolarError, load_polar
from glider_rl.dynamics.trim import trim_glide
from glider_rl.sim import properties as prop
from glider_rl.sim.assets import aircraft_digest, jsbsim_root
from glider_rl.sim.simulator import GliderSim


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_steady_glide_from_the_polar_reproduces_glide_trim(sim: GliderSim, launch: str) -> None:
    polar = load_polar(sim)
    trim = trim_glide(sim, launch)
    glide = polar.steady_glide(trim.altitude_ft, trim.mach)
    assert glide.alpha_deg == pytest.approx(trim.alpha_deg, abs=0.01)
    assert glide.l_over_d == pytest.approx(trim.l_over_d, rel=1e-3)
    assert glide.fin_norm == pytest.approx(trim.pitch_cmd_norm, abs=1e-3)
    assert glide.gamma_deg == pytest.approx(trim.gamma_deg, abs=0.01)


def test_grid_points_are_trimmed_and_coefficients_are_jsbsims(sim: GliderSim) -> None:
    polar = load_polar(sim)
    i, j = int(np.flatnonzero(polar.alpha_deg == 4.0)[0]), int(np.flatnonzero(np.isclose(polar.mach, 0.7))[0])
    fin = polar.fin_norm[i, j]
    sim.apply_launch("LC2", (fin, fin), alpha_deg=4.0, mach=0.7, altitude_ft=20_000.0)
    assert abs(sim.get(prop.QDOT_RAD_SEC2)) < 1e-7  # the stored fin trims the pitching moment
    qbar_s = sim.get(prop.QBAR_PSF) * sim.get(prop.WING_AREA_SQFT)
    assert polar.cl[i, j] == pytest.approx(sim.get(prop.LIFT_LBS) / qbar_s, rel=1e-9)
    assert polar.cd[i, j] == pytest.approx(sim.get(prop.DRAG_LBS) / qbar_s, rel=1e-9)


def test_best_glide_beats_its_neighbours(sim: GliderSim) -> None:
    polar = load_polar(sim)
    best = polar.best_glide(20_000.0)
    for mach in (best.mach - 0.03, best.mach + 0.03):
        assert polar.steady_glide(20_000.0, mach).l_over_d < best.l_over_d
    with pytest.raises(PolarError, match=r"no steady glide in the polar at 20000 ft, Mach 0\.200"):
        polar.steady_glide(20_000.0, 0.2)


def test_cache_is_reused_and_an_edited_aircraft_gets_its_own_polar(tmp_path: Path, sim: GliderSim) -> None:
    config = PolarConfig(alpha_step_deg=1.0, mach_step=0.05)
    first = load_polar(sim, config, cache=tmp_path / "cache")
    files = list((tmp_path / "cache").iterdir())
    assert len(files) == 1
    stamp = files[0].stat().st_mtime_ns
    again = load_polar(sim, config, cache=tmp_path / "cache")
    assert files[0].stat().st_mtime_ns == stamp and again.key == first.key
    np.testing.assert_array_equal(again.cl, first.cl)

    root = tmp_path / "root"
    shutil.copytree(jsbsim_root() / "aircraft", root / "aircraft")
    xml = root / "aircraft" / "vtail_glider" / "vtail_glider.xml"
    xml.write_text(xml.read_text().replace("<emptywt unit=\"KG\"> 600.0 </emptywt>",
                                           "<emptywt unit=\"KG\"> 700.0 </emptywt>"))
    heavier = GliderSim(root=root)
    assert aircraft_digest(heavier.root) != aircraft_digest(sim.root)
    edited = load_polar(heavier, config, cache=tmp_path / "cache")
    assert edited.key != first.key and len(list((tmp_path / "cache").iterdir())) == 2
    assert edited.mass_slugs == pytest.approx(first.mass_slugs * 7.0 / 6.0, rel=1e-6)
    # the heavier glider needs more speed for the same alpha: at one Mach it flies a higher alpha
    assert edited.steady_glide(20_000.0, 0.7).alpha_deg > first.steady_glide(20_000.0, 0.7).alpha_deg + 0.5


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_effective_gravity_is_what_a_jsbsim_trim_balances(sim: GliderSim, launch: str) -> None:
    """In JSBSim's steady glide the air force carries m (g - Omega^2 r), not m g: 0.35 % less at the equator."""
    polar = load_polar(sim)
    trim = trim_glide(sim, launch)
    air_force = math.hypot(sim.get(prop.LIFT_LBS), sim.get(prop.DRAG_LBS))
    _, _, g_eff = polar.atmosphere(trim.altitude_ft)
    assert air_force == pytest.approx(polar.mass_slugs * g_eff, rel=1e-5)
    assert 1.0 - g_eff / sim.get(prop.GRAVITY_FT_SEC2) == pytest.approx(0.00347, abs=5e-5)


def test_a_polar_that_cannot_be_trusted_is_an_error_naming_the_grid_point(sim: GliderSim) -> None:
    from dataclasses import replace

    from glider_rl.dynamics.polar import check_polar

    polar = load_polar(sim)
    assert check_polar(polar, GliderSim()) is polar
    i, j = int(np.flatnonzero(polar.alpha_deg == -1.75)[0]), int(np.flatnonzero(np.isclose(polar.mach, 0.79))[0])
    holed = polar.fin_norm.copy()
    holed[i, j] = np.nan  # a failed trim on the best-glide path, as a turbulent sim left one
    with pytest.raises(PolarError, match=r"no trim fin at alpha -1\.75 deg, Mach 0\.79, between trimmed alphas"):
        check_polar(replace(polar, fin_norm=holed), GliderSim())
    cd = polar.cd.copy()
    cd[3, 4] = np.inf
    with pytest.raises(PolarError, match=rf"CD is not finite at alpha {polar.alpha_deg[3]:g} deg, Mach "
                                         rf"{polar.mach[4]:g}"):
        check_polar(replace(polar, cd=cd), GliderSim())
    with pytest.raises(PolarError, match=r"steady glide at LC1 .* has alpha .* deg, glider-trim .* deg"):
        check_polar(replace(polar, cd=polar.cd * 1.2), GliderSim())
