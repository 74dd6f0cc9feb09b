"""From-scratch baselines on the ladder: Stable-Baselines3 SAC, TD3 and PPO through Ray Tune, read as IQMs.

``glider-benchmark`` trains every (algorithm, rung, seed) from scratch, with no demonstrator
and no LQR anywhere in training, on a fixed step budget, and scores each on episodes whose
seeds training never drew:

* the hyperparameters are rl-zoo3's format (``configs/benchmark/<algo>.yml``, keyed by the
  rung's Gymnasium id), so ``python -m rl_zoo3.train --algo sac --env <id> --gym-packages
  glider_rl -conf configs/benchmark/sac.yml`` trains the same recipe;
* each trial is a Tune trial of one CPU (``--backend ray``, the default; ``local`` runs them
  one after another), so the table scales to a cluster unchanged. A trial writes
  ``trials/<name>/``: ``curve.csv`` (score against env steps and wall time), ``model.zip``,
  ``vecnormalize.pkl``, ``best/`` (the two at the curve's best point, as rl-zoo3's EvalCallback
  keeps ``best_model.zip``, the paper's "best model saved") and ``result.json``, last. A trial
  with a ``result.json`` is kept by ``--resume``; any other starts again from step 0 (SB3's
  learners do not checkpoint their replay buffers), to the same result on one machine;
* ``summary.csv`` and ``summary.md``: per rung and method the final score's IQM and median
  across seeds (``rliable.metrics``) with 95 % percentile-bootstrap intervals over seeds, the
  best points' IQM on the same evaluation episodes, the
  env steps per second, and the reference rows (the rung's LQR, a random policy, and for the
  Glide the limit, 1 by definition); ``curves.png`` the learning curves against env steps and
  wall time.

The interval: for one rung, rliable's stratified bootstrap over runs is the percentile bootstrap
over seeds, which is what ``scipy.stats.bootstrap`` draws here. rliable's own estimator needs
``arch<8``, whose import fails under pandas 3 (the project's).
"""

from __future__ import annotations

import json
import math
import pickle
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from glider_rl.common.records import atomic_write, run_metadata, write_json, write_text

ALGOS = ("sac", "td3", "ppo", "ddpg")  # ddpg: the paper's hyperparameters (configs/benchmark/ddpg.yml)
FROM_SCRATCH = ("sac", "td3", "ppo")  # the standard baselines, glider-benchmark's default
RUNGS = ("Stabilise", "Heading", "Glide")
EXPERIMENT = "benchmark"  # the Tune experiment under <out>/tune/
BEST = "best"  # a trial's sub-folder: the learner at its best curve point (rl-zoo3's best_model)
EVAL_SEED_BASE = 1_000_000  # evaluation episodes' seeds: far from any seed a training env draws (seed + rank)
# env_kwargs that the scored rung keeps (seen_kwargs)
_SEEN = ("observation", "exclude_position", "control_hz", "low_altitude")
_ZOO_ONLY = ("n_timesteps", "policy", "n_envs", "normalize", "env_kwargs", "noise_type", "noise_std")


class BenchmarkError(ValueError):
    """Bad benchmark input: an unknown algorithm or rung, a hyperparameter file that does not parse."""


@dataclass(frozen=True)
class BenchmarkTrial:
    """One learner trained from scratch: an algorithm on a rung from a seed, for ``steps`` env steps."""

    algo: str
    rung: str
    seed: int
    steps: int
    eval_every: int
    curve_episodes: int
    eval_episodes: int

    @property
    def name(self) -> str:
        return f"{self.rung}_{self.algo}_seed{self.seed}"


# ---------------------------------------------------------------------------- hyperparameters
def hyperparams(algo: str, env_id: str, folder: Path) -> dict[str, Any]:
    """The rl-zoo3 entry for ``env_id`` in ``folder/<algo>.yml``, or BenchmarkError naming what is missing."""
    import yaml

    path = folder / f"{algo}.yml"
    if not path.is_file():
        raise BenchmarkError(f"no hyperparameters for {algo}: {path} is not a file")
    try:
        table = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as error:
        raise BenchmarkError(f"{path} is not valid YAML ({error})") from None
    if env_id not in table:
        raise BenchmarkError(f"{path} has no entry for {env_id}; it has {', '.join(table) or 'none'}")
    entry = dict(table[env_id])
    if any(isinstance(v, str) and "(" in v for v in entry.values()):
        raise BenchmarkError(f"{path}: {env_id} has a Python expression; give plain YAML values")
    return entry


def check_entry(algo: str, env_id: str, entry: dict[str, Any]) -> None:
    """BenchmarkError naming what of a zoo entry its trial would fail on: a keyword the algorithm does not take, or
    ``env_kwargs`` the rung refuses (checked here, before any trial starts, not inside one)."""
    import inspect

    import gymnasium as gym
    import stable_baselines3 as sb3
    from stable_baselines3.common.vec_env import VecNormalize

    accepted = inspect.signature(getattr(sb3, algo.upper())).parameters
    unknown = sorted(set(_model_kwargs(entry, 2)) - set(accepted))
    if unknown:
        raise BenchmarkError(f"{algo} on {env_id}: {', '.join(unknown)} not a keyword of SB3's {algo.upper()}")
    normalize = entry.get("normalize")
    if not isinstance(normalize, bool | Mapping | None):
        raise BenchmarkError(f"{algo} on {env_id}: normalize must be true, false or a mapping of VecNormalize's "
                             f"keywords, got {normalize!r}")
    unknown = sorted(set(normalize_kwargs(entry)) - set(inspect.signature(VecNormalize).parameters))
    if unknown:
        raise BenchmarkError(f"{algo} on {env_id}: normalize: {', '.join(unknown)} not a keyword of VecNormalize")
    try:
        gym.make(env_id, **(entry.get("env_kwargs") or {})).close()
    except (TypeError, ValueError) as error:
        raise BenchmarkError(f"{algo} on {env_id}: env_kwargs refused: {error}") from None


def normalize_kwargs(entry: Mapping[str, Any]) -> dict[str, Any]:
    """VecNormalize's keywords for a zoo entry: ``normalize: true`` gives its defaults, a mapping (rl-zoo3's form,
    e.g. ``{norm_reward: false}``) those keywords; the discount is the algorithm's, as rl-zoo3 sets it."""
    given = entry.get("normalize")
    return {**(given if isinstance(given, Mapping) else {}), "gamma": entry.get("gamma", 0.99)}


def seen_kwargs(entry: Mapping[str, Any]) -> dict[str, Any]:
    """The ``env_kwargs`` of a zoo entry that shape what the policy sees and when it acts (the observation's mode,
    the position dropped, the low altitude, the control rate): the scored rung keeps them, so the policy is
    evaluated on the inputs and at the rate it learned."""
    return {k: v for k, v in (entry.get("env_kwargs") or {}).items() if k in _SEEN}


def _model_kwargs(entry: dict[str, Any], n_actions: int) -> dict[str, Any]:
    """The algorithm's constructor keywords from a zoo entry (its zoo-only keys dropped, its noise built)."""
    kwargs = {k: v for k, v in entry.items() if k not in _ZOO_ONLY}
    if entry.get("noise_type") == "normal":
        from stable_baselines3.common.noise import NormalActionNoise

        kwargs["action_noise"] = NormalActionNoise(np.zeros(n_actions), entry["noise_std"] * np.ones(n_actions))
    elif entry.get("noise_type") is not None:
        raise BenchmarkError(f"noise_type {entry['noise_type']!r} is not supported; valid: normal")
    return kwargs


# ---------------------------------------------------------------------------- one trial
def evaluate(policy: Callable[[np.ndarray], np.ndarray], env_id: str, seeds: Sequence[int],
             reset: Callable[[], None] | None = None, seen: Mapping[str, Any] | None = None) -> list[float]:
    """The score of ``policy`` (raw observation to action) on the rung as registered, one episode per seed.

    The registered rung is the scored task: the Stabilise and Heading at curriculum level 1, the Glide from the
    launch with its limit solved, whatever the training env's ``env_kwargs`` changed, except what the policy
    sees and when it acts: ``seen`` (:func:`seen_kwargs`) gives the observation and the control rate it was trained on.
    """
    import gymnasium as gym

    env = gym.make(env_id, **(seen or {}))
    scores = []
    for seed in seeds:
        obs, _ = env.reset(seed=int(seed))
        if reset is not None:
            reset()
        done, info = False, {}
        while not done:
            obs, _, terminated, truncated, info = env.step(policy(obs))
            done = terminated or truncated
        scores.append(float(info["score"]))
    env.close()
    return scores


def kept_result(run_dir: Path) -> dict[str, Any] | None:
    """A trial folder's ``result.json`` (written last: the trial finished), or None."""
    path = run_dir / "result.json"
    return json.loads(path.read_text()) if path.is_file() else None


def train_trial(trial: dict[str, Any], run_dir: str, folder: str) -> dict[str, Any]:
    """Train one learner from scratch; write its curve, model and result into ``run_dir``; return the result."""
    import stable_baselines3 as sb3
    import torch
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    from glider_rl.envs.ladder import LADDER

    spec, out = BenchmarkTrial(**trial), Path(run_dir)
    if (kept := kept_result(out)) is not None:
        return kept
    torch.set_num_threads(1)
    env_id = LADDER[spec.rung]
    entry = hyperparams(spec.algo, env_id, Path(folder))
    env = make_vec_env(env_id, n_envs=entry.get("n_envs", 1), seed=spec.seed, env_kwargs=entry.get("env_kwargs"))
    if entry.get("normalize"):
        env = VecNormalize(env, **normalize_kwargs(entry))
    model = getattr(sb3, spec.algo.upper())(entry.get("policy", "MlpPolicy"), env, seed=spec.seed, device="cpu",
                                            verbose=0, **_model_kwargs(entry, env.action_space.shape[0]))
    seen = seen_kwargs(entry)
    curve: list[dict[str, float]] = []
    start, trained_s = time.perf_counter(), 0.0
    done_steps = 0
    while done_steps < spec.steps:
        chunk = min(spec.eval_every, spec.steps - done_steps)
        tick = time.perf_counter()
        model.learn(chunk, reset_num_timesteps=False, progress_bar=False)
        trained_s += time.perf_counter() - tick
        done_steps = model.num_timesteps
        seeds = [EVAL_SEED_BASE + i for i in range(spec.curve_episodes)]
        score = float(np.mean(evaluate(_acting(model, env), env_id, seeds, seen=seen)))
        if not curve or score > max(point["score"] for point in curve):
            _save_learner(model, env, out / BEST)
            best_steps = done_steps
        curve.append({"env_steps": done_steps, "wall_s": time.perf_counter() - start, "train_s": trained_s,
                      "score": score})
        write_text(out / "curve.csv", pd.DataFrame(curve).to_csv(index=False))
    eval_seeds = [EVAL_SEED_BASE + i for i in range(spec.eval_episodes)]
    final = evaluate(_acting(model, env), env_id, eval_seeds, seen=seen)
    _save_learner(model, env, out)
    best = final if best_steps == done_steps else (  # best/ is the final learner: the same episodes, flown once
        evaluate(_acting(*_load_learner(spec.algo, out / BEST, env)), env_id, eval_seeds, seen=seen))
    result = {"trial": spec.name, "spec": trial, "algo": spec.algo, "rung": spec.rung, "seed": spec.seed,
              "env_steps": int(model.num_timesteps), "wall_s": time.perf_counter() - start,
              "steps_per_s": model.num_timesteps / trained_s, "scores": final, "score": float(np.mean(final)),
              "best": {"env_steps": best_steps, "scores": best, "score": float(np.mean(best))},
              "hyperparams": entry, **run_metadata(spec.seed), "finished": True}
    write_best_record(out, result)
    write_json(out / "result.json", result)
    return result


def write_best_record(trial_dir: Path, result: Mapping[str, Any]) -> Path:
    """``best/result.json``: the trial's record for the learner ``best/`` holds (its env steps and scores), so that
    ``best/`` is read as a trial is: ``glider-compare`` takes the control rate from it, the critic the env."""
    best = result["best"]
    record = {k: v for k, v in result.items() if k != "best"}
    return write_json(trial_dir / BEST / "result.json", {**record, "env_steps": best["env_steps"],
                                                          "scores": best["scores"], "score": best["score"],
                                                          "best_of": result["trial"]})


def _save_learner(model: Any, env: Any, folder: Path) -> None:
    """``model.zip`` and, under VecNormalize, ``vecnormalize.pkl`` into ``folder``, each file written atomically.

    The pair is one unit only once ``result.json`` names it: a trial without one starts again from step 0.
    """
    from stable_baselines3.common.vec_env import VecNormalize

    folder.mkdir(parents=True, exist_ok=True)
    atomic_write(folder / "model.zip", model.save)
    if isinstance(env, VecNormalize):
        atomic_write(folder / "vecnormalize.pkl", lambda f: pickle.dump(env, f))


def _load_learner(algo: str, folder: Path, env: Any) -> tuple[Any, Any]:
    """A saved learner and its normaliser (on the training env's envs), as :func:`_save_learner` wrote them."""
    import stable_baselines3 as sb3
    from stable_baselines3.common.vec_env import VecNormalize

    model = getattr(sb3, algo.upper()).load(folder / "model.zip", device="cpu")
    if isinstance(env, VecNormalize):
        env = VecNormalize.load(str(folder / "vecnormalize.pkl"), env.venv)
    return model, env


def _acting(model: Any, env: Any) -> Callable[[np.ndarray], np.ndarray]:
    """The learner's deterministic action on a raw observation, through the training env's frozen normaliser."""
    from stable_baselines3.common.vec_env import VecNormalize

    def act(obs: np.ndarray) -> np.ndarray:
        x = env.normalize_obs(obs) if isinstance(env, VecNormalize) else obs
        return model.predict(x, deterministic=True)[0]

    return act


# ---------------------------------------------------------------------------- the trials, on Tune or here
def _tune_trainable(config: dict[str, Any]) -> None:
    from ray import tune

    t = config["trial"]
    tune.report(train_trial(t["spec"], t["run_dir"], t["hyperparams"]))


def _trial_name(trial: Any) -> str:
    return trial.config["trial"]["name"]


def run_ray(todo: Sequence[BenchmarkTrial], out: Path, folder: Path, address: str | None) -> list[str]:
    """Every trial as a Tune trial of one CPU; the names of those that did not finish."""
    from glider_rl.parallel import cluster

    cluster.connect(address)
    from ray import tune

    space = {"trial": tune.grid_search([{"name": t.name, "spec": t.__dict__, "hyperparams": str(folder.resolve()),
                                         "run_dir": str((out / "trials" / t.name).resolve())} for t in todo])}
    tuner = tune.Tuner(tune.with_resources(_tune_trainable, {"cpu": 1}), param_space=space,
                       tune_config=tune.TuneConfig(trial_name_creator=_trial_name, trial_dirname_creator=_trial_name),
                       run_config=tune.RunConfig(name=EXPERIMENT, storage_path=str((out / "tune").resolve()),
                                                 verbose=0))
    return [r.config["trial"]["name"] for r in tuner.fit()
            if r.error is not None or not (r.metrics or {}).get("finished")]


def run_local(todo: Sequence[BenchmarkTrial], out: Path, folder: Path) -> list[str]:
    """The trials one after another in this process."""
    for t in todo:
        train_trial(t.__dict__, str(out / "trials" / t.name), str(folder))
    return []


def check_kept(out: Path, todo: Sequence[BenchmarkTrial]) -> int:
    """How many trials ``--resume`` keeps; BenchmarkError if one was trained with another budget or evaluation."""
    kept = 0
    for t in todo:
        result = kept_result(out / "trials" / t.name)
        if result is not None:
            spec = result.get("spec")
            if spec != t.__dict__:
                raise BenchmarkError(f"--resume: {t.name} in {out} was trained as {spec}, not {t.__dict__}; "
                                     "give its options, or --force")
            kept += 1
    return kept


# ---------------------------------------------------------------------------- the table
def references(rungs: Sequence[str], episodes: int) -> pd.DataFrame:
    """The reference rows: each rung's LQR and a random policy on the evaluation seeds, and the Glide's limit."""
    from glider_rl.controllers.ladder import REFERENCES, RandomPolicy, reference_policy
    from glider_rl.envs.ladder import LADDER

    seeds, rows = [EVAL_SEED_BASE + i for i in range(episodes)], []
    for rung in rungs:
        for method, policy in ((REFERENCES[rung], reference_policy(rung)), ("random", RandomPolicy(0))):
            scores = evaluate(policy, LADDER[rung], seeds, reset=policy.reset)
            rows.append({"rung": rung, "method": method, "kind": "reference", "seed": 0, "score": np.mean(scores)})
        if rung == "Glide":
            rows.append({"rung": rung, "method": "limit", "kind": "reference", "seed": 0, "score": 1.0})
    return pd.DataFrame(rows)


def summary(results: Sequence[dict[str, Any]], refs: pd.DataFrame) -> pd.DataFrame:
    """Per rung and method: seeds, budget, IQM and median of the final score with their intervals, the best
    points' IQM with its interval, steps/s."""
    from rliable import metrics

    from glider_rl.evaluation.statistics import bootstrap_interval, iqm

    def interval(scores: np.ndarray) -> tuple[float, float, float]:
        point = float(metrics.aggregate_iqm(scores[:, None]))  # runs x one task, rliable's layout
        return (point, *(bootstrap_interval(scores, iqm, n_resamples=2000) or (point, point)))

    keys = ("rung", "algo", "seed", "score", "env_steps", "steps_per_s", "wall_s")
    # a trial kept from before best/ existed has no best: its group's best columns are NaN
    runs = pd.DataFrame([{**{k: r[k] for k in keys}, "best": r["best"]["score"] if "best" in r else math.nan}
                         for r in results])
    rows = []
    for (rung, algo), group in runs.groupby(["rung", "algo"], sort=False):
        scores, best = group["score"].to_numpy(dtype=float), group["best"].to_numpy(dtype=float)
        point, low, high = interval(scores)
        best_point, best_low, best_high = interval(best) if np.isfinite(best).all() else (math.nan,) * 3
        rows.append({"rung": rung, "method": algo.upper(), "seeds": len(scores),
                     "env_steps": int(group["env_steps"].max()), "iqm": point, "iqm_low": low, "iqm_high": high,
                     "median": float(np.median(scores)), "min": scores.min(),  # over seeds (rliable's
                     # aggregate_median is the median over tasks of the mean over runs: here the mean)
                     "max": scores.max(),
                     "best_iqm": best_point, "best_iqm_low": best_low, "best_iqm_high": best_high,
                     "steps_per_s": float(group["steps_per_s"].median()),
                     "wall_min": float(group["wall_s"].median() / 60.0)})
    for _, ref in refs.iterrows():
        rows.append({"rung": ref["rung"], "method": ref["method"], "seeds": 1, "env_steps": 0, "iqm": ref["score"],
                     "iqm_low": math.nan, "iqm_high": math.nan, "median": ref["score"], "min": ref["score"],
                     "max": ref["score"], "best_iqm": math.nan, "best_iqm_low": math.nan, "best_iqm_high": math.nan,
                     "steps_per_s": math.nan, "wall_min": math.nan})
    order = {r: i for i, r in enumerate(RUNGS)}
    table = pd.DataFrame(rows)
    return table.sort_values("rung", key=lambda s: s.map(order), kind="stable").reset_index(drop=True)


def summary_markdown(table: pd.DataFrame, eval_episodes: int) -> str:
    """The benchmark table: one row per rung and method, the learners' IQM with its 95 % interval."""
    lines = [f"Final score in [0, 1] on {eval_episodes} evaluation episodes per seed (seeds training never drew); "
             "IQM across seeds with a 95 % bootstrap interval; best: the learner at its best curve point "
             "(trials/<name>/best/) on the same episodes; references flown once on the same episodes.", "",
             "| rung | method | seeds | env steps | IQM [95 % CI] | median | min-max | best IQM [95 % CI] | steps/s "
             "| wall min |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in table.itertuples():
        steps = f"{r.env_steps:,}" if r.env_steps else "-"
        speed = f"{r.steps_per_s:.0f}" if math.isfinite(r.steps_per_s) else "-"
        wall = f"{r.wall_min:.1f}" if math.isfinite(r.wall_min) else "-"
        best = _iqm_cell(r.best_iqm, r.best_iqm_low, r.best_iqm_high) if math.isfinite(r.best_iqm) else "-"
        lines.append(f"| {r.rung} | {r.method} | {r.seeds} | {steps} | {_iqm_cell(r.iqm, r.iqm_low, r.iqm_high)} | "
                     f"{r.median:.2f} | {r.min:.2f}-{r.max:.2f} | {best} | {speed} | {wall} |")
    return "\n".join(lines) + "\n"


def _iqm_cell(point: float, low: float, high: float) -> str:
    return f"{point:.2f} [{low:.2f}, {high:.2f}]" if math.isfinite(low) else f"{point:.2f}"


def curves_figure(todo: Sequence[BenchmarkTrial], out: Path, png: Path) -> Path:
    """Every trial's evaluation score against env steps (top) and wall time (bottom), one column per rung; a dot
    marks the point each trial's ``best/`` keeps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter

    rungs = [r for r in RUNGS if any(t.rung == r for t in todo)]
    fig, axes = plt.subplots(2, len(rungs), figsize=(4.5 * len(rungs), 6.5), squeeze=False)
    colours = dict(zip(ALGOS, ("tab:blue", "tab:orange", "tab:green", "tab:red"), strict=True))
    for col, rung in enumerate(rungs):
        for t in (t for t in todo if t.rung == rung):
            curve = pd.read_csv(out / "trials" / t.name / "curve.csv")
            label = t.algo.upper() if t.seed == min(s.seed for s in todo if s.algo == t.algo) else None
            best = curve["score"].idxmax()  # the point best/ keeps: the first of equal scores
            for row, x in enumerate(("env_steps", "wall_s")):
                xs = curve[x] / (60.0 if x == "wall_s" else 1.0)
                axes[row, col].plot(xs, curve["score"], color=colours[t.algo], alpha=0.7, label=label)
                axes[row, col].plot(xs[best], curve["score"][best], "o", color=colours[t.algo], ms=4)
        axes[0, col].set(title=rung, xlabel="env steps (thousands)", ylabel="score", ylim=(-0.02, 1.02))
        axes[0, col].xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1000:g}"))
        axes[1, col].set(xlabel="wall time (min, one CPU)", ylabel="score", ylim=(-0.02, 1.02))
        axes[0, col].legend(loc="upper left")
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png
