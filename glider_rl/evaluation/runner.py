"""Fly a comparison's scenarios: one glide per scenario (:func:`fly_scenario`), on a pool or Ray (:func:`run_all`).

Each run is also measured against the range limit: ``limit_km`` is the maximum-range glide
(``glider_rl.dynamics.optimal``) from that run's launch altitude and Mach in the condition's steady
wind (``limit="run"``, the default), or from the nominal launch (``"nominal"``), and
``range_pct_of_limit`` is the run's range as a percentage of it. Solutions are cached on disk,
so every controller of a scenario, and every later comparison, reuses them. Runs are independent;
the rows do not depend on the pool's size or the backend.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import pandas as pd

from glider_rl.common.pause import pause_point
from glider_rl.common.records import write_text
from glider_rl.common.units import KT_TO_FPS
from glider_rl.controllers.learned import Learned, PolicySource, SB3Policy, check_label, load, source_digests
from glider_rl.controllers.lqg import make_controller
from glider_rl.controllers.lqr import oracle_tracker
from glider_rl.controllers.policy import Policy
from glider_rl.controllers.variants import ORACLE, VARIANTS
from glider_rl.dynamics.optimal import OptimalControlError, OptimalGlide, SteadyWind, limit
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.glider_env import Dispersion, GliderEnv
from glider_rl.evaluation.rollout import fly, reached_ground
from glider_rl.evaluation.scenarios import (
    NOMINAL_RUN,
    SUMMARY_COLUMNS,
    Scenario,
    error_row,
    scenario_of,
    scenario_row,
)
from glider_rl.parallel.workers import parent_alive, run_tasks
from glider_rl.sim.assets import aircraft_digest
from glider_rl.sim.conditions import Conditions
from glider_rl.sim.launch import LaunchCondition, get_launch
from glider_rl.sim.simulator import GliderSim
from glider_rl.sim.uncertainty import ModelError

_FLIGHT_COLUMNS = SUMMARY_COLUMNS[5:15]  # from rollout.Summary


def learned_controller(source: PolicySource, label: str | None = None) -> tuple[str, Learned]:
    """The learned controller's label (``label``, else the model's own: ddpg, td3, sac, ...) and the model,
    loaded once here so that a bad policy fails before any glide."""
    learned = load(source, 0.0)
    if isinstance(learned.policy, SB3Policy) and learned.policy.normalise is None:
        zip_path = Path(source.spec)  # beside the zip, or in rl-zoo3's folder named after the zip
        found = [p for p in (zip_path.with_name("vecnormalize.pkl"), zip_path.with_suffix("") / "vecnormalize.pkl")
                 if p.is_file()]
        hint = f"; {found[0]} is beside it: --vecnormalize {found[0]}" if found else ""
        warnings.warn(f"{source.spec} is flown on raw observations (no --vecnormalize): a model trained under "
                      f"VecNormalize flies blind without its statistics{hint}", UnnormalisedPolicyWarning,
                      stacklevel=2)
    return check_label(label or learned.label, VARIANTS), learned


class UnnormalisedPolicyWarning(UserWarning):
    """An SB3 model flown without VecNormalize statistics (the README's finding: raw inputs saturate an actor)."""


_CACHE: dict[tuple, Any] = {}  # per worker process
PLANNED = ("lqr-optimal", "lqg-optimal", ORACLE)  # planned per run from its launch


def _lqr(controller: str, launch: str, sim: GliderSim) -> Policy:
    """An LQR (or LQG) variant for a launch, designed on ``sim``'s aircraft (a fresh calm copy of it: ``lqr.design``).

    Memoised per worker by everything the design depends on, the aircraft files' content included.
    """
    key = (controller, launch, str(sim.root), sim.aircraft, aircraft_digest(sim.root, sim.aircraft))
    if key not in _CACHE:
        _CACHE[key] = make_controller(controller, launch, sim=sim)
    return _CACHE[key]


def learned_policy(learner: Learner, scenario: Scenario) -> Learned | None:
    """The learned controller if it flies ``scenario`` (its label is the run's controller), for the launch's course,
    loaded once per worker process; else None."""
    if not learner or scenario.controller != learner[0]:
        return None
    source = learner[1]  # keyed on its files' content too: a file rewritten in place is another policy
    key = (source, scenario.launch, tuple(source_digests(source).values()))
    if key not in _CACHE:
        _CACHE[key] = load(source, get_launch(scenario.launch).heading_deg, scenario.launch)
    return _CACHE[key]


def planned_from_sensors(sensed_launch: dict[str, float], launch: str, sim: GliderSim,
                         controller: str = "lqr-optimal") -> Policy:
    """``lqr-optimal`` tracks the optimal glide from the launch state its sensors report, in calm air, as a guidance
    system that is told neither the dispersion nor the wind would.

    ``sensed_launch`` is the env's ``reset`` info of that name (the launch plus each sensor's error);
    nothing of the true launch, aircraft or wind reaches the plan. The plan is the cached limit of the
    nominal aircraft from that state.
    """
    nominal = get_launch(launch)
    sensed = replace(nominal, altitude_ft=sensed_launch["altitude_ft"], mach=sensed_launch["mach"])
    return make_controller(controller, sensed, sim=sim, course_deg=nominal.heading_deg)


def _planned(env: GliderEnv, scenario: Scenario) -> Policy:
    """The planned tracker of a run: ``lqr-optimal`` (``lqg-optimal``) from what it senses, ``lqr-optimal-oracle``
    from the truth.

    The env is reset with the scenario's seed to learn the launch (``fly`` resets it again with the same
    seed, so the glide is the same). The oracle, for analysis only, plans from the true dispersed launch
    in the condition's true steady wind, on the run's drawn aircraft (``lqr.oracle_tracker``).
    """
    _, info = env.reset(seed=scenario.seed)
    if scenario.controller != ORACLE:
        return planned_from_sensors(info["sensed_launch"], scenario.launch, env.sim, scenario.controller)
    return oracle_tracker(env)


def range_limit(launch: LaunchCondition, condition: str | Conditions,
                sim: GliderSim | None = None, model: ModelError | None = None) -> OptimalGlide | None:
    """The cached maximum-range glide of ``sim``'s aircraft (default: the bundled one), as ``model`` makes it
    (default nominal), from a launch state in a condition's steady wind; None if IPOPT fails."""
    try:
        return limit(launch, SteadyWind.of(condition), load_polar(sim, model=model))
    except OptimalControlError:
        return None


_TRAJECTORY_KEY = "trajectory_csv"  # a shipped trajectory (Ray), written by the driver


Learner = tuple[str, PolicySource] | None  # the learned controller's label and source


def fly_scenario(args: tuple[Scenario, Learner, str | None, bool, dict[str, Any], str, int | None, bool]
                 ) -> dict[str, Any]:
    """One glide; writes its trajectory CSV (or ships it back as text) and returns its summary row (never raises).

    Nothing is written once the comparison (process ``parent_pid``, None on a Ray node) is gone.
    """
    scenario, learner, trajectory_dir, disperse, env_kwargs, limit_mode, parent_pid, ship = args
    nominal = scenario.run == NOMINAL_RUN
    row = scenario_row(scenario)
    pause_point("compare.fly")
    try:
        learned = learned_policy(learner, scenario)
        env = GliderEnv(launch=scenario.launch, condition=scenario.condition, uncertainty=scenario.uncertainty,
                        dispersion=Dispersion() if disperse and not nominal else None,
                        **env_kwargs, **(learned.env if learned else {}))
        if learned is not None:
            policy = learned.policy
        elif scenario.controller in PLANNED:
            policy = _planned(env, scenario)
        else:
            policy = _lqr(scenario.controller, scenario.launch, env.sim)
        episode = fly(env, policy, seed=scenario.seed)
    except (Exception, SystemExit) as error:  # a broken run (or a policy that exits) is a result, not the end
        return error_row(scenario, f"the policy called sys.exit({error.code!r})" if isinstance(error, SystemExit)
                         else error)
    pause_point("compare.write")
    if not keep_trajectory(row, scenario, episode, trajectory_dir, parent_pid, ship):
        return row
    summary = episode.summary.as_dict()
    launched = env.active_launch
    row.update({c: summary[c] for c in _FLIGHT_COLUMNS})
    wind = env.active_conditions.wind
    row.update(wind_kt=wind.speed_fps / KT_TO_FPS if wind else 0.0, wind_from_deg=wind.from_deg if wind else 0.0)
    row.update(launch_h_ft=launched.altitude_ft, launch_mach=launched.mach, limit_km=math.nan,
               range_pct_of_limit=math.nan, termination=summary["termination"])
    row.update(env.active_uncertainty.columns())
    if limit_mode != "none":  # what the run's true aircraft could have done, in the run's true steady wind
        optimum = range_limit(launched if limit_mode == "run" else get_launch(scenario.launch),
                              env.active_conditions, env.sim, env.sim.model)
        if optimum is not None:  # only a glide that reached the ground is a range: the others keep their limit only
            row.update(limit_km=optimum.range_km)
            if reached_ground(summary["termination"]):
                row.update(range_pct_of_limit=100.0 * summary["range_km"] / optimum.range_km)
    return row


def keep_trajectory(row: dict[str, Any], scenario: Scenario, episode, trajectory_dir: str | None,
                    parent_pid: int | None, ship: bool) -> bool:
    """Write a run's trajectory CSV into ``trajectory_dir``, or put it in ``row`` for the driver to write (``ship``,
    Ray); False, writing nothing, once the comparison (process ``parent_pid``) is gone."""
    if parent_pid is not None and not parent_alive(parent_pid):
        return False
    if trajectory_dir is not None or ship:
        csv = episode.trajectory.to_csv(index=False, float_format="%.6g")
        if trajectory_dir is not None:
            write_text(Path(trajectory_dir) / f"{scenario.name}.csv", csv)
        else:
            row[_TRAJECTORY_KEY] = csv
    return True


def run_all(todo: Sequence[Scenario], learner: Learner, trajectory_dir: Path | None, jobs: int,
            disperse: bool = True, progress: Callable[[Iterable], Iterable] = lambda it: it,
            env_kwargs: dict[str, Any] | None = None, limit_mode: str = "run",
            on_row: Callable[[dict[str, Any]], None] = lambda row: None,
            done: Sequence[dict[str, Any]] = (), backend: str = "pool", address: str | None = None,
            nodes: dict[str, int] | None = None, task: str = "glide") -> pd.DataFrame:
    """Fly every scenario on ``jobs`` processes (or as Ray tasks); rows sorted, so the table is independent of both.

    ``on_row`` sees each row as its glide lands (to stream it to disk); ``done`` are rows of an
    interrupted comparison, kept as they are. With the pool, a run whose worker dies is flown
    again alone; if it kills that worker too, it is recorded as an error and the comparison goes
    on. With ``backend="ray"`` Ray retries it (``cluster.MAX_RETRIES``), on any node, and the
    trajectories come back to this process to be written; ``nodes`` counts the runs per Ray node.
    ``task="target"`` flies ``targeting.fly_target`` instead, with its columns.
    """
    where = str(trajectory_dir) if trajectory_dir else None
    flown, columns, broken = _TASKS[task]()

    def lost(work: tuple, error: Exception) -> dict[str, Any]:
        return broken(work[0], error)

    if backend == "ray":
        from glider_rl.parallel import cluster
        work = [(s, learner, None, disperse, env_kwargs or {}, limit_mode, None, where is not None) for s in todo]
        results = cluster.run_tasks(flown, work, lost, address, nodes)
    else:
        parent = os.getpid()
        work = [(s, learner, where, disperse, env_kwargs or {}, limit_mode, parent, False) for s in todo]
        results = run_tasks(flown, work, jobs, on_lost=lost, preload=("torch",) if learner is not None else ())
    rows = list(done)
    try:
        for row in progress(results):
            csv = row.pop(_TRAJECTORY_KEY, None)
            if csv is not None:
                write_text(Path(where) / f"{scenario_of(row).name}.csv", csv)
            on_row(row)
            rows.append(row)
    finally:
        results.close()  # on Ctrl-C too: the workers are stopped now, not at garbage collection
    table = pd.DataFrame(rows, columns=columns)
    return table.sort_values(["controller", "launch", "condition", "run"], ignore_index=True)


def _glide_task() -> tuple[Callable, tuple[str, ...], Callable]:
    return fly_scenario, SUMMARY_COLUMNS, error_row


def _target_task() -> tuple[Callable, tuple[str, ...], Callable]:
    from glider_rl.evaluation import targeting

    return targeting.fly_target, targeting.TARGET_COLUMNS, targeting.error_row


_TASKS = {"glide": _glide_task, "target": _target_task}  # what a run flies, its row's columns, a lost run's row
