"""Controllers against each other on identical seeded scenarios: the work behind ``glider-compare``.

Every controller flies the same scenarios: one seed per (launch, condition, run), shared by
all controllers (common random numbers). The seed fixes the launch dispersions and
JSBSim's turbulence, so differences between rows are differences between controllers.
Runs are independent and go to a process pool; the results do not depend on its size.

Each run is also measured against the range limit: ``limit_km`` is the maximum-range glide
(``glider_rl.dynamics.optimal``) from that run's launch altitude and Mach in the condition's steady
wind (``limit="run"``, the default), or from the nominal launch (``"nominal"``), and
``range_pct_of_limit`` is the run's range as a percentage of it. Solutions are cached on disk,
so every controller of a scenario, and every later comparison, reuses them.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from glider_rl.common.pause import pause_point
from glider_rl.common.records import write_text
from glider_rl.common.units import KT_TO_FPS
from glider_rl.controllers.learned import Learned, PolicySource, check_label, load, source_digests
from glider_rl.controllers.lqr import VARIANTS, make_lqr
from glider_rl.controllers.policy import Policy
from glider_rl.dynamics.optimal import OptimalControlError, OptimalGlide, SteadyWind, limit
from glider_rl.dynamics.polar import load_polar
from glider_rl.envs.glider_env import Dispersion, GliderEnv
from glider_rl.evaluation.rollout import COURSE_TOLERANCE_KM, fly
from glider_rl.parallel.workers import parent_alive, run_tasks
from glider_rl.sim.assets import aircraft_digest
from glider_rl.sim.conditions import Conditions, get_conditions
from glider_rl.sim.launch import LaunchCondition, get_launch
from glider_rl.sim.simulator import GliderSim

LEARNED = ("learned", "ddpg")  # names in --controllers for the --policy (rows use its label)
CONTROLLERS = (*LEARNED, *VARIANTS)
SUMMARY_COLUMNS = ("controller", "launch", "condition", "run", "seed", "range_km", "crosstrack_km", "flight_time_s",
                   "impact_north_km", "impact_east_km", "mean_alpha_deg", "max_abs_beta_deg", "rms_p_dps",
                   "rms_r_dps", "fin_effort", "launch_h_ft", "launch_mach", "wind_kt", "wind_from_deg", "limit_km",
                   "range_pct_of_limit", "termination")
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
    """Raise CompareError (or the name's own error) before any glide is flown; the policy is checked by
    :func:`learned_controller`."""
    if limit_mode not in LIMITS:
        raise CompareError(f"unknown --limit {limit_mode!r}; valid: {', '.join(LIMITS)}")
    for option, values in (("--controllers", list(controllers)), ("--launch", [a.upper() for a in launches]),
                           ("--condition", list(conditions))):
        repeated = [v for i, v in enumerate(values) if v in values[:i]]
        if repeated:
            raise CompareError(f"{option} names {repeated[0]!r} twice; each value is one cell of the comparison "
                               "(more runs: --runs)")
    unknown = [c for c in controllers if c not in CONTROLLERS]
    if unknown:
        raise CompareError(f"unknown controller {unknown[0]!r}; valid: {', '.join(CONTROLLERS)}")
    if not 1 <= runs <= MAX_RUNS:
        raise CompareError(f"--runs must be between 1 and {MAX_RUNS}, got {runs}")
    for launch in launches:
        get_launch(launch)
    for condition in conditions:
        get_conditions(condition)
    if any(c in LEARNED for c in controllers) and policy is None:
        raise CompareError("controller 'learned' (or 'ddpg') needs --policy (a glider-train .pt, an SB3 .zip "
                           "or module:attr)")


# ----------------------------------------------------------------------------- policies
def learned_controller(source: PolicySource, label: str | None = None) -> tuple[str, Learned]:
    """The learned controller's label (``label``, else the model's own: ddpg, td3, sac, ...) and the model,
    loaded once here so that a bad policy fails before any glide."""
    learned = load(source, 0.0)
    return check_label(label or learned.label, VARIANTS), learned


# ----------------------------------------------------------------------------- flying
_CACHE: dict[tuple, Any] = {}  # per worker process


def _lqr(controller: str, launch: str, sim: GliderSim) -> Policy:
    """An LQR variant for a launch, designed on ``sim``'s aircraft (a fresh calm copy of it: ``lqr.design``).

    Memoised per worker by everything the design depends on, the aircraft files' content included.
    """
    key = (controller, launch, str(sim.root), sim.aircraft, aircraft_digest(sim.root, sim.aircraft))
    if key not in _CACHE:
        _CACHE[key] = make_lqr(controller, launch, sim=sim)
    return _CACHE[key]


def _learned(source: PolicySource, launch: str) -> Learned:
    key = (source, launch, tuple(source_digests(source).values()))  # a file rewritten in place is another policy
    if key not in _CACHE:
        _CACHE[key] = load(source, get_launch(launch).heading_deg)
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
                    wind=SteadyWind.of(env.active_conditions))


def range_limit(launch: LaunchCondition, condition: str | Conditions,
                sim: GliderSim | None = None) -> OptimalGlide | None:
    """The cached maximum-range glide of ``sim``'s aircraft (default: the bundled one) from a launch state
    in a condition's steady wind; None if IPOPT fails."""
    try:
        return limit(launch, SteadyWind.of(condition), load_polar(sim))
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


Learner = tuple[str, PolicySource] | None  # the learned controller's label and source


def fly_scenario(args: tuple[Scenario, Learner, str | None, bool, dict[str, Any], str, int | None, bool]
                 ) -> dict[str, Any]:
    """One glide; writes its trajectory CSV (or ships it back as text) and returns its summary row (never raises).

    Nothing is written once the comparison (process ``parent_pid``, None on a Ray node) is gone.
    """
    scenario, learner, trajectory_dir, disperse, env_kwargs, limit_mode, parent_pid, ship = args
    nominal = scenario.run == NOMINAL_RUN
    row = _row_of(scenario)
    pause_point("compare.fly")
    try:
        learned = _learned(learner[1], scenario.launch) if learner and scenario.controller == learner[0] else None
        env = GliderEnv(launch=scenario.launch, condition=scenario.condition,
                        dispersion=Dispersion() if disperse and not nominal else None,
                        **env_kwargs, **(learned.env if learned else {}))
        if learned is not None:
            policy = learned.policy
        elif scenario.controller == "lqr-optimal":
            policy = _planned_from_launch(env, scenario)
        else:
            policy = _lqr(scenario.controller, scenario.launch, env.sim)
        episode = fly(env, policy, seed=scenario.seed)
    except (Exception, SystemExit) as error:  # a broken run (or a policy that exits) is a result, not the end
        return error_row(scenario, f"the policy called sys.exit({error.code!r})" if isinstance(error, SystemExit)
                         else error)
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
    wind = env.active_conditions.wind
    row.update(wind_kt=wind.speed_fps / KT_TO_FPS if wind else 0.0, wind_from_deg=wind.from_deg if wind else 0.0)
    row.update(launch_h_ft=launched.altitude_ft, launch_mach=launched.mach, limit_km=math.nan,
               range_pct_of_limit=math.nan, termination=summary["termination"])
    if limit_mode != "none":
        optimum = range_limit(launched if limit_mode == "run" else get_launch(scenario.launch),
                              env.active_conditions, env.sim)
        if optimum is not None:
            row.update(limit_km=optimum.range_km, range_pct_of_limit=100.0 * summary["range_km"] / optimum.range_km)
    return row


def run_all(todo: Sequence[Scenario], learner: Learner, trajectory_dir: Path | None, jobs: int,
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
        from glider_rl.parallel import cluster
        work = [(s, learner, None, disperse, env_kwargs or {}, limit_mode, None, where is not None) for s in todo]
        results = cluster.run_tasks(fly_scenario, work, lost, address, nodes)
    else:
        parent = os.getpid()
        work = [(s, learner, where, disperse, env_kwargs or {}, limit_mode, parent, False) for s in todo]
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


JUDGEMENT_COLUMNS = ("reached_ground", "on_course", "success")


def judge(summary: pd.DataFrame, course_tolerance_km: float = COURSE_TOLERANCE_KM) -> pd.DataFrame:
    """The summary with ``reached_ground`` (ended on the ground, inside the envelope), ``on_course``
    (abs(cross-track) < ``course_tolerance_km`` at the end) and ``success``, their conjunction."""
    ground = summary.termination == "ground"
    on_course = summary.crosstrack_km.abs() < course_tolerance_km
    return summary.assign(reached_ground=ground, on_course=on_course, success=ground & on_course)


def failure_counts(group: pd.DataFrame) -> str:
    """Why runs failed, most common first: ``alpha 2, off course 1`` (errors count as ``error``)."""
    reasons = group.termination.astype(str).where(~group.termination.astype(str).str.startswith("error"), "error")
    reasons = reasons.where(~group.reached_ground, "off course").where(~group.success, None).dropna()
    counts = reasons.value_counts()
    return ", ".join(f"{reason} {n}" for reason, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))


def statistics(summary: pd.DataFrame, course_tolerance_km: float = COURSE_TOLERANCE_KM) -> pd.DataFrame:
    """Per controller x launch x condition: success (and its parts), failures, range, cross-track, CEP50, time.

    Spreads are sample statistics (std with ddof=1, CEP50 about the mean) and NaN for a single run.
    """
    if "success" not in summary:
        summary = judge(summary, course_tolerance_km)
    rows = []
    runs = summary[summary.run != NOMINAL_RUN]
    for (controller, launch, condition), group in runs.groupby(["controller", "launch", "condition"], sort=True):
        nominal = summary[(summary.controller == controller) & (summary.launch == launch)
                          & (summary.run == NOMINAL_RUN)]
        impacts = group[["impact_north_km", "impact_east_km"]].dropna().to_numpy()
        center = nominal[["impact_north_km", "impact_east_km"]].dropna().to_numpy()
        rows.append({
            "controller": controller, "launch": launch, "condition": condition, "runs": len(group),
            "success_rate": float(group.success.mean()),
            "reached_ground_rate": float(group.reached_ground.mean()),
            "on_course_rate": float(group.on_course.mean()),
            "failures": failure_counts(group),
            "range_mean_km": group.range_km.mean(), "range_std_km": group.range_km.std(ddof=1),
            "crosstrack_mean_km": group.crosstrack_km.mean(),
            "abs_crosstrack_mean_km": group.crosstrack_km.abs().mean(),
            "cep50_about_mean_km": cep50(impacts) if len(impacts) > 1 else math.nan,
            "cep50_about_nominal_km": cep50(impacts, center[0]) if len(center) else math.nan,
            "flight_time_mean_s": group.flight_time_s.mean(),
            "limit_mean_km": group.limit_km.mean(),
            "range_pct_of_limit_mean": group.range_pct_of_limit.mean(),
        })
    return pd.DataFrame(rows)


_TABLE = (  # (header, stats column, format); None: the range's "mean ± std" cell
    ("controller", "controller", "{}"), ("launch", "launch", "{}"), ("condition", "condition", "{}"),
    ("runs", "runs", "{}"), ("success", "success_rate", "{:.0%}"),
    ("range km (mean ± std)", None, None), ("% of limit", "range_pct_of_limit_mean", "{:.1f}"),
    ("|cross-track| km", "abs_crosstrack_mean_km", "{:.2f}"), ("CEP50 about mean km", "cep50_about_mean_km", "{:.2f}"),
    ("CEP50 about nominal km", "cep50_about_nominal_km", "{:.2f}"), ("flight s", "flight_time_mean_s", "{:.0f}"),
    ("failures", "failures", "{}"),
)


def _cells(r: Any) -> list[str]:
    cells = []
    for _, column, fmt in _TABLE:
        if column is None:
            std = f"{r.range_std_km:.1f}" if math.isfinite(r.range_std_km) else "n/a"
            cells.append(f"{r.range_mean_km:.1f} ± {std}" if math.isfinite(r.range_mean_km) else "n/a")
            continue
        value = getattr(r, column)
        missing = isinstance(value, float) and not math.isfinite(value)
        cells.append("n/a" if missing else (fmt.format(value) if value != "" else "none"))
    return cells


def markdown(stats: pd.DataFrame) -> str:
    """stats.csv as the Markdown table summary.md and the README show (n/a where a statistic needs two runs)."""
    header = [h.replace("|", "\\|") for h, _, _ in _TABLE]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(_TABLE)]
    lines += ["| " + " | ".join(_cells(r)) + " |" for r in stats.itertuples()]
    return "\n".join(lines) + "\n"


def text_table(stats: pd.DataFrame) -> str:
    """stats.csv as a plain-text table for the terminal: aligned columns, no Markdown escapes."""
    rows = [[h for h, _, _ in _TABLE], *(_cells(r) for r in stats.itertuples())]
    widths = [max(len(row[i]) for row in rows) for i in range(len(_TABLE))]
    lines = ["  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)).rstrip() for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines) + "\n"
