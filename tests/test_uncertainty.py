"""The drawn aircraft: levels, seeded draws, and each factor measured in JSBSim."""

from __future__ import annotations

import numpy as np
import pytest

from glider_rl.envs.glider_env import GliderEnv
from glider_rl.evaluation.runner import range_limit
from glider_rl.sim import properties as prop
from glider_rl.sim.launch import get_launch
from glider_rl.sim.simulator import GliderSim
from glider_rl.sim.uncertainty import (
    LEVELS,
    FinFailure,
    Level,
    ModelError,
    UncertaintyError,
    draw,
    get_level,
    level_rank,
)


def test_none_is_the_nominal_aircraft_and_perfect_sensors():
    drawn = draw("none", 12345)
    assert drawn.model == ModelError() and drawn.model.nominal
    assert drawn.failure is None and drawn.sensor_scale == 0.0


def test_draws_are_seeded_and_the_levels_share_their_numbers():
    assert draw("moderate", 7) == draw("moderate", 7)
    assert draw("moderate", 7) != draw("moderate", 8)
    light, moderate = draw("light", 7).model, draw("moderate", 7).model
    for name in ("cl_scale", "cd_scale", "cm_scale", "damping_scale", "inertia_scale"):
        # moderate's sigma is twice light's for these, and both clip at 2 sigma: the same normal, twice as far
        assert getattr(moderate, name) - 1.0 == pytest.approx(2.0 * (getattr(light, name) - 1.0), abs=1e-12)
    assert draw("severe", 7).failure is not None and draw("moderate", 7).failure is None


def test_a_levels_part_keeps_that_parts_draws_and_zeroes_the_rest():
    """``severe-actuators`` is severe's fin lag, rate, biases and failure on the nominal airframe with perfect sensors;
    ``severe-sensors`` severe's sensors (the same sensor seed) on the nominal aircraft; the parts sort after their
    level."""
    whole, actuators, sensors = draw("severe", 7), draw("severe-actuators", 7), draw("severe-sensors", 7)
    kept = ("fin_lag_scale", "fin_rate_scale", "rcf_bias_deg", "lcf_bias_deg")
    for name, value in actuators.model.as_dict().items():
        assert value == (getattr(whole.model, name) if name in kept else ModelError().as_dict()[name]), name
    assert actuators.failure == whole.failure is not None and actuators.sensor_scale == 0.0
    assert sensors.model.nominal and sensors.failure is None
    assert (sensors.sensor_scale, sensors.sensor_seed) == (whole.sensor_scale, whole.sensor_seed)
    assert sorted(["severe", "moderate-sensors", "none", "moderate", "moderate-aero"], key=level_rank) == [
        "none", "moderate", "moderate-aero", "moderate-sensors", "severe"]
    with pytest.raises(UncertaintyError, match="unknown uncertainty level 'moderate-wings'; valid: none, light, "
                                               "moderate, severe, or LEVEL-PART with PART one of aero, mass"):
        get_level("moderate-wings")


def test_clipped_at_two_sigma_over_many_draws():
    cd = np.array([draw("moderate", seed).model.cd_scale for seed in range(2000)])
    assert cd.min() >= 0.8 - 1e-12 and cd.max() <= 1.2 + 1e-12
    assert np.std(cd) == pytest.approx(0.1 * 0.95, rel=0.08)  # a 2-sigma clip keeps 95 % of a normal's sigma


def test_bad_names_and_factors_are_refused():
    with pytest.raises(UncertaintyError, match=r"unknown uncertainty level 'extreme'; valid: none, light"):
        get_level("extreme")
    with pytest.raises(UncertaintyError, match=r"ModelError\.cd_scale must be a positive number, got 0\.0"):
        ModelError(cd_scale=0.0)
    with pytest.raises(UncertaintyError, match=r"FinFailure\.fin must be 'rcf' or 'lcf'"):
        FinFailure("left", 0.5, 10.0)


def test_mass_inertia_and_cg_as_drawn():
    nominal = GliderSim()
    nominal.apply_launch("LC1")
    j0 = np.asarray(nominal.fdm.get_mass_balance().get_J())
    m0, x0 = nominal.get(prop.MASS_SLUGS), nominal.get(prop.CG_X_IN)
    sim = GliderSim(model=ModelError(mass_scale=1.1, inertia_scale=1.2, cg_shift_in=0.5))
    sim.apply_launch("LC1")
    j = np.asarray(sim.fdm.get_mass_balance().get_J())
    assert sim.get(prop.MASS_SLUGS) / m0 == pytest.approx(1.1, abs=1e-9)
    assert sim.get(prop.CG_X_IN) - x0 == pytest.approx(0.5, abs=1e-9)
    assert sim.get(prop.CG_Z_IN) == pytest.approx(nominal.get(prop.CG_Z_IN), abs=1e-9)
    # 1.2 about the old cg; the new cg 0.5 in aft takes off W d^2 (0.08 slug ft^2) from Iyy and Izz
    assert np.diag(j) / np.diag(j0) == pytest.approx([1.2, 1.2, 1.2], abs=2e-4)
    assert j[0, 2] == pytest.approx(j0[0, 2], abs=1e-9)


def test_a_degraded_fin_gives_a_proportionally_smaller_moment():
    def roll_moment(sim: GliderSim, fin: float) -> float:
        sim.apply_launch("LC2", fins=(fin, 0.0))
        return sim.get(prop.ROLL_MOMENT_LBSFT)

    sim = GliderSim()
    healthy = roll_moment(sim, 0.3) - roll_moment(sim, 0.0)
    FinFailure("rcf", 0.4, 0.0).apply(sim, sim.model)
    degraded = roll_moment(sim, 0.3) - roll_moment(sim, 0.0)
    assert abs(healthy) > 10.0
    assert degraded / healthy == pytest.approx(0.4, abs=1e-9)


def test_the_fin_fails_mid_glide_at_its_time():
    level = Level("test", fin_failure=(0.5, 0.5), failure_window_s=(1.0, 1.0))  # the RCF or LCF at 1 s, to half
    env = GliderEnv(launch="LC2", uncertainty=level)
    env.reset(seed=3)
    failure = env.active_uncertainty.failure
    effectiveness = prop.RCF_EFFECTIVENESS if failure.fin == "rcf" else prop.LCF_EFFECTIVENESS
    for _ in range(9):
        env.step(np.zeros(2))
    assert env.sim.get(effectiveness) == 1.0  # 0.9 s
    env.step(np.zeros(2))
    assert env.sim.get(effectiveness) == 0.5  # 1.0 s


def test_scaled_drag_gives_a_proportionally_shorter_limit():
    launch = get_launch("LC1")
    nominal = range_limit(launch, "calm")
    draggy = range_limit(launch, "calm", model=ModelError(cd_scale=1.15))
    assert nominal.range_km / draggy.range_km == pytest.approx(1.15, rel=0.01)


def test_every_level_is_documented_in_order():
    assert list(LEVELS) == ["none", "light", "moderate", "severe"]
    scales = [lvl.sensor_scale for lvl in LEVELS.values()]
    assert scales == sorted(scales) and scales[0] == 0.0
