"""A policy that commands the LQR: its actions flown by lqr-glide, a guidance law's commands as its labels."""

from __future__ import annotations

import math

import numpy as np
import pytest

from glider_rl.common.units import wrap_pi
from glider_rl.controllers.commanded import CommandedPolicy, commanded_flight
from glider_rl.controllers.guidance import make_guidance
from glider_rl.dynamics.footprint import FootprintConfig
from glider_rl.envs.observations import INDEX
from glider_rl.envs.target import TargetConfig, TargetEnv
from glider_rl.evaluation.rollout import fly

TARGET = TargetConfig(footprint=FootprintConfig(bearings=8, nodes=30))  # test_footprint's: one solve per session
PSI, COURSE_ERROR = INDEX["psi"], INDEX["course_error"]


@pytest.fixture(scope="module")
def env() -> TargetEnv:
    return TargetEnv(launch="LC2", target=TARGET)


@pytest.fixture(scope="module")
def flight(env):
    return commanded_flight("LC2", env.sim)


class _Labelled:
    """A guidance law flown through the interface: each step its own commands, as their labels, to the fins."""

    def __init__(self, law, flight) -> None:
        self.law, self.flight, self.labels = law, flight, []

    def reset(self) -> None:
        self.law.reset()

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        self.law(obs)
        self.labels.append(self.flight.label(obs, self.law.commands))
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
    labelled = _Labelled(law, flight)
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
    for _ in range(60):
        fins = flight.fins(obs, np.zeros(2))
        commanded.append(math.degrees(flight.commands.heading_rad - psi0))
        obs, _, terminated, _, _ = env.step(fins)
        assert not terminated
    np.testing.assert_allclose(commanded[:30], 0.3 * np.arange(1, 31), atol=1e-9)  # at 3 deg/s from the heading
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


def test_the_heading_command_turns_at_mpcs_rate_and_on_the_last_leg_at_its_rate(env, flight) -> None:
    for final, step_deg in ((False, 0.3), (True, 1.5)):  # 3 deg/s, then the last leg's 15 deg/s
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
