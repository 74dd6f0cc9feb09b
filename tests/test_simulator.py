"""GliderSim: the eq. (2) state, stepping to the ground, determinism and clear errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.sim import properties as prop
from glider_rl.sim.assets import AircraftNotFoundError
from glider_rl.sim.conditions import Conditions, Turbulence
from glider_rl.sim.launch import LaunchCondition, UnknownLaunchConditionError
from glider_rl.sim.simulator import TURBULENCE_FLOOR_FT, GliderSim


def test_launch_state_matches_the_launch_condition(sim):
    x = sim.apply_launch("LC1")
    speed = math.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2)
    assert speed == pytest.approx(0.85 * sim.get("atmosphere/a-fps"), rel=1e-9)
    assert x[9] == pytest.approx(35_500.0)
    assert math.atan2(x[2], x[0]) == pytest.approx(0.0, abs=1e-12)  # LC1 alpha 0
    assert x[10] == 0.0 and x[11] == 0.0
    assert prop.STATE_NAMES[9] == "h" and len(x) == 12


def test_north_position_integrates_the_ground_speed(sim):
    sim.apply_launch("LC2")
    v_north = sim.get(prop.V_NORTH_FPS)
    sim.step(120)
    assert sim.state()[10] == pytest.approx(v_north, rel=0.01)  # 1 s of flight


def test_same_inputs_give_identical_trajectories():
    def fly() -> np.ndarray:
        s = GliderSim()
        s.apply_launch("LC2", fins=(-0.2, -0.25))
        for _ in range(50):
            s.step(12)
        return s.state()

    np.testing.assert_array_equal(fly(), fly())


def test_step_returns_false_at_touchdown(sim):
    sim.apply_launch(LaunchCondition("low", altitude_ft=60.0, mach=0.3, alpha_deg=0.0, gamma_deg=-20.0))
    steps = 0
    while sim.step(12):
        steps += 1
        assert steps < 200
    assert sim.on_ground()
    assert sim.h_agl_ft < 2.0  # the nose contact, 3.8 ft ahead of the cg, touches first nose-down
    assert abs(sim.get("velocities/p-rad_sec")) < 0.1  # stopped at first contact, not spun up by it


def turbulent_sim(seed: int) -> GliderSim:
    sim = GliderSim()
    sim.reset_models(seed)
    Conditions("turbulence", turbulence=Turbulence()).set_turbulence(sim)
    return sim


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_turbulence_is_held_off_in_the_last_feet_where_jsbsims_roll_gust_diverges(seed):
    """At 670 ft/s JSBSim's Milspec roll gust diverges below about 13 ft (TURBULENCE_FLOOR_FT): a shallow descent
    to the ground through moderate turbulence touches down with a sane roll rate, and the turbulence is off
    below the floor only."""
    sim = turbulent_sim(seed)
    sim.apply_launch(LaunchCondition("low", altitude_ft=80.0, mach=0.6, alpha_deg=0.0, gamma_deg=-3.0))
    severities, rates = [], []
    while sim.step(1):
        severities.append((sim.h_agl_ft, sim.get(prop.TURB_SEVERITY)))
        rates.append(abs(sim.get("velocities/p-rad_sec")))
    assert {sev for h, sev in severities if h < TURBULENCE_FLOOR_FT} == {0.0}
    assert {sev for h, sev in severities if h >= TURBULENCE_FLOOR_FT} == {Turbulence().severity}
    assert math.degrees(max(rates)) < 30.0


def test_turbulence_comes_back_above_the_floor():
    """Climbing out of the last feet, the turbulence is on again, at its own severity."""
    sim = turbulent_sim(4)
    sim.apply_launch(LaunchCondition("low", altitude_ft=20.0, mach=0.6, alpha_deg=0.0, gamma_deg=5.0))
    assert sim.step(1) and sim.get(prop.TURB_SEVERITY) == 0.0
    while sim.h_agl_ft < TURBULENCE_FLOOR_FT:
        assert sim.step(1)
    assert sim.get(prop.TURB_SEVERITY) == Turbulence().severity


def test_a_launch_after_a_turbulent_touchdown_flies_in_turbulence_again():
    """The hold does not outlive its flight: launched again on the same models, the glide has its turbulence."""
    sim = turbulent_sim(1)
    sim.apply_launch(LaunchCondition("low", altitude_ft=80.0, mach=0.6, alpha_deg=0.0, gamma_deg=-3.0))
    while sim.step(1):
        pass
    assert sim.get(prop.TURB_SEVERITY) == 0.0
    sim.apply_launch("LC1")
    assert sim.get(prop.TURB_SEVERITY) == Turbulence().severity


def test_missing_aircraft_names_the_path(tmp_path):
    with pytest.raises(AircraftNotFoundError, match=r"aircraft/vtail_glider/vtail_glider\.xml"):
        GliderSim(root=tmp_path)


def test_unknown_launch_lists_valid_ones(sim):
    with pytest.raises(UnknownLaunchConditionError, match="valid: LC1, LC2"):
        sim.apply_launch("LC9")


@pytest.mark.parametrize(("edit", "message"), [
    (lambda xml: xml[: len(xml) // 2], r"JSBSim could not load aircraft 'vtail_glider' from .*: In file .*"
                                       r"vtail_glider\.xml: line \d+ XML parse error"),
    (lambda xml: xml.replace("fcs/rcf-cmd-norm", "fcs/right-cmd-norm").replace("fcs/lcf-cmd-norm", "fcs/left-cmd-norm"),
     r"aircraft 'vtail_glider' has no fcs/rcf-cmd-norm, fcs/lcf-cmd-norm property"),
])
def test_an_aircraft_that_cannot_be_flown_is_a_simulation_error(tmp_path, edit, message) -> None:
    import shutil

    from glider_rl.sim.assets import jsbsim_root
    from glider_rl.sim.simulator import SimulationError

    shutil.copytree(jsbsim_root() / "aircraft", tmp_path / "aircraft")
    xml = tmp_path / "aircraft" / "vtail_glider" / "vtail_glider.xml"
    xml.write_text(edit(xml.read_text()))
    with pytest.raises(SimulationError, match=message):
        GliderSim(root=tmp_path)
