"""A policy that commands the LQR: its actions flown by lqr-glide, a guidance law's commands as its labels."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from glider_rl.common.units import wrap_pi
from glider_rl.controllers.commanded import CommandConfig, CommandedPolicy, LawCommands, commanded_flight
from glider_rl.controllers.guidance import make_guidance
from glider_rl.controllers.learned import PolicySource, load
from glider_rl.dynamics.footprint import FootprintConfig
from glider_rl.envs.observations import INDEX
from glider_rl.envs.target import TargetConfig, TargetEnv
from glider_rl.evaluation.rollout import fly

TARGET = TargetConfig(footprint=FootprintConfig(bearings=8, nodes=30))  # test_footprint's: one solve per session
PSI, COURSE_ERROR = INDEX["psi"], INDEX["course_error"]
SHIPPED = Path(__file__).resolve().parents[1] / "results" / "policies" / "target-commands.pt"


@pytest.fixture(scope="module")
def env() -> TargetEnv:
    return TargetEnv(launch="LC2", target=TARGET)


@pytest.fixture(scope="module")
def flight(env):
    return commanded_flight("LC2", env.sim, CommandConfig(filter_s=0.0))  # the rate limits alone, to the step


class _Recorded(LawCommands):
    """The law's labels, kept as they are flown."""

    def __init__(self, law, flight) -> None:
        super().__init__(law, flight)
        self.labels: list[np.ndarray] = []

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        self.labels.append(super().__call__(obs))
        return self.labels[-1]


def test_a_guidance_laws_commands_flown_through_the_interface_land_where_the_law_lands(env, flight) -> None:
    law = make_guidance("energy", "LC2", env.sim)
    reach = 0.6 * env.footprint_of().range_at(math.radians(45.0))
    aim = {"downrange_m": reach * math.cos(math.radians(45.0)), "crossrange_m": reach * math.sin(math.radians(45.0))}
    direct = fly(env, law, seed=0, options={"aim": aim}).summary.termination
    direct_miss_m = env.miss_m()
    flight.reset()
    flight.follow(law.commands, law.final)  # a handover where the law touched down: its offset and its latch
    assert flight.final and flight.commands.alpha_offset_rad == law.commands[1] != 0.0
    labelled = _Recorded(law, flight)
    commanded = fly(env, CommandedPolicy(labelled, flight), seed=0, options={"aim": aim}).summary.termination
    assert direct == commanded == "ground"
    assert env.miss_m() == pytest.approx(direct_miss_m, abs=0.5)  # the same glide: under 15 m (issue 25)
    assert env.miss_m() < 15.0 and flight.final  # the interface's last leg, latched as the law's
    labels = np.array(labelled.labels)
    assert np.abs(labels).max() <= 1.0 and np.abs(labels[:, 1]).max() > 0.0  # the last leg's offset was labelled


def test_the_alpha_offset_moves_at_its_rate_to_its_bounds(env, flight) -> None:
    obs, _ = env.reset(seed=0)
    flight.reset()
    rate_deg = flight.config.final.alpha_rate_dps / 10.0  # per 10 Hz step
    offsets = []
    for action in [(0.0, 1.0)] * 50 + [(0.0, -1.0)] * 60:
        obs, _, terminated, _, _ = env.step(flight.fins(obs, np.array(action)))
        assert not terminated
        offsets.append(math.degrees(flight.commands.alpha_offset_rad))
    expected_up = np.minimum(rate_deg * np.arange(1, 51), 12.0)  # to a1 = 1's 12 deg
    np.testing.assert_allclose(offsets[:50], expected_up, atol=1e-9)
    expected_down = np.maximum(offsets[49] - rate_deg * np.arange(1, 61), -2.0)  # to the lower bound, -2 deg
    np.testing.assert_allclose(offsets[50:], expected_down, atol=1e-9)


def test_a_zero_action_points_the_heading_command_at_the_aim_point(env, flight) -> None:
    bearing = math.radians(10.0)  # 10 deg right of the course, half the footprint's range
    reach = 0.5 * env.footprint_of().range_at(bearing)
    obs, _ = env.reset(seed=0, options={"aim": {"downrange_m": reach * math.cos(bearing),
                                                "crossrange_m": reach * math.sin(bearing)}})
    flight.reset()
    psi0, commanded = float(obs[PSI]), []
    for _ in range(100):
        fins = flight.fins(obs, np.zeros(2))
        commanded.append(math.degrees(flight.commands.heading_rad - psi0))
        obs, _, terminated, _, _ = env.step(fins)
        assert not terminated
    np.testing.assert_allclose(commanded[:30], 0.15 * np.arange(1, 31), atol=1e-9)  # at 1.5 deg/s from the heading
    sight = math.degrees(wrap_pi(obs[COURSE_ERROR] + obs[-2]))  # the aim point's bearing off the launch course
    assert commanded[-1] == pytest.approx(sight, abs=0.5)  # then on the aim point
    assert math.degrees(obs[PSI] - psi0) > 3.0  # and the LQR turns after it


def test_a_label_is_the_heading_off_the_aim_points_bearing_and_the_offset_in_action_units(env, flight) -> None:
    obs, _ = env.reset(seed=0)
    sight = float(obs[COURSE_ERROR] + obs[-2])  # the launch course is north
    np.testing.assert_allclose(flight.label(obs, (sight + math.pi / 2, math.radians(6.0))), [0.5, 0.5], atol=1e-6)
    np.testing.assert_allclose(flight.label(obs, (sight - math.radians(350.0), 0.0)), [10.0 / 180.0, 0.0],
                               atol=1e-6)  # wrapped
    np.testing.assert_array_equal(flight.label(obs, (sight, math.radians(30.0))), [0.0, 1.0])  # the offset clipped
    np.testing.assert_allclose(flight.label(obs, (None, 0.0)), [wrap_pi(obs[PSI] - sight) / math.pi, 0.0],
                               atol=1e-6)  # before the law's first step: the heading flown


def test_the_heading_command_turns_at_mpcs_planned_rate_and_on_the_last_leg_at_its_rate(env, flight) -> None:
    for final, step_deg in ((False, 0.15), (True, 1.5)):  # mpc's fastest planned turn, 1.5 deg/s; the last leg's 15
        obs, _ = env.reset(seed=0)
        flight.reset()
        flight.follow((None, 0.0), final)  # a handover on the last leg latches it
        psi0, commanded = float(obs[PSI]), []
        for _ in range(5):
            wanted = wrap_pi(psi0 + math.radians(15.0) - float(obs[COURSE_ERROR] + obs[-2])) / math.pi
            fins = flight.fins(obs, np.array([wanted, 0.0]))  # 15 deg right of the launch heading
            commanded.append(math.degrees(flight.commands.heading_rad - psi0))
            obs, *_ = env.step(fins)
        np.testing.assert_allclose(commanded, step_deg * np.arange(1, 6), atol=1e-9)


def test_the_filter_lags_what_the_actions_ask_for_by_its_time_constant_before_the_last_leg(env) -> None:
    filtered, k = commanded_flight("LC2", env.sim), 0.1 / 1.1  # the default 1 s at 10 Hz
    obs, _ = env.reset(seed=0)
    filtered.reset()
    assert filtered.asked is None
    obs, *_ = env.step(filtered.fins(obs, np.zeros(2)))  # the first step starts the filter on what it asks
    heading0, offset0 = filtered.asked
    assert offset0 == 0.0
    sight = float(obs[COURSE_ERROR] + obs[-2])  # the aim point's bearing (the launch course is north)
    filtered.fins(obs, np.array([-10.0 / 180.0, 0.5]))  # 10 deg left of the aim point, a 6 deg offset
    heading1, offset1 = filtered.asked
    assert offset1 == pytest.approx(k * math.radians(6.0), rel=1e-9)
    wanted = sight - math.radians(10.0)
    assert wrap_pi(heading1 - heading0) == pytest.approx(k * wrap_pi(wanted - heading0), abs=1e-7)
    assert abs(math.degrees(wrap_pi(heading1 - heading0))) > 0.5  # a step that the filter saw, not noise
    filtered.follow((heading1, offset1), True)  # on the last leg nothing is lagged: the aim is asked as it is
    filtered.fins(obs, np.array([-10.0 / 180.0, 0.5]))
    assert filtered.asked == pytest.approx((wanted, math.radians(6.0)), abs=1e-6)


def test_the_shipped_commanding_policy_reads_the_guidance_state_and_lands_near_its_aim_points(env) -> None:
    learned = load(PolicySource(str(SHIPPED)), env.launch.heading_deg, "LC2")
    assert isinstance(learned.policy, CommandedPolicy) and learned.policy.commander.guidance  # 12 guidance inputs
    misses = []
    for share, bearing_deg in ((0.6, 0.0), (0.5, 30.0), (0.4, -45.0)):  # calm LC2: 104, 201 and 55 m when shipped
        bearing = math.radians(bearing_deg)
        reach = share * env.footprint_of().range_at(bearing)
        aim = {"downrange_m": reach * math.cos(bearing), "crossrange_m": reach * math.sin(bearing)}
        assert fly(env, learned.policy, seed=0, options={"aim": aim}).summary.termination == "ground"
        misses.append(env.miss_m())
    assert max(misses) < 500.0, misses  # not issue 25's 200 m: the README's "Learned guidance over the LQR"
