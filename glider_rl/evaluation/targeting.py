"""The target task's comparison (``glider-compare --task target``): every controller flies the same aim points.

A run is a seed, as in the glide comparison (``scenarios.scenario_seed``: the same launch
dispersion, wind, turbulence and aircraft for every controller), and the aim point is drawn
from it by the target env (``envs.target``), so every controller of a run aims at the same
point. A run's ``miss_m`` is the WGS84 distance from the touchdown to the aim point. An aim
point outside the footprint of the run's steady wind is flown and reported, but judged apart
(``aim_reachable`` false): it is the scenario's fault, not the controller's. Per cell: CEP50
about the aim point (the median miss) and the shares within 50, 100 and 200 m, over the
reachable runs.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from glider_rl.common.units import FT_TO_M, KT_TO_FPS
from glider_rl.controllers.commanded import commanded_guidance
from glider_rl.controllers.guidance import make_guidance
from glider_rl.controllers.variants import COMMANDED_GUIDANCE
from glider_rl.envs.glider_env import Dispersion
from glider_rl.envs.target import TargetEnv
from glider_rl.evaluation.rollout import fly, reached_ground
from glider_rl.evaluation.scenarios import Scenario, scenario_row, scenario_seed
from glider_rl.sim.assets import aircraft_digest
from glider_rl.sim.uncertainty import level_rank

TARGET_COLUMNS = ("controller", "launch", "condition", "run", "seed", "uncertainty", "aim_downrange_m",
                  "aim_crossrange_m", "aim_range_share", "aim_reachable", "impact_downrange_m", "impact_crossrange_m",
                  "miss_m", "impact_speed_mps", "flight_time_s", "wind_kt", "wind_from_deg", "termination")
RADII_M = (50.0, 100.0, 200.0)  # the shares within these of the aim point (issue 25's goals)
_CACHE: dict[tuple, Any] = {}  # guidance per worker process: its LQR design and its flown reach table


def grid(controllers: Sequence[str], launches: Sequence[str], conditions: Sequence[str], runs: int, seed: int,
         uncertainties: Sequence[str] = ("none",)) -> list[Scenario]:
    """Every controller x launch x condition x uncertainty x run (no nominal glide: each run has its own aim)."""
    return [Scenario(controller, launch, condition, run, scenario_seed(seed, launch, condition, run), level)
            for launch in launches for controller in controllers for condition in conditions
            for level in uncertainties for run in range(runs)]


def _guidance(controller: str, launch: str, env: TargetEnv):
    key = (controller, launch, str(env.sim.root), env.sim.aircraft, aircraft_digest(env.sim.root, env.sim.aircraft))
    if key not in _CACHE:
        _CACHE[key] = (commanded_guidance if controller in COMMANDED_GUIDANCE else make_guidance)(controller, launch,
                                                                                                  env.sim)
    return _CACHE[key]


def fly_target(args: tuple[Scenario, Any, str | None, bool, dict[str, Any], str, int | None, bool]) -> dict[str, Any]:
    """One glide to the run's aim point; writes its trajectory and returns its row (never raises).

    Takes ``runner.fly_scenario``'s arguments, so ``runner.run_all`` dispatches it: the learner (label,
    PolicySource) flies the runs of its label, a guidance law the others; the limit mode is not used.
    """
    from glider_rl.evaluation.runner import keep_trajectory, learned_policy

    scenario, learner, trajectory_dir, disperse, env_kwargs, _, parent_pid, ship = args
    row = scenario_row(scenario)
    try:
        learned = learned_policy(learner, scenario)
        env = TargetEnv(launch=scenario.launch, condition=scenario.condition, uncertainty=scenario.uncertainty,
                        dispersion=Dispersion() if disperse else None, **env_kwargs, **(learned.env if learned else {}))
        policy = learned.policy if learned else _guidance(scenario.controller, scenario.launch, env)
        episode = fly(env, policy, seed=scenario.seed)
    except Exception as error:  # a broken run is a result, not the end
        return error_row(scenario, error)
    if not keep_trajectory(row, scenario, episode, trajectory_dir, parent_pid, ship):
        return row
    last = episode.trajectory.iloc[-1]
    wind = env.active_conditions.wind
    row.update(aim_downrange_m=env.aim.downrange_m, aim_crossrange_m=env.aim.crossrange_m,
               aim_range_share=env.aim_share, aim_reachable=_reachable(env),
               impact_downrange_m=float(last.downrange_m), impact_crossrange_m=float(last.crossrange_m),
               miss_m=env.miss_m(), flight_time_s=float(last.t_s),
               impact_speed_mps=float(np.sqrt(last.U_fps**2 + last.V_fps**2 + last.W_fps**2)) * FT_TO_M,
               wind_kt=wind.speed_fps / KT_TO_FPS if wind else 0.0, wind_from_deg=wind.from_deg if wind else 0.0,
               termination=episode.summary.termination)
    return row


def _reachable(env: TargetEnv) -> bool:
    """Whether the run's aim point is inside its true airframe's footprint in its steady wind."""
    if env.sim.model.nominal:
        return bool(env.aim_reachable)
    from glider_rl.dynamics.optimal import SteadyWind, limit
    from glider_rl.dynamics.polar import load_polar

    launched = env.active_launch
    drawn = limit(launched, polar=load_polar(env.sim, model=env.sim.model)).range_km
    factor = drawn / limit(launched, polar=load_polar(env.sim)).range_km
    footprint = env.footprint_of(env.launch).scaled(factor).drifted(SteadyWind.of(env.active_conditions))
    return bool(footprint.reachable(env.aim.downrange_m, env.aim.crossrange_m))


def error_row(scenario: Scenario, error: Exception | str) -> dict[str, Any]:
    """The row of a run that could not be flown: NaN numbers, the cause in ``termination``."""
    numbers = {c: math.nan for c in TARGET_COLUMNS[6:-1]}
    return {**scenario_row(scenario), **numbers, "aim_reachable": False, "termination": f"error: {error}"}


def per_cell(summary: pd.DataFrame) -> pd.DataFrame:
    """Per controller x launch x condition x uncertainty: CEP50 about the aim point and the shares within
    ``RADII_M``, over the runs whose aim point was reachable; how many were not."""
    rows = []
    keys = ["controller", "launch", "condition", "uncertainty"]
    for (controller, launch, condition, level), group in sorted(summary.groupby(keys, sort=False),
                                                                 key=lambda kv: (*kv[0][:3], level_rank(kv[0][3]))):
        fair = group[group.aim_reachable.astype(bool)]
        landed = fair[reached_ground(fair.termination)]
        miss = landed.miss_m.to_numpy()
        row = {"controller": controller, "launch": launch, "condition": condition, "uncertainty": level,
               "runs": len(group), "reachable_runs": len(fair),
               "reached_ground_rate": len(landed) / len(fair) if len(fair) else math.nan,
               "failures": _failures(fair),
               "cep50_m": float(np.median(miss)) if len(miss) else math.nan,
               "miss_max_m": float(miss.max()) if len(miss) else math.nan}
        for radius in RADII_M:  # a run that did not reach the ground is not within any radius
            row[f"within_{radius:.0f}m"] = float((miss <= radius).sum() / len(fair)) if len(fair) else math.nan
        row["impact_speed_mean_mps"] = landed.impact_speed_mps.mean()
        row["flight_time_mean_s"] = landed.flight_time_s.mean()
        rows.append(row)
    return pd.DataFrame(rows)


def _failures(group: pd.DataFrame) -> str:
    """How the runs that did not reach the ground ended, e.g. ``alpha:2 error:1`` (empty when all did)."""
    ends = group.termination.astype(str).where(~reached_ground(group.termination), None).dropna()
    counts = ends.str.split(":").str[0].value_counts()
    return " ".join(f"{name}:{n}" for name, n in sorted(counts.items()))


def markdown(stats: pd.DataFrame) -> str:
    """The per-cell table as Markdown (tabulate), the uncertainty column only where a level other than none was
    flown."""
    from tabulate import tabulate

    table = stats.copy()
    for radius in RADII_M:
        table[f"within_{radius:.0f}m"] = (100.0 * table[f"within_{radius:.0f}m"]).round(0)
    table["reached_ground_rate"] = (100.0 * table.reached_ground_rate).round(0)
    if set(table.uncertainty) == {"none"}:
        table = table.drop(columns="uncertainty")
    headers = {"reached_ground_rate": "ground %", "within_50m": "<= 50 m %", "within_100m": "<= 100 m %",
               "within_200m": "<= 200 m %", "cep50_m": "CEP50 m", "miss_max_m": "max miss m",
               "impact_speed_mean_mps": "impact m/s", "flight_time_mean_s": "time s", "reachable_runs": "reachable"}
    table = table.rename(columns=headers)
    return tabulate(table, headers="keys", tablefmt="github", showindex=False, floatfmt=".1f") + "\n"
