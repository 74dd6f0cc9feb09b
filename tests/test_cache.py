"""Derived models depend on their cache key alone: never on a flown sim, a cache's history, or a cache that fails."""

from __future__ import annotations

import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from glider_rl.common import cache
from glider_rl.common.cache import CacheWarning
from glider_rl.controllers.lqr import make_lqr
from glider_rl.controllers.variants import LQR_VARIANTS
from glider_rl.dynamics.optimal import OptimalConfig, SteadyWind, limit
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.sim.simulator import GliderSim

BIN = Path(sys.executable).parent
COARSE = OptimalConfig(nodes=20)  # a limit solved in about a second: these tests are about the cache, not the mesh


@pytest.fixture(scope="module")
def flown() -> GliderEnv:
    """An env whose sim has just flown 30 s of moderate turbulence (wind and turbulence models still set)."""
    env, pilot = GliderEnv(launch="LC1", condition="turbulence"), make_lqr("lqr", "LC1")
    obs, _ = env.reset(seed=31)
    for _ in range(300):
        obs, _, terminated, truncated, _ = env.step(pilot(obs))
        assert not (terminated or truncated)
    assert env.sim.time_s == pytest.approx(30.0)
    return env


def _models(sim: GliderSim | None, folder: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv(cache.CACHE_ENV, str(folder))
    polar = load_polar(sim)
    glide = limit("LC2", SteadyWind(), load_polar(sim))
    gains = {name: np.stack([p.K for p in make_lqr(name, "LC2", sim=sim).points]) for name in LQR_VARIANTS}
    return polar, glide, gains


def test_polar_limit_and_gains_through_a_flown_sim_equal_a_fresh_sims(flown, tmp_path, monkeypatch) -> None:
    polar, glide, gains = _models(flown.sim, tmp_path / "flown", monkeypatch)
    fresh_polar, fresh_glide, fresh_gains = _models(None, tmp_path / "fresh", monkeypatch)
    for name in ("cl", "cd", "fin_norm", "density_slugs_ft3", "gravity_eff_ft_s2"):
        np.testing.assert_array_equal(getattr(polar, name), getattr(fresh_polar, name), err_msg=name)
    assert glide.range_km == fresh_glide.range_km
    pd.testing.assert_frame_equal(glide.schedule, fresh_glide.schedule, check_exact=True)
    for name in LQR_VARIANTS:
        np.testing.assert_array_equal(gains[name], fresh_gains[name], err_msg=name)


def test_an_unwritable_cache_warns_once_and_gives_the_same_results(tmp_path, monkeypatch) -> None:
    writable = load_polar()  # the session's cache
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder\n")
    monkeypatch.setattr(cache, "_warned", set())
    monkeypatch.setenv(cache.CACHE_ENV, str(blocked / "cache"))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        polar = load_polar()
        glide = limit("LC2", SteadyWind(), polar, COARSE)
    said = [w for w in caught if issubclass(w.category, CacheWarning)]
    assert len(said) == 1 and "working uncached" in str(said[0].message) and str(blocked) in str(said[0].message)
    np.testing.assert_array_equal(polar.cd, writable.cd)
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path / "good"))
    assert glide.range_km == limit("LC2", SteadyWind(), writable, COARSE).range_km


def test_an_unreadable_cache_entry_is_recomputed(tmp_path, monkeypatch) -> None:
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path))
    glide = limit("LC2", SteadyWind(), load_polar(), COARSE)
    (schedule,) = tmp_path.glob("optimal-*/schedule.csv")
    header = "t_s,downrange_m,h_ft,tas_fps,mach,alpha_deg,gamma_deg\n"
    for garbage in ("a,b\n1,2\n", header + "0,1,x,3,4,5,6\n1,2,3,4,5,6,7\n", header):
        schedule.write_text(garbage)
        again = limit("LC2", SteadyWind(), load_polar(), COARSE)
        assert again.range_km == glide.range_km and list(again.schedule.columns) == list(glide.schedule.columns)
        assert pd.read_csv(schedule).shape == glide.schedule.shape  # replaced by the solution
    (polar_file,) = tmp_path.glob("polar-*.npz")
    polar_file.write_bytes(b"not an npz")
    np.testing.assert_array_equal(load_polar().cl, load_polar(cache=tmp_path).cl)


def _compare(out: Path, cache_folder: Path, conditions: list[str], jobs: int,
             controllers: tuple[str, ...] = ("lqr-glide", "lqr-optimal")) -> tuple[bytes, str]:
    """glider-compare as a user runs it, in its own process with its own cache.

    From the nominal launch (one range limit to solve): what is tested is the history of the sims
    the models are computed on, which turbulent glides used to leave in the polar and the designs.
    """
    argv = [str(BIN / "glider-compare"), "--controllers", *controllers, "--launch", "LC2", "--condition", *conditions,
            "--runs", "1", "--seed", "31", "--max-flight-time-s", "30", "--no-dispersion", "--figures", "none",
            "--quiet", "--jobs", str(jobs), "--out", str(out)]
    env = {**os.environ, cache.CACHE_ENV: str(cache_folder)}
    done = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return (out / "summary.csv").read_bytes(), done.stderr


def test_the_summary_does_not_depend_on_what_flew_first_nor_on_the_cache(tmp_path) -> None:
    """After a turbulent glide filled the cache (the issue's recipe), from an empty cache on 2 jobs with the
    conditions the other way round, and with an unwritable cache: the same bytes."""
    _compare(tmp_path / "first", tmp_path / "turbulent", ["turbulence"], 1, ("lqr",))
    after_turbulence, _ = _compare(tmp_path / "a", tmp_path / "turbulent", ["turbulence", "calm"], 1)
    from_empty, _ = _compare(tmp_path / "b", tmp_path / "empty", ["calm", "turbulence"], 2)
    blocked = tmp_path / "a-file"
    blocked.write_text("not a folder\n")
    uncached, said = _compare(tmp_path / "c", blocked / "cache", ["turbulence", "calm"], 2)
    assert after_turbulence == from_empty == uncached
    summary = pd.read_csv(tmp_path / "a" / "summary.csv")
    assert summary.limit_km.notna().all() and not summary.termination.str.startswith("error").any()
    assert said.strip().splitlines() == [  # once, by the command; its workers stay quiet
        f"glider-compare: warning: cannot write the glider-rl cache in {blocked / 'cache'} (Not a directory): "
        f"working uncached (set {cache.CACHE_ENV} to a writable folder to keep results between runs)"]
