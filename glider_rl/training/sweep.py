"""Seed x hyperparameter sweeps of ``glider-train`` on Ray Tune (or locally), then one evaluation: ``glider-sweep``.

Every trial is one ``glider-train`` run directory, ``<out>/trials/<trial>/``, and its own
``last.pt`` is its checkpoint: a trial that Tune restarts (after a lost node, or after
``Tuner.restore`` of a stopped sweep) resumes from there, to the same result as if it had not
been stopped. Tune schedules the trials, one CPU each. When all are done, every trial's
``best.pt`` flies the same comparison matrix (``runner.run_all``, common random numbers), and

* ``sweep.csv``: one row per trial (seed, grid values, wall time, the time to its final best.pt and the
  time to policy, success and mean range per launch x condition, % of the range limit);
* ``sweep.md``: per grid point, across seeds, the median and IQM of the mean range with
  bootstrap 95 % intervals (``scipy.stats.bootstrap``), and the success rate;
* ``learning_curves.png``: every trial's evaluation range against env steps.

On a multi-node cluster the trial directories must be on storage every node sees (``--out``
on a shared file system); a comparison does not need that.
"""

from __future__ import annotations

import copy
import itertools
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from glider_rl.common.records import write_json, write_text

SWEEP_NAME = "sweep"  # the Tune experiment under <out>/tune/


class SweepError(ValueError):
    """Bad sweep input: a grid that does not parse, a field that does not exist."""


@dataclass(frozen=True)
class Trial:
    """One training run of the sweep: a seed and a point of the grid (dotted TrainConfig keys)."""

    seed: int
    grid: tuple[tuple[str, Any], ...] = ()

    @property
    def name(self) -> str:
        point = "_".join(f"{k}={v}" for k, v in self.grid)
        return f"seed{self.seed}" + (f"_{point}" if point else "")

    @property
    def point(self) -> str:
        """The grid point alone (what seeds are aggregated over)."""
        return ", ".join(f"{k}={v}" for k, v in self.grid) or "base config"


def parse_grid(specs: Sequence[str]) -> dict[str, list[Any]]:
    """``["agent.actor_lr=1e-4,3e-4"]`` -> ``{"agent.actor_lr": [0.0001, 0.0003]}`` (values read as JSON)."""
    grid: dict[str, list[Any]] = {}
    for spec in specs:
        key, sep, values = spec.partition("=")
        if not sep or not key or not values:
            raise SweepError(f"--grid {spec!r}: expected key=value1,value2 (e.g. agent.actor_lr=1e-4,3e-4)")
        if key in grid:
            raise SweepError(f"--grid names {key!r} twice; give its values once, comma-separated")
        grid[key] = [_value(v) for v in values.split(",")]
        repeated = [v for i, v in enumerate(grid[key]) if v in grid[key][:i]]
        if repeated:
            raise SweepError(f"--grid {spec!r} gives {repeated[0]!r} twice; each value is one grid point (more "
                             "repeats: --seeds)")
    return grid


RECORD = "sweep_config.json"  # what the sweep's results depend on, compared by --resume


def check_resume(out: Path, identity: dict[str, Any]) -> None:
    """SweepError unless ``out`` holds a sweep started with the same base config, seeds, grid and matrix."""
    from glider_rl.common.records import changed_keys, read_record

    try:
        stored = read_record(out / RECORD, "sweep")
    except ValueError as error:
        raise SweepError(str(error)) from None
    changed = changed_keys(stored, identity)
    if "config" in changed:
        was, now = stored.get("config") or {}, identity["config"]
        keys = sorted(k for k in {*was, *now} if was.get(k) != now.get(k))
        changed = [f"--config ({', '.join(keys)})" if k == "config" else k for k in changed]
    if changed:
        raise SweepError(f"--resume: {out} holds a sweep started otherwise; it differs in "
                         f"{', '.join(k if k.startswith('--') else '--' + k.replace('_', '-') for k in changed)}")


def _value(text: str) -> Any:
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def trials(seeds: Sequence[int], grid: dict[str, list[Any]]) -> list[Trial]:
    """Every seed at every grid point."""
    keys = sorted(grid)
    points = [tuple(zip(keys, values, strict=True)) for values in itertools.product(*(grid[k] for k in keys))]
    return [Trial(seed, point) for point in points for seed in seeds]


def trial_config(base: dict[str, Any], trial: Trial) -> dict[str, Any]:
    """The base config (JSON) with the trial's seed and grid values set; checked as a TrainConfig."""
    from glider_rl.training.config import TrainConfig

    config = copy.deepcopy(base)
    config["seed"] = trial.seed
    for key, value in trial.grid:
        *parents, leaf = key.split(".")
        node = config
        for parent in parents:
            node = node.setdefault(parent, {})
        node[leaf] = value
    try:
        TrainConfig.from_dict(config).validate()
    except (TypeError, ValueError) as error:
        raise SweepError(f"trial {trial.name}: {error}") from None
    return config


# ---------------------------------------------------------------------------- training
def train_trial(config: dict[str, Any], run_dir: str) -> dict[str, Any]:
    """One trial, resumed from its ``last.pt`` when it has one; returns what it reached."""
    from glider_rl.training.config import TrainConfig
    from glider_rl.training.trainer import Trainer, configure_torch

    out = Path(run_dir)
    out.mkdir(parents=True, exist_ok=True)
    train_config = TrainConfig.from_dict(config)
    configure_torch(train_config.torch_threads)
    trainer = Trainer(train_config, out)
    if (out / "last.pt").is_file():
        trainer.resume()
    if not trainer.finished():
        trainer.write_config()
        outcome = trainer.run(progress=False)
        trainer.write_config()
        if outcome == "interrupted":
            raise KeyboardInterrupt(f"trial {out.name} interrupted")
    return {"episodes": trainer.episode, "env_steps": trainer.env_steps, "wall_s": trainer.wall_s,
            "best_score": trainer.best_score, "finished": True}


def _tune_trainable(config: dict[str, Any]) -> None:
    from ray import tune

    trial = config["trial"]
    tune.report(train_trial(trial["train"], trial["run_dir"]))


def _trial_name(trial: Any) -> str:
    return trial.config["trial"]["name"]


def run_ray(todo: Sequence[Trial], base: dict[str, Any], out: Path, address: str | None, resume: bool) -> list[str]:
    """Every trial as a Tune trial of one CPU; returns the names of trials that did not finish."""
    from glider_rl.parallel import cluster
    cluster.connect(address)
    from ray import tune

    storage = (out / "tune").resolve()
    trainable = tune.with_resources(_tune_trainable, {"cpu": 1})
    experiment = storage / SWEEP_NAME
    if resume and tune.Tuner.can_restore(str(experiment)):
        tuner = tune.Tuner.restore(str(experiment), trainable=trainable, resume_unfinished=True,
                                   resume_errored=True)
    else:
        space = {"trial": tune.grid_search([{"name": t.name, "train": trial_config(base, t),
                                             "run_dir": str((out / "trials" / t.name).resolve())} for t in todo])}
        tuner = tune.Tuner(trainable, param_space=space,
                           tune_config=tune.TuneConfig(trial_name_creator=_trial_name,
                                                       trial_dirname_creator=_trial_name),
                           run_config=tune.RunConfig(name=SWEEP_NAME, storage_path=str(storage), verbose=0))
    results = tuner.fit()
    unfinished = []
    for result in results:
        name = result.config["trial"]["name"] if result.config else "?"
        if result.error is not None or not (result.metrics or {}).get("finished"):
            unfinished.append(name)
    return unfinished


def run_local(todo: Sequence[Trial], base: dict[str, Any], out: Path) -> list[str]:
    """The trials one after another in this process; Ctrl-C stops after saving the trial in progress."""
    for trial in todo:
        try:
            train_trial(trial_config(base, trial), str(out / "trials" / trial.name))
        except KeyboardInterrupt:
            return [t.name for t in todo[todo.index(trial):]]
    return []


# ---------------------------------------------------------------------------- evaluation
@dataclass(frozen=True)
class Matrix:
    """The comparison every trial's best.pt flies."""

    launches: tuple[str, ...] = ("LC1", "LC2")
    conditions: tuple[str, ...] = ("calm", "wind")
    runs: int = 2
    seed: int = 0
    max_flight_time_s: float | None = None
    limit: str = "nominal"


def evaluate(todo: Sequence[Trial], out: Path, matrix: Matrix, jobs: int, backend: str,
             address: str | None) -> pd.DataFrame:
    """sweep.csv's rows: each trial's best.pt on the matrix (the same scenarios for every trial)."""
    from glider_rl.controllers import learned
    from glider_rl.evaluation import runner, scenarios, statistics
    env_kwargs = {} if matrix.max_flight_time_s is None else {"max_flight_time_s": matrix.max_flight_time_s}
    todo_glides = scenarios.grid(["ddpg"], list(matrix.launches), list(matrix.conditions), matrix.runs, matrix.seed)
    rows = []
    for trial in todo:
        run = out / "trials" / trial.name
        learner = ("ddpg", learned.PolicySource(str(run / "best.pt")))
        summary = runner.run_all(todo_glides, learner, None, jobs, env_kwargs=env_kwargs,
                                 limit_mode=matrix.limit, backend=backend, address=address)
        progress = pd.read_csv(run / "progress.csv")
        eval_episodes = json.loads((run / "config.json").read_text())["train"]["eval_episodes"]
        row: dict[str, Any] = {"trial": trial.name, "seed": trial.seed, **dict(trial.grid),
                               "wall_s": float(progress.wall_s.max()) if len(progress) else math.nan,
                               "env_steps": int(progress.env_steps.max()) if len(progress) else 0,
                               "time_to_best_s": _time_to_best(progress),
                               "time_to_policy_s": time_to_policy(progress, eval_episodes)}
        for cell in statistics.per_cell(summary).itertuples():
            key = f"{cell.launch}_{cell.condition}"
            row[f"success_{key}"] = cell.success_rate
            row[f"range_km_{key}"] = cell.range_mean_km
            row[f"pct_of_limit_{key}"] = cell.range_pct_of_limit_mean
        rows.append(row)
    table = pd.DataFrame(rows)
    ranges = [c for c in table.columns if c.startswith("range_km_")]
    table["range_km_mean"] = table[ranges].mean(axis=1)
    table["success_mean"] = table[[c for c in table.columns if c.startswith("success_")]].mean(axis=1)
    return table


def _interval(values: np.ndarray, statistic) -> str:
    from glider_rl.evaluation.statistics import bootstrap_interval  # the comparison stack loads for a table only

    interval = bootstrap_interval(values, statistic)
    return "n/a" if interval is None else f"[{interval[0]:.1f}, {interval[1]:.1f}]"


def summary_markdown(table: pd.DataFrame, todo: Sequence[Trial]) -> str:
    """sweep.md: across seeds, per grid point, the median and IQM of the mean range with bootstrap intervals."""
    from tabulate import tabulate

    from glider_rl.evaluation.statistics import iqm

    points = {t.name: t.point for t in todo}
    rows = []
    table = table.assign(point=table.trial.map(points))
    for point, group in table.groupby("point", sort=False):
        x = group.range_km_mean.to_numpy(dtype=float)
        rows.append([point, len(x), f"{np.median(x):.1f} {_interval(x, np.median)}",
                     f"{float(iqm(x)):.1f} {_interval(x, iqm)}", f"{group.success_mean.mean():.0%}"])
    header = ["grid point", "seeds", "median range km [95 % CI]", "IQM range km [95 % CI]", "mean success"]
    return tabulate(rows, headers=header, tablefmt="github", disable_numparse=True) + "\n"


def learning_curves(todo: Sequence[Trial], out: Path, png: Path) -> Path:
    """Every trial's evaluation range against env steps, one line each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from glider_rl.common.records import atomic_write

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for trial in todo:
        progress = pd.read_csv(out / "trials" / trial.name / "progress.csv")
        evals = progress[progress.kind == "eval"]
        ax.plot(evals.env_steps, evals.range_km, marker="o", ms=3, lw=1.0, label=trial.name)
    ax.set_xlabel("env steps")
    ax.set_ylabel("evaluation range [km]")
    ax.set_title("Learning curves of the sweep's trials")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    atomic_write(png, lambda f: fig.savefig(f, format="png", dpi=90))
    plt.close(fig)
    return png


def _time_to_best(progress: pd.DataFrame) -> float:
    """Wall time until the evaluation that wrote the final best.pt; NaN without the column."""
    best = progress[progress.best.astype(bool)] if "best" in progress.columns else progress.iloc[:0]
    return float(best.wall_s.iloc[-1]) if len(best) else math.nan


def time_to_policy(progress: pd.DataFrame, eval_episodes: int) -> float:
    """Wall time until the first evaluation in which every glide succeeded (the goal's success criterion), NaN
    if none did. With ``best_metric="range_km"`` (successes first) that evaluation wrote a best.pt."""
    evals = progress[(progress.kind == "eval") & (progress.successes >= eval_episodes)]
    return float(evals.wall_s.iloc[0]) if len(evals) else math.nan


def write_results(table: pd.DataFrame, todo: Sequence[Trial], out: Path, metadata: dict[str, Any]) -> str:
    write_text(out / "sweep.csv", table.to_csv(index=False))
    markdown = summary_markdown(table, todo)
    write_text(out / "sweep.md", markdown)
    learning_curves(todo, out, out / "learning_curves.png")
    write_json(out / "sweep.json", metadata)
    return markdown
