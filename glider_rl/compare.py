"""Controllers against each other on identical seeded scenarios: the work behind ``glider-compare``.

Every controller flies the same scenarios: one seed per (launch, condition, run), shared by
all controllers (common random numbers). The seed fixes the launch dispersions and
JSBSim's turbulence, so differences between rows are differences between controllers.
Runs are independent and go to a process pool; the results do not depend on its size.

Each run is also measured against the range limit: ``limit_km`` is the maximum-range glide
(``glider_rl.optimal``) from that run's launch altitude and Mach in the condition's steady
wind (``limit="run"``, the default), or from the nominal launch (``"nominal"``), and
``range_pct_of_limit`` is the run's range as a percentage of it. Solutions are cached on disk,
so every controller of a scenario, and every later comparison, reuses them.
"""

from __future__ import annotations

import importlib
import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from glider_rl.conditions import get_conditions
from glider_rl.env import Dispersion, GliderEnv
from glider_rl.hooks import pause_point
from glider_rl.launch import LaunchCondition, get_launch
from glider_rl.lqr import VARIANTS, make_lqr
from glider_rl.optimal import OptimalControlError, OptimalGlide, SteadyWind, limit
from glider_rl.policy import Policy
from glider_rl.records import write_text
from glider_rl.rollout import fly
from glider_rl.workers import parent_alive, run_tasks

LEARNED = "ddpg"
CONTROLLERS = (LEARNED, *VARIANTS)
SUMMARY_COLUMNS = ("controller", "launch", "condition", "run", "seed", "range_km", "crosstrack_km", "flight_time_s",
                   "impact_north_km", "impact_east_km", "mean_alpha_deg", "max_abs_beta_deg", "rms_p_dps",
                   "rms_r_dps", "fin_effort", "launch_h_ft", "launch_mach", "limit_km", "range_pct_of_limit",
                   "termination")
_FLIGHT_COLUMNS = SUMMARY_COLUMNS[5:15]  # from rollout.Summary
LIMITS = ("run", "nominal", "none")
MAX_RUNS = 10_000  # per launch and condition: the scenario list is built up front
NOMINAL_RUN = -1  # the undispersed calm glide each CEP is also measured about


class CompareError(ValueError):
    """Bad comparison input: unknown names, no policy for ddpg, a non-positive run count."""


@dataclass(frozen=True)
class Scenario:
    controller: str
    launch: str
    condition: str
    run: int
    seed: int

    @property
    def name(self) -> str:
        """The trajectory file's stem: ``<controller>_<launch>_<condition>_<run>`` (run ``nominal``)."""
        run = "nominal" if self.run == NOMINAL_RUN else self.run
        return f"{self.controller}_{self.launch}_{self.condition.replace('+', '-')}_{run}"


def scenario_seed(seed: int, launch: str, condition: str, run: int) -> int:
    """The same for every controller: common random numbers across them."""
    key = [seed, *(ord(c) for c in f"{launch}|{condition}"), run + 1]
    return int(np.random.SeedSequence(key).generate_state(1)[0])


def scenarios(controllers: Sequence[str], launches: Sequence[str], conditions: Sequence[str], runs: int,
              seed: int) -> list[Scenario]:
    """Every controller x launch x condition x run, plus each controller's nominal calm glide."""
    out = []
    for launch in launches:
        for controller in controllers:
            nominal_seed = scenario_seed(seed, launch, "calm", NOMINAL_RUN)
            out.append(Scenario(controller, launch, "calm", NOMINAL_RUN, nominal_seed))
            for condition in conditions:
                out += [Scenario(controller, launch, condition, run, scenario_seed(seed, launch, condition, run))
                        for run in range(runs)]
    return out


def check_inputs(controllers: Sequence[str], launches: Sequence[str], conditions: Sequence[str], runs: int,
                 policy: str | None, limit_mode: str = "run") -> None:
    """Raise CompareError (or the name's own error) before any glide is flown."""
    if limit_mode not in LIMITS:
        raise CompareError(f"unknown --limit {limit_mode!r}; valid: {', '.join(LIMITS)}")
    unknown = [c for c in controllers if c not in CONTROLLERS]
    if unknown:
        raise CompareError(f"unknown controller {unknown[0]!r}; valid: {', '.join(CONTROLLERS)}")
    if not 1 <= runs <= MAX_RUNS:
        raise CompareError(f"--runs must be between 1 and {MAX_RUNS}, got {runs}")
    for launch in launches:
        get_launch(launch)
    for condition in conditions:
        get_conditions(condition)
    if LEARNED in controllers:
        if policy is None:
            raise CompareError("controller 'ddpg' needs --policy (a glider-train .pt, an SB3 .zip or module:attr)")
        load_learned(policy, 0.0)  # fail now, not in a worker


# ----------------------------------------------------------------------------- policies
class SB3Policy:
    """A Stable-Baselines3 model (trained on GliderEnv's observation) as a Policy."""

    def __init__(self, model: Any) -> None:
        self.model = model

    def reset(self) -> None:
        """Stateless."""

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.model.predict(obs, deterministic=True)[0]


def load_learned(spec: str, course_deg: float) -> Policy:
    """``--policy``: a glider-train checkpoint (.pt), an SB3 model (.zip) or ``module:attr``.

    ``module:attr`` names a Policy object, or a callable that returns one.
    """
    from glider_rl.ddpg import CheckpointError, DDPGPolicy

    if spec.endswith(".zip"):
        if not Path(spec).is_file():
            raise CheckpointError(f"policy {spec} does not exist")
        import stable_baselines3 as sb3

        for algo in ("TD3", "SAC", "DDPG", "PPO"):
            try:
                return SB3Policy(getattr(sb3, algo).load(spec, device="cpu"))
            except (ValueError, KeyError, TypeError, AssertionError):
                continue
        raise CheckpointError(f"policy {spec} is not a Stable-Baselines3 TD3/SAC/DDPG/PPO model")
    if spec.endswith(".pt"):
        return DDPGPolicy.load(spec, course_deg)
    if ":" in spec:
        module, _, attr = spec.partition(":")
        try:
            obj = getattr(importlib.import_module(module), attr)
        except (ImportError, AttributeError) as error:
            raise CompareError(f"cannot import policy {spec!r}: {error}") from None
        # a class (which passes the protocol check itself) or a factory is called; an instance is used as it is
        policy = obj() if isinstance(obj, type) or (callable(obj) and not isinstance(obj, Policy)) else obj
        if not isinstance(policy, Policy):
            raise CompareError(f"{spec} is not a Policy (needs reset() and __call__(obs) -> action)")
        return policy
    raise CompareError(f"policy {spec!r}: expected a .pt checkpoint, an SB3 .zip or module:attr")


# ----------------------------------------------------------------------------- flying
_CACHE: dict[tuple[str, str, str | None], Policy] = {}  # per worker process


def _policy(controller: str, launch: str, policy_spec: str | None) -> Policy:
    key = (controller, launch, policy_spec)
    if key not in _CACHE:
        course = get_launch(launch).heading_deg
        _CACHE[key] = load_learned(policy_spec, course) if controller == LEARNED else make_lqr(controller, launch)
    return _CACHE[key]


def _planned_from_launch(env: GliderEnv, scenario: Scenario) -> Policy:
    """``lqr-optimal`` tracks the optimal glide from the launch state it finds itself in, as a guidance system would.

    The env is reset with the scenario's seed to learn the dispersed launch (``fly`` resets it again
    with the same seed, so the glide is the same); the plan is the cached limit of that launch.
    """
    env.reset(seed=scenario.seed)
    nominal = get_launch(scenario.launch)
    launched = replace(env.active_launch, heading_deg=nominal.heading_deg, alpha_deg=nominal.alpha_deg)
    return make_lqr("lqr-optimal", launched, sim=env.sim, course_deg=nominal.heading_deg,
                    wind=SteadyWind.of(scenario.condition))


def range_limit(launch: LaunchCondition, condition: str) -> OptimalGlide | None:
    """The cached maximum-range glide from a launch state in a condition's steady wind; None if IPOPT fails."""
    try:
        return limit(launch, SteadyWind.of(condition))
    except OptimalControlError:
        return None


def _row_of(scenario: Scenario) -> dict[str, Any]:
    return {"controller": scenario.controller, "launch": scenario.launch, "condition": scenario.condition,
            "run": scenario.run, "seed": scenario.seed}


def scenario_of(row: dict[str, Any]) -> Scenario:
    """The scenario a summary row belongs to."""
    return Scenario(row["controller"], row["launch"], row["condition"], int(row["run"]), int(row["seed"]))


def error_row(scenario: Scenario, error: Exception | str) -> dict[str, Any]:
    """The summary row of a run that could not be flown: NaN numbers, the cause in ``termination``."""
    return {**_row_of(scenario), **{c: math.nan for c in SUMMARY_COLUMNS[5:-1]}, "termination": f"error: {error}"}


BACKENDS = ("pool", "ray")
_TRAJECTORY_KEY = "trajectory_csv"  # a shipped trajectory (Ray), written by the driver


def fly_scenario(args: tuple[Scenario, str | None, str | None, bool, dict[str, Any], str, int | None, bool]
                 ) -> dict[str, Any]:
    """One glide; writes its trajectory CSV (or ships it back as text) and returns its summary row (never raises).

    Nothing is written once the comparison (process ``parent_pid``, None on a Ray node) is gone.
    """
    scenario, policy_spec, trajectory_dir, disperse, env_kwargs, limit_mode, parent_pid, ship = args
    nominal = scenario.run == NOMINAL_RUN
    row = _row_of(scenario)
    pause_point("compare.fly")
    try:
        env = GliderEnv(launch=scenario.launch, condition=scenario.condition,
                        dispersion=Dispersion() if disperse and not nominal else None, **env_kwargs)
        if scenario.controller == "lqr-optimal":
            policy = _planned_from_launch(env, scenario)
        else:
            policy = _policy(scenario.controller, scenario.launch, policy_spec)
        episode = fly(env, policy, seed=scenario.seed)
    except Exception as error:  # a broken run is a result, not the end of the comparison
        return error_row(scenario, error)
    pause_point("compare.write")
    if parent_pid is not None and not parent_alive(parent_pid):
        return row
    if trajectory_dir is not None or ship:
        csv = episode.trajectory.to_csv(index=False, float_format="%.6g")
        if trajectory_dir is not None:
            write_text(Path(trajectory_dir) / f"{scenario.name}.csv", csv)
        else:
            row[_TRAJECTORY_KEY] = csv
    summary = episode.summary.as_dict()
    launched = env.active_launch
    row.update({c: summary[c] for c in _FLIGHT_COLUMNS})
    row.update(launch_h_ft=launched.altitude_ft, launch_mach=launched.mach, limit_km=math.nan,
               range_pct_of_limit=math.nan, termination=summary["termination"])
    if limit_mode != "none":
        optimum = range_limit(launched if limit_mode == "run" else get_launch(scenario.launch), scenario.condition)
        if optimum is not None:
            row.update(limit_km=optimum.range_km, range_pct_of_limit=100.0 * summary["range_km"] / optimum.range_km)
    return row


def run_all(todo: Sequence[Scenario], policy_spec: str | None, trajectory_dir: Path | None, jobs: int,
            disperse: bool = True, progress: Callable[[Iterable], Iterable] = lambda it: it,
            env_kwargs: dict[str, Any] | None = None, limit_mode: str = "run",
            on_row: Callable[[dict[str, Any]], None] = lambda row: None,
            done: Sequence[dict[str, Any]] = (), backend: str = "pool", address: str | None = None,
            nodes: dict[str, int] | None = None) -> pd.DataFrame:
    """Fly every scenario on ``jobs`` processes (or as Ray tasks); rows sorted, so the table is independent of both.

    ``on_row`` sees each row as its glide lands (to stream it to disk); ``done`` are rows of an
    interrupted comparison, kept as they are. With the pool, a run whose worker dies is flown
    again alone; if it kills that worker too, it is recorded as an error and the comparison goes
    on. With ``backend="ray"`` Ray retries it (``cluster.MAX_RETRIES``), on any node, and the
    trajectories come back to this process to be written; ``nodes`` counts the runs per Ray node.
    """
    where = str(trajectory_dir) if trajectory_dir else None

    def lost(task: tuple, error: Exception) -> dict[str, Any]:
        return error_row(task[0], error)

    if backend == "ray":
        from glider_rl import cluster

        work = [(s, policy_spec, None, disperse, env_kwargs or {}, limit_mode, None, where is not None) for s in todo]
        results = cluster.run_tasks(fly_scenario, work, lost, address, nodes)
    else:
        parent = os.getpid()
        work = [(s, policy_spec, where, disperse, env_kwargs or {}, limit_mode, parent, False) for s in todo]
        results = run_tasks(fly_scenario, work, jobs, on_lost=lost)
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
    table = pd.DataFrame(rows, columns=SUMMARY_COLUMNS)
    return table.sort_values(["controller", "launch", "condition", "run"], ignore_index=True)


# ----------------------------------------------------------------------------- statistics
def cep50(points: np.ndarray, center: np.ndarray | None = None) -> float:
    """Circular error probable: the median distance of the points from ``center`` (default their mean)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(pts) == 0:
        return math.nan
    c = pts.mean(axis=0) if center is None else np.asarray(center, dtype=float)
    return float(np.median(np.linalg.norm(pts - c, axis=1)))


def statistics(summary: pd.DataFrame) -> pd.DataFrame:
    """Per controller x launch x condition: success, range, cross-track, CEP50, flight time."""
    rows = []
    runs = summary[summary.run != NOMINAL_RUN]
    for (controller, launch, condition), group in runs.groupby(["controller", "launch", "condition"], sort=True):
        nominal = summary[(summary.controller == controller) & (summary.launch == launch)
                          & (summary.run == NOMINAL_RUN)]
        impacts = group[["impact_north_km", "impact_east_km"]].dropna().to_numpy()
        center = nominal[["impact_north_km", "impact_east_km"]].to_numpy()[0] if len(nominal) else None
        rows.append({
            "controller": controller, "launch": launch, "condition": condition, "runs": len(group),
            "success_rate": float((group.termination == "ground").mean()),
            "range_mean_km": group.range_km.mean(), "range_std_km": group.range_km.std(ddof=0),
            "crosstrack_mean_km": group.crosstrack_km.mean(),
            "abs_crosstrack_mean_km": group.crosstrack_km.abs().mean(),
            "cep50_about_mean_km": cep50(impacts),
            "cep50_about_nominal_km": cep50(impacts, center) if center is not None else math.nan,
            "flight_time_mean_s": group.flight_time_s.mean(),
            "limit_mean_km": group.limit_km.mean(),
            "range_pct_of_limit_mean": group.range_pct_of_limit.mean(),
        })
    return pd.DataFrame(rows)


def markdown(stats: pd.DataFrame) -> str:
    """stats.csv as the table summary.md and the README show."""
    header = ("| controller | launch | condition | runs | success | range km (mean ± std) | % of limit "
              "| \\|cross-track\\| km | CEP50 about mean km | CEP50 about nominal km | flight s |")
    lines = [header, "|" + "---|" * 11]
    for r in stats.itertuples():
        pct = f"{r.range_pct_of_limit_mean:.1f}" if math.isfinite(r.range_pct_of_limit_mean) else "n/a"
        lines.append(f"| {r.controller} | {r.launch} | {r.condition} | {r.runs} | {r.success_rate:.0%} | "
                     f"{r.range_mean_km:.1f} ± {r.range_std_km:.1f} | {pct} | {r.abs_crosstrack_mean_km:.2f} | "
                     f"{r.cep50_about_mean_km:.2f} | {r.cep50_about_nominal_km:.2f} | {r.flight_time_mean_s:.0f} |")
    return "\n".join(lines) + "\n"
