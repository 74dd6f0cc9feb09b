"""The aircraft and scripts are found from any directory, also from a non-editable install."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

from glider_rl.dynamics.trim import trim_glide
from glider_rl.sim.assets import AircraftNotFoundError, aircraft_xml, jsbsim_root
from glider_rl.sim.simulator import GliderSim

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
                   "glider_rl/jsbsim_root/scripts/vtail_glider_lc2.xml", "glider_rl/configs/ddpg.json",
                   "glider_rl/configs/paper.json"):
        assert member in names
    code = ("import sys, glider_rl; from glider_rl.sim.assets import jsbsim_root; "
            "from glider_rl.dynamics.trim import trim_glide; "
            "from glider_rl.sim.simulator import GliderSim; from glider_rl.cli import jsbsim_main; "
            "from glider_rl.controllers.learned import PolicySource, load; print(jsbsim_root()); "
            "print(trim_glide(GliderSim(), 'LC2').alpha_deg); print(glider_rl.__version__); "
            "print(load(PolicySource('ddpg_lc1'), 0.0).label); "
            "from glider_rl.sim.assets import config_file; print(config_file('ddpg')); "
            "sys.exit(jsbsim_main(['vtail_glider_lc2', '--out', 'script_out']))")
    env = {**os.environ, "PYTHONPATH": str(site)}
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    out = done.stdout.split("\n")
    assert Path(out[0]) == site / "glider_rl" / "jsbsim_root"
    assert float(out[1]) == pytest.approx(trim_glide(GliderSim(), "LC2").alpha_deg, abs=1e-9)  # the same aircraft
    assert out[2] == tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert out[3] == "ddpg"  # the shipped policy, by name, from the wheel
    assert Path(out[4]) == site / "glider_rl" / "configs" / "ddpg.json"  # and the shipped recipe
    script_csv = tmp_path / "script_out" / "vtail_glider_lc2.csv"  # where the user asked, not in site-packages
    assert script_csv.stat().st_size > 100_000 and not list(site.rglob("vtail_glider_lc2.csv"))
