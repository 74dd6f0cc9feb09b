"""The aircraft and scripts are found from any directory, also from a non-editable install."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from glider_rl.assets import AircraftNotFoundError, aircraft_xml, jsbsim_root

ROOT = Path(__file__).resolve().parents[1]


def test_checkout_root_is_the_repository(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    assert jsbsim_root() == ROOT
    assert aircraft_xml().is_file()


def test_unknown_aircraft_names_the_missing_file():
    with pytest.raises(AircraftNotFoundError, match=r"aircraft/nosuch/nosuch\.xml"):
        aircraft_xml(aircraft="nosuch")


def test_wheel_carries_the_jsbsim_root_and_flies_from_it(tmp_path):
    """Build the wheel, unpack it away from the checkout, and load the glider from it."""
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                    "-w", str(tmp_path), str(ROOT)], check=True, capture_output=True, timeout=300)
    wheel = next(tmp_path.glob("glider_rl-*.whl"))
    site = tmp_path / "site"
    with zipfile.ZipFile(wheel) as zf:
        names = zf.namelist()
        zf.extractall(site)
    for member in ("glider_rl/jsbsim_root/aircraft/vtail_glider/vtail_glider.xml",
                   "glider_rl/jsbsim_root/aircraft/vtail_glider/Systems/vtail_glider_sas.xml",
                   "glider_rl/jsbsim_root/aircraft/vtail_glider/lc2.xml",
                   "glider_rl/jsbsim_root/scripts/vtail_glider_lc2.xml"):
        assert member in names
    code = ("from glider_rl.assets import jsbsim_root; from glider_rl.trim import trim_glide; "
            "from glider_rl.sim import GliderSim; print(jsbsim_root()); "
            "print(trim_glide(GliderSim(), 'LC2').alpha_deg)")
    env = {**os.environ, "PYTHONPATH": str(site)}
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, check=True,
                         capture_output=True, text=True, timeout=120).stdout.split()
    assert Path(out[0]) == site / "glider_rl" / "jsbsim_root"
    assert 2.0 < float(out[1]) < 9.0
