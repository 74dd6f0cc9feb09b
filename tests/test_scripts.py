"""The drop-in scripts glide to touchdown under the stock `jsbsim` command, no project code."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from glide_energy import energy_range_km

from glider_rl.dynamics.polar import load_polar

ROOT = Path(__file__).resolve().parents[1]
JSBSIM = shutil.which("jsbsim", path=str(Path(sys.executable).parent))


@pytest.mark.parametrize("launch", ["lc1", "lc2"])
def test_stock_jsbsim_glides_to_the_ground(tmp_path, launch):
    assert JSBSIM, "the jsbsim console script is installed with the jsbsim wheel"
    script = f"scripts/vtail_glider_{launch}.xml"
    done = subprocess.run([JSBSIM, "--root", ".", script, "--outputpath", str(tmp_path)],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout[-2000:]
    assert "Touchdown" in done.stdout
    df = pd.read_csv(tmp_path / f"vtail_glider_{launch}.csv")
    assert df["h_ft"].iloc[-1] < 50.0  # stopped at touchdown, not at the end time
    # the range the polar predicts for the altitudes and Mach numbers flown (energy method): within 1 %
    assert df["north_m"].iloc[-1] / 1000.0 == pytest.approx(energy_range_km(load_polar(), df.h_ft, df.mach), rel=0.01)
    steady = df[df["Time"] > 60.0]
    assert steady["alpha_deg"].median() == pytest.approx(4.0, abs=0.2)  # the SAS alpha hold
    assert steady["phi_deg"].abs().max() < 2.0  # wings held level
