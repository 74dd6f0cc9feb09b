"""The LQR: the gain against scipy's Riccati solution, and full nonlinear glides in JSBSim."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.linalg
from glide_energy import energy_range_km

from glider_rl.controllers.lqr import (
    DECOUPLED_STATES,
    FULL_STATES,
    BrysonLimits,
    LQRConfig,
    UnknownControllerError,
    design,
    make_lqr,
    oracle_tracker,
)
from glider_rl.controllers.policy import Policy
from glider_rl.dynamics.optimal import limit
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.glider_env import Dispersion, GliderEnv
from glider_rl.evaluation.rollout import Episode, fly
from glider_rl.evaluation.runner import range_limit
from glider_rl.sim.launch import get_launch
from glider_rl.sim.simulator import GliderSim
from glider_rl.sim.uncertainty import get_level


@pytest.mark.parametrize("course_hold", [True, False])
def test_gain_is_the_riccati_solution(sim: GliderSim, course_hold: bool) -> None:
    points = design("LC1", LQRConfig(course_hold=course_hold), sim)
    assert len(points) == 6
    for p in points:
        P = scipy.linalg.solve_continuous_are(p.A, p.B, p.Q, p.R)
        np.testing.assert_allclose(p.K, np.linalg.solve(p.R, p.B.T @ P), rtol=1e-6, atol=1e-10)
        assert p.K.shape == (2, len(FULL_STATES if course_hold else DECOUPLED_STATES))
        assert np.all(p.closed_loop_eigenvalues.real < 0)
    assert max(points[0].open_loop_eigenvalues.real) > 0  # the Dutch roll the LQR stabilises


def test_schedule_holds_the_launch_dynamic_pressure(sim: GliderSim) -> None:
    points = design("LC2", LQRConfig(), sim)
    alphas = [p.trim.alpha_deg for p in points]
    assert points[0].trim.altitude_ft == 35_000.0 and points[-1].trim.altitude_ft == 2000.0
    assert max(alphas) - min(alphas) < 0.3  # same lift coefficient all the way down
    assert points[-1].trim.mach < points[0].trim.mach


def glide(name: str, launch: str, condition: str = "calm", **env_kwargs) -> tuple[Episode, object]:
    env = GliderEnv(launch=launch, condition=condition, **env_kwargs)
    controller = make_lqr(name, env.launch, sim=GliderSim(), course_deg=env_kwargs.get("course_deg"))
    assert isinstance(controller, Policy)
    return fly(env, controller, seed=0), controller


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_lqr_glides_to_the_ground_on_course(launch: str) -> None:
    episode, controller = glide("lqr", launch)
    s, t = episode.summary, episode.trajectory.iloc[1:]
    assert s.termination == "ground"
    assert abs(s.crosstrack_km) < 1.0
    t_all = episode.trajectory
    speed = np.sqrt(t_all.U_fps**2 + t_all.V_fps**2 + t_all.W_fps**2)
    assert s.range_km == pytest.approx(energy_range_km(load_polar(), t_all.h_ft, t_all.mach, speed), rel=0.02)
    h = [p.trim.altitude_ft for p in controller.points]
    trim_alpha = np.interp(t.h_ft, h, [p.trim.alpha_deg for p in controller.points])
    assert np.mean(np.abs(t.alpha_deg - trim_alpha) < 1.0) > 0.9


def test_lqr_survives_moderate_turbulence() -> None:
    episode, _ = glide("lqr", "LC2", "turbulence")
    assert episode.summary.termination == "ground"
    assert abs(episode.summary.crosstrack_km) < 1.0
    assert episode.summary.max_abs_beta_deg > 1.0  # the turbulence was really there


def test_decoupled_drifts_from_an_initial_heading_error() -> None:
    """The paper's LQR (no psi/cross-track feedback) keeps a 5 deg launch heading error."""
    launch = replace(get_launch("LC2"), heading_deg=5.0)
    full, _ = glide("lqr", launch, course_deg=0.0)
    decoupled, _ = glide("lqr-decoupled", launch, course_deg=0.0)
    assert abs(full.summary.crosstrack_km) < 1.0
    assert abs(decoupled.summary.crosstrack_km) > 5.0  # about 89 km * sin(5 deg) = 7.8 km


def test_unknown_controller_lists_variants() -> None:
    valid = "valid: lqr, lqr-decoupled, lqr-integral, lqr-glide, lqr-optimal"
    with pytest.raises(UnknownControllerError, match=f"unknown LQR 'pid'; {valid}"):
        make_lqr("pid", "LC1")


def test_design_at_a_chosen_alpha(sim: GliderSim) -> None:
    points = design("LC1", LQRConfig(alpha_deg=1.0), sim)
    assert points[0].trim.alpha_deg == pytest.approx(1.0, abs=0.01)
    assert points[0].trim.mach > 0.85  # a lower alpha trims faster than LC1's 2.5 deg at Mach 0.85
    assert all(abs(p.trim.alpha_deg - 1.0) < 0.5 for p in points)


def test_integral_variant_cancels_the_crosswind_offset() -> None:
    full, _ = glide("lqr", "LC2", "wind")
    integral, controller = glide("lqr-integral", "LC2", "wind")
    assert controller.states[-1] == "y_int"
    assert abs(full.summary.crosstrack_km) > 0.8  # no integral action: a steady offset
    assert abs(integral.summary.crosstrack_km) < 0.1
    assert integral.summary.termination == "ground"


def test_glide_schedule_holds_the_best_glide_of_the_polar(sim: GliderSim) -> None:
    polar = load_polar(sim)
    points = design("LC2", LQRConfig(set_point="best-glide"), sim)
    for p in points:
        best = polar.best_glide(p.trim.altitude_ft)
        assert p.trim.alpha_deg == pytest.approx(best.alpha_deg, abs=0.01)
        assert p.trim.l_over_d == pytest.approx(best.l_over_d, rel=1e-3)
        assert p.trim.l_over_d >= polar.steady_glide(p.trim.altitude_ft, p.trim.mach + 0.02).l_over_d


def test_lqr_glide_out_glides_lqr_at_lc2() -> None:
    lqr, _ = glide("lqr", "LC2")
    best, controller = glide("lqr-glide", "LC2")
    assert controller.states[-1] == "y_int"
    assert best.summary.termination == "ground" and abs(best.summary.crosstrack_km) < 0.1
    assert best.summary.range_km > 1.3 * lqr.summary.range_km  # 129 km against 90 km on this model


@pytest.mark.parametrize("launch", ["LC1", "LC2"])
def test_lqr_optimal_reaches_97_percent_of_the_limit(launch: str) -> None:
    episode, controller = glide("lqr-optimal", launch)
    optimum = limit(launch)
    assert episode.summary.termination == "ground" and abs(episode.summary.crosstrack_km) < 0.1
    assert episode.summary.range_km >= 0.97 * optimum.range_km
    assert episode.summary.range_km <= 1.005 * optimum.range_km  # a 6-DoF glide cannot beat its point-mass limit
    assert len(controller.points) == (optimum.schedule.mach >= LQRConfig().reference_mach_floor).sum()
    # the flare is flown: at least 70 % of the distance the optimum makes after its flare starts
    flare_km = optimum.flare_start_km
    assert episode.trajectory.downrange_m.iloc[-1] / 1000.0 > flare_km + 0.7 * (optimum.range_km - flare_km)


def _alphas_deg(env: GliderEnv, lqr, offset_deg: float | None, steps: int = 150, scheduled: bool = False
                ) -> np.ndarray:
    """Alpha (deg) over ``steps`` control steps from the LC2 launch, the path held at the schedule's own with an
    alpha offset of ``offset_deg`` (None: no path command): the launch's path, or with ``scheduled`` the schedule's
    path as it goes (``hold_path(None, offset)``)."""
    obs, _ = env.reset(seed=0)
    lqr.reset()
    if scheduled:
        lqr.hold_path(None, np.radians(offset_deg))
    elif offset_deg is not None:
        _, z0, _ = lqr.gains(float(obs[9]))
        alpha0 = np.arctan2(z0[lqr.states.index("W")], z0[lqr.states.index("U")])
        lqr.hold_path(z0[lqr.states.index("theta")] - alpha0, np.radians(offset_deg))
    alphas = []
    for _ in range(steps):
        obs, _, terminated, _, _ = env.step(lqr(obs))
        assert not terminated
        alphas.append(np.degrees(obs[12]))
    return np.array(alphas)


def test_a_held_path_moves_alpha_by_the_offset_and_reset_clears_it() -> None:
    env = GliderEnv(launch="LC2", observation="extended")
    lqr = make_lqr("lqr-glide", "LC2", sim=env.sim)
    free = _alphas_deg(env, lqr, None)
    raised = _alphas_deg(env, lqr, 2.0)
    # the design holds alpha: 2 deg more is flown within a few seconds (80-90 % of it: the speed mode takes the rest)
    assert np.mean(raised[50:] - free[50:]) == pytest.approx(1.7, abs=0.4)
    assert np.array_equal(_alphas_deg(env, lqr, None), free)  # its reset() dropped the command: the same glide
    # on the schedule's own path: at offset 0 the schedule's glide itself, and 15 s in, the launch's path with it
    assert np.array_equal(_alphas_deg(env, lqr, 0.0, scheduled=True), free)
    np.testing.assert_allclose(_alphas_deg(env, lqr, 2.0, scheduled=True), raised, atol=0.05)


def _share_of_limit(env: GliderEnv, policy: Policy, seed: int) -> tuple[float, str]:
    """The glide's range as a share of its own aircraft's limit, and how it ended (perfect sensors: the tracker reads
    the true state)."""
    episode = fly(env, policy, seed=seed)
    optimum = range_limit(env.active_launch, env.active_conditions, env.sim, model=env.active_uncertainty.model)
    return episode.summary.range_km / optimum.range_km, episode.summary.termination


def test_the_oracle_is_planned_and_designed_on_the_drawn_aircraft() -> None:
    """LC1 calm, dispersed, moderate's aircraft (seed 4: CL x0.97, CD x0.95, fin lag x1.5): the nominal plan falls
    10 % short of the drawn aircraft's limit; the oracle, planned on that aircraft, flies 99 % of it."""
    env = GliderEnv(launch="LC1", uncertainty="moderate-aircraft", dispersion=Dispersion())
    gentle = LQRConfig(limits=BrysonLimits(fin_norm=0.1))
    nominal_share, nominal_end = _share_of_limit(env, make_lqr("lqr-optimal", "LC1", gentle), seed=4)
    env.reset(seed=4)
    oracle_share, oracle_end = _share_of_limit(env, oracle_tracker(env, gentle), seed=4)
    assert (nominal_end, oracle_end) == ("ground", "ground")
    assert nominal_share < 0.93 and oracle_share > 0.99


def test_a_gentler_fin_weight_keeps_the_tracker_in_the_envelope_with_a_slow_fin() -> None:
    """Moderate's fin lag alone (seed 2: the lag x1.6): the Bryson fin limit of 0.25 leaves the envelope in alpha,
    0.1 flies 99 % of the limit (``TrainConfig.demo_fin_norm``)."""
    lag_only = replace(get_level("moderate-actuators"), rate_loss=0.0, fin_bias_sd_deg=0.0)
    env = GliderEnv(launch="LC1", uncertainty=lag_only)
    ends = {}
    for fin_norm in (0.25, 0.1):
        tracker = make_lqr("lqr-optimal", "LC1", LQRConfig(limits=BrysonLimits(fin_norm=fin_norm)))
        ends[fin_norm] = _share_of_limit(env, tracker, seed=2)
    assert ends[0.25][1] == "alpha" and ends[0.25][0] < 0.5
    assert ends[0.1][1] == "ground" and ends[0.1][0] > 0.99


def test_the_alpha_limiter_keeps_the_float_off_the_stall_for_a_few_metres() -> None:
    """LC2 calm, the robust recipe's teacher (fin limit 0.1, the float at 400 ft): past the reference's Mach floor
    the tracker pulls to alpha 15 deg and Mach 0.24 in its float; limited at 8 deg it floats at most 12 deg, faster,
    and lands within 0.2 km of the same range (``LQRConfig.alpha_limit_deg``, ``TrainConfig.demo_alpha_limit_deg``)."""
    env = GliderEnv(launch="LC2")
    floats = {}
    for limit_deg in (None, 8.0):
        design_ = LQRConfig(limits=BrysonLimits(fin_norm=0.1), flare_clearance_ft=400.0, alpha_limit_deg=limit_deg)
        episode = fly(env, make_lqr("lqr-optimal", "LC2", design_), seed=0)
        low = episode.trajectory[episode.trajectory.h_ft < 1000.0]
        floats[limit_deg] = (episode.summary.termination, episode.summary.range_km, low.alpha_deg.max(),
                             low.mach.min())
    (free_end, free_km, free_alpha, free_mach), (end, km, alpha, mach) = floats[None], floats[8.0]
    assert (free_end, end) == ("ground", "ground")
    assert free_alpha > 14.0 and alpha < 12.0
    assert mach > free_mach + 0.015
    assert km == pytest.approx(free_km, abs=0.2)
