"""Flight replay and stock scripts from an installed package: ACMI read back by pyacmi, glider-jsbsim."""

from __future__ import annotations

import math

import pandas as pd
import pytest
from pyacmi import Acmi

from glider_rl.cli import compare_main, jsbsim_main, replay_main
from glider_rl.controllers.lqr import make_lqr
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.evaluation.rollout import fly
from glider_rl.sim import properties as prop
from glider_rl.sim.launch import LaunchCondition
from glider_rl.viz.acmi import to_acmi


def test_acmi_positions_and_attitudes_match_the_sim(tmp_path) -> None:
    """Parsed by pyacmi: the last frame is where JSBSim put the glider (its own latitude and longitude)."""
    launch = LaunchCondition("north", 30_000.0, 0.7, 2.0, heading_deg=30.0, latitude_deg=52.0, longitude_deg=4.5)
    env = GliderEnv(launch=launch, max_flight_time_s=60.0)
    trajectory = fly(env, make_lqr("lqr", launch), seed=0).trajectory
    lat_deg, lon_deg = math.degrees(env.sim.get(prop.LAT_GEOD_RAD)), math.degrees(env.sim.get(prop.LONG_GC_RAD))
    path = tmp_path / "glide.acmi"
    path.write_text(to_acmi(trajectory, launch, "vtail_glider"))
    acmi = Acmi()
    acmi.load_acmi(str(path))
    glider = acmi.objects["1"]
    assert acmi.reference_latitude == pytest.approx(52.0) and len(acmi.timeframes) == len(trajectory)
    end = float(trajectory.t_s.iloc[-1])
    assert glider.latitude(end) == pytest.approx(lat_deg, abs=2e-7)  # 2 cm
    assert glider.longitude(end) == pytest.approx(lon_deg, abs=3e-7)
    assert glider.altitude(end) == pytest.approx(trajectory.h_ft.iloc[-1] * 0.3048, abs=0.01)
    for t in (0.0, 30.0, end):
        row = trajectory[trajectory.t_s.round(3) == round(t, 3)].iloc[0]
        assert (glider.roll(t), glider.pitch(t), glider.yaw(t)) == pytest.approx(
            (row.phi_deg, row.theta_deg, row.psi_deg), abs=1e-3)
    assert glider.get_value("AOA", end) == pytest.approx(trajectory.alpha_deg.iloc[-1], abs=1e-4)


def test_compare_acmi_and_glider_replay_agree(tmp_path, capsys) -> None:
    out = tmp_path / "cmp"
    assert compare_main(["--controllers", "lqr", "lqr-decoupled", "--launch", "LC2", "--runs", "1",
                         "--max-flight-time-s", "5", "--limit", "none", "--figures", "none", "--quiet", "--acmi",
                         "--out", str(out)]) == 0
    written = out / "trajectories" / "lqr_LC2_calm_0.acmi"
    assert replay_main([str(out / "trajectories" / "lqr_LC2_calm_0.csv"), "--acmi", "--out", str(tmp_path)]) == 0
    renamed = written.read_text().replace("Pilot=lqr,", "Pilot=lqr_LC2_calm_0,")  # flown by the file, not the run
    assert (tmp_path / "lqr_LC2_calm_0.acmi").read_text() == renamed
    first = {line.split(",")[0]: line for line in written.read_text().splitlines() if "Name=" in line}
    other = (out / "trajectories" / "lqr-decoupled_LC2_calm_0.acmi").read_text()
    second = {line.split(",")[0]: line for line in other.splitlines() if "Name=" in line}
    assert list(first) == ["1"] and list(second) == ["2"]  # one object per controller, as the spec's ids are
    assert "Name=vtail_glider,Type=Air+FixedWing,Pilot=lqr,Color=Blue" in first["1"]
    assert "Pilot=lqr-decoupled,Color=Orange" in second["2"]  # the figures' second colour
    cell = Acmi()  # the cell's file: both controllers, side by side, each where its own file has it
    cell.load_acmi(str(out / "trajectories" / "cell_LC2_calm_0.acmi"))
    assert sorted(cell.objects) == ["1", "2"]
    single = Acmi()
    single.load_acmi(str(out / "trajectories" / "lqr-decoupled_LC2_calm_0.acmi"))
    assert cell.objects["2"].latitude(5.0) == pytest.approx(single.objects["2"].latitude(5.0), abs=1e-9)
    assert cell.objects["1"].latitude(5.0) != pytest.approx(cell.objects["2"].latitude(5.0), abs=1e-9)
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n")
    capsys.readouterr()
    assert replay_main([str(tmp_path / "bad.csv"), "--acmi"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "columns t_s, north_ft" in err[0]


def test_glider_jsbsim_runs_a_stock_script_into_a_relative_folder(tmp_path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert jsbsim_main(["vtail_glider_lc2", "--out", "out"]) == 0
    csv = pd.read_csv(tmp_path / "out" / "vtail_glider_lc2.csv")
    assert csv.h_ft.iloc[-1] < 10.0 and csv.north_m.iloc[-1] > 50_000.0  # flew to the ground, far north
    assert jsbsim_main(["no_such_script", "--out", "out"]) == 2


def test_glider_jsbsim_streams_to_flightgear(tmp_path) -> None:
    """data_output/flightgear.xml: the stock script's FlightGear packets (FGNetFDM v24) reach UDP 5550."""
    import socket
    import struct
    import subprocess
    import sys

    receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        receiver.bind(("127.0.0.1", 5550))
    except OSError:
        pytest.skip("UDP port 5550 is taken on this machine")
    receiver.settimeout(60.0)
    code = "import sys; from glider_rl.cli import jsbsim_main; sys.exit(jsbsim_main(sys.argv[1:]))"
    proc = subprocess.Popen([sys.executable, "-c", code, "vtail_glider_lc2", "--flightgear", "--out", str(tmp_path)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        version, _, _, _, altitude_m = struct.unpack(">II3d", receiver.recv(4096)[:32])
    finally:
        receiver.close()
        proc.communicate(timeout=120)
    assert proc.returncode == 0 and version == 24
    assert 0.0 < altitude_m <= 35_000.0 * 0.3048 + 1.0


def test_replay_errors_are_one_line(tmp_path, capsys) -> None:
    csv = tmp_path / "lqr_LC1_calm_0.csv"
    csv.write_text("t_s,north_ft,east_ft,h_ft,phi_deg,theta_deg,psi_deg\n0,0,0,1000,0,0,0\n0.1,10,0,999,0,zero,0\n")
    assert replay_main([str(csv), "--acmi"]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [
        "glider-replay: error: not a glider-rl trajectory: column theta_deg holds 'zero' (row 2), not a number"]
    csv.write_text("t_s,north_ft,east_ft,h_ft,phi_deg,theta_deg,psi_deg\n0,0,0,1000,0,0,0\n")
    taken = tmp_path / "taken"
    taken.write_text("a file")
    assert replay_main([str(csv), "--acmi", "--out", str(taken)]) == 2
    assert capsys.readouterr().err.strip().splitlines() == [f"glider-replay: error: --out {taken} is a file, not a "
                                                            "folder"]
